//! What an FMI 3.0 instance does beyond the neutral core's life cycle
//! (`src/fmi/instance.rs`): fmi3InstantiateCoSimulation's checks and the refusal of the
//! functions that do not apply. The instance itself is the neutral `Instance<Fmi3>`: the
//! FMI 3.0 logger, the call-order state and the same [`crate::simulation::Simulation`] core
//! every instance holds.

#![forbid(unsafe_code)]

use crate::fmi::status::{Failure, FmiResult};

use super::logger::Logger;
use super::types::{fmi3InstanceEnvironment, fmi3LogMessageCallback};
use super::Fmi3;

/// An FMI 3.0 instance.
pub type Instance = crate::fmi::instance::Instance<Fmi3>;

/// The arguments of fmi3InstantiateCoSimulation after the C strings are read.
pub struct Instantiation<'a> {
    pub instance_name: &'a str,
    pub token: &'a str,
    pub event_mode_used: bool,
    pub early_return_allowed: bool,
    pub n_required_intermediate: usize,
    pub logging_on: bool,
    pub env: fmi3InstanceEnvironment,
    pub log_message: Option<fmi3LogMessageCallback>,
}

impl Instance {
    /// `fmi3InstantiateCoSimulation` after the NULL checks: `Err` holds the message to log
    /// (with the logger, which exists already) and the function returns NULL.
    pub fn instantiate(a: &Instantiation) -> Result<Instance, (Logger, String)> {
        let logger = Logger::new(a.log_message, a.env, a.logging_on);
        if a.instance_name.trim().is_empty() {
            return Err((logger, "instanceName is empty".into()));
        }
        let expected = crate::interface::instantiation_token();
        if a.token != expected {
            return Err((
                logger,
                format!(
                    "instantiationToken {} does not match this FMU's {expected}",
                    a.token
                ),
            ));
        }
        if a.event_mode_used {
            return Err((
                logger,
                "eventModeUsed = fmi3True is not supported: this FMU has no events and no Event Mode (hasEventMode is not declared)".into(),
            ));
        }
        if a.n_required_intermediate > 0 {
            return Err((
                logger,
                format!(
                    "{} requiredIntermediateVariables given: this FMU provides no intermediate update (providesIntermediateUpdate is not declared)",
                    a.n_required_intermediate
                ),
            ));
        }
        // earlyReturnAllowed is only a permission; this FMU never returns early.
        let _ = a.early_return_allowed;
        Ok(Instance::new(logger, "fmi3InstantiateCoSimulation"))
    }

    /// Why a function of fmi3Functions.h does not apply to this FMU.
    pub fn not_provided(&self, why: &str) -> FmiResult {
        Err(Failure::error(format!("not provided: {why}")))
    }
}
