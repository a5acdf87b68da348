//! What an FMI 2.0 instance does beyond the neutral core's life cycle
//! (`src/fmi/instance.rs`): fmi2Instantiate's checks, the status queries of
//! `fmi2StatusKind`, and fmi2CancelStep. The instance itself is the neutral
//! `Instance<Fmi2>`: the FMI 2.0 logger, the call-order state and the core.

#![forbid(unsafe_code)]

use crate::fmi::status::{Failure, FmiResult, Status};

use super::logger::Logger;
use super::types::{
    fmi2CallbackFunctions, fmi2CoSimulation, fmi2DoStepStatus, fmi2LastSuccessfulTime,
    fmi2ModelExchange, fmi2PendingStatus, fmi2StatusKind, fmi2Terminated, fmi2Type,
};
use super::Fmi2;

/// An FMI 2.0 instance.
pub type Instance = crate::fmi::instance::Instance<Fmi2>;

impl Instance {
    /// `fmi2Instantiate` after the NULL checks: `Err` holds the message to log (with the
    /// logger, which exists already) and fmi2Instantiate returns NULL.
    pub fn instantiate(
        instance_name: &str,
        fmu_type: fmi2Type,
        guid: &str,
        callbacks: &fmi2CallbackFunctions,
        logging_on: bool,
    ) -> Result<Instance, (Logger, String)> {
        let logger = Logger::new(callbacks, instance_name, logging_on);
        if instance_name.is_empty() {
            return Err((logger, "instanceName is empty".into()));
        }
        if fmu_type != fmi2CoSimulation && fmu_type != fmi2ModelExchange {
            return Err((
                logger,
                format!("fmuType {} is not a valid fmi2Type", fmu_type.0),
            ));
        }
        let expected = crate::variables::guid();
        if guid != expected {
            return Err((
                logger,
                format!("GUID {guid} does not match this FMU's GUID {expected}"),
            ));
        }
        let mut instance = Instance::new(logger, "fmi2Instantiate");
        instance.model_exchange = fmu_type == fmi2ModelExchange;
        Ok(instance)
    }

    pub fn get_status(&self, kind: fmi2StatusKind) -> FmiResult<Status> {
        Err(no_status("fmi2GetStatus", kind))
    }

    pub fn get_real_status(&self, kind: fmi2StatusKind) -> FmiResult<f64> {
        if kind == fmi2LastSuccessfulTime {
            Ok(self.core.last_successful_time())
        } else {
            Err(no_status("fmi2GetRealStatus", kind))
        }
    }

    pub fn get_integer_status(&self, kind: fmi2StatusKind) -> FmiResult<i32> {
        Err(no_status("fmi2GetIntegerStatus", kind))
    }

    /// `fmi2Terminated` is always false: the FMU never asks to end a simulation.
    pub fn get_boolean_status(&self, kind: fmi2StatusKind) -> FmiResult<bool> {
        if kind == fmi2Terminated {
            Ok(false)
        } else {
            Err(no_status("fmi2GetBooleanStatus", kind))
        }
    }

    pub fn get_string_status(&self, kind: fmi2StatusKind) -> FmiResult<()> {
        Err(no_status("fmi2GetStringStatus", kind))
    }

    pub fn cancel_step(&self) -> FmiResult {
        Err(Failure::error(
            "does not apply: no step is in progress, this FMU never returns fmi2Pending",
        ))
    }
}

fn no_status(function: &str, kind: fmi2StatusKind) -> Failure {
    let name = match kind {
        k if k == fmi2DoStepStatus => "fmi2DoStepStatus",
        k if k == fmi2PendingStatus => "fmi2PendingStatus",
        k if k == fmi2LastSuccessfulTime => "fmi2LastSuccessfulTime",
        k if k == fmi2Terminated => "fmi2Terminated",
        _ => return Failure::error(format!("{} is not an fmi2StatusKind", kind.0)),
    };
    if kind == fmi2DoStepStatus || kind == fmi2PendingStatus {
        Failure::error(format!(
            "{name} does not apply: this FMU never runs a step asynchronously (no fmi2Pending)"
        ))
    } else {
        Failure::error(format!("{name} is not a status kind of {function}"))
    }
}
