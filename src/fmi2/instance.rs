//! One FMU instance, in safe Rust: life cycle, experiment set-up, initialization,
//! `fmi2DoStep`, status queries and the in-memory FMU state. The variable get/set
//! dispatch is in `dispatch.rs`, the FMU-state format's FMI 2 identity in `fmu_state.rs`.
//!
//! An instance is what is FMI's — the logger, the call-order state and the name (in the
//! logger) — around one [`Simulation`], the core that owns parameters, experiment,
//! inputs and numerics and every rule about them (src/simulation/). Nothing is global,
//! so any number of instances run side by side, on any threads.
//!
//! In `instantiated` and `initializationMode` parameters may still change, and a getter
//! of an output or a calculated parameter builds the numerics on demand;
//! `fmi2ExitInitializationMode` builds them for good, so an invalid parameter is
//! reported there (fmi2Error naming the parameter).

use crate::simulation::{SimError, Simulation};

use super::categories::Category;
use super::fmu_state::Saved;
use super::logger::Logger;
use super::state_machine::MachineState;
use super::types::fmi2Status::{self, *};
use super::types::{
    fmi2CallbackFunctions, fmi2CoSimulation, fmi2DoStepStatus, fmi2LastSuccessfulTime,
    fmi2ModelExchange, fmi2PendingStatus, fmi2StatusKind, fmi2Terminated, fmi2Type,
};

/// A call that did not succeed: the status to return and the text to log.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    pub status: fmi2Status,
    pub message: String,
}

impl Failure {
    pub fn error(message: impl Into<String>) -> Failure {
        Failure {
            status: fmi2Error,
            message: message.into(),
        }
    }
}

/// `Ok` is fmi2OK or fmi2Warning (the warning already logged); `Err` is logged by the
/// boundary, prefixed with the function name.
pub type FmiResult<T = fmi2Status> = Result<T, Failure>;

/// A [`SimError`] as an FMI failure: solver trouble is a Discard, the rest an Error.
pub fn sim_failure(e: SimError) -> Failure {
    let status = match e {
        SimError::Solver { .. } => fmi2Discard,
        _ => fmi2Error,
    };
    Failure {
        status,
        message: e.to_string(),
    }
}

pub struct Instance {
    pub logger: Logger,
    /// Name of the FMI function being executed, for messages logged from inside it.
    pub call: &'static str,
    /// Where the instance is in the FMI 2.0 Co-Simulation call sequence.
    pub machine: MachineState,
    pub core: Simulation,
}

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
        if fmu_type == fmi2ModelExchange {
            return Err((
                logger,
                "fmuType fmi2ModelExchange is not supported: this FMU is Co-Simulation only".into(),
            ));
        }
        if fmu_type != fmi2CoSimulation {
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
        Ok(Instance {
            logger,
            call: "fmi2Instantiate",
            machine: MachineState::Instantiated,
            core: Simulation::with_start_values(),
        })
    }

    pub fn log(&self, status: fmi2Status, category: Category, text: &str) {
        self.logger
            .log(status, category, &format!("{}: {text}", self.call));
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> FmiResult {
        self.logger
            .set_debug_logging(on, categories)
            .map_err(Failure::error)?;
        Ok(fmi2OK)
    }

    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> FmiResult {
        let warnings = self
            .core
            .setup_experiment(tolerance, start_time, stop_time)
            .map_err(sim_failure)?;
        Ok(self.log_warnings(&warnings))
    }

    pub fn enter_initialization_mode(&mut self) -> FmiResult {
        self.machine = MachineState::InitializationMode;
        Ok(fmi2OK)
    }

    /// Builds the numerics for good; an invalid parameter keeps the instance in
    /// initializationMode, so the importer may correct it and call again.
    pub fn exit_initialization_mode(&mut self) -> FmiResult {
        self.core.initialize().map_err(sim_failure)?;
        let warnings = self.core.take_warnings();
        self.machine = MachineState::StepComplete;
        Ok(self.log_warnings(&warnings))
    }

    pub(super) fn log_warnings(&self, warnings: &[String]) -> fmi2Status {
        for w in warnings {
            self.log(fmi2Warning, Category::StatusWarning, w);
        }
        if warnings.is_empty() {
            fmi2OK
        } else {
            fmi2Warning
        }
    }

    /// `fmi2DoStep`: from the FMU's time to `current + h`, exactly.
    pub fn do_step(&mut self, current: f64, h: f64) -> FmiResult {
        let solver_log = self.logger.is_enabled(Category::Solver);
        let report = self.core.do_step_reported(current, h, solver_log);
        if let Some(line) = &report.work {
            self.log(fmi2OK, Category::Solver, line);
        }
        let status = self.log_warnings(&report.warnings);
        match report.result {
            Ok(()) => Ok(status),
            Err(e) => {
                if matches!(e, SimError::Solver { .. }) {
                    self.machine = MachineState::StepFailed;
                }
                Err(sim_failure(e))
            }
        }
    }

    pub fn terminate(&mut self) -> FmiResult {
        self.machine = MachineState::Terminated;
        Ok(fmi2OK)
    }

    /// Back to the start values and `instantiated`; the logging settings stay.
    pub fn reset(&mut self) -> FmiResult {
        self.machine = MachineState::Instantiated;
        self.core = Simulation::with_start_values();
        Ok(fmi2OK)
    }

    pub fn get_status(&self, kind: fmi2StatusKind) -> FmiResult<fmi2Status> {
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

    /// `fmi2SetFMUstate`: the instance takes over the whole saved state, including its
    /// parameters, so a state of any instance of this FMU fits (whatever its `n`).
    pub fn set_fmu_state(&mut self, state: &Saved) -> FmiResult {
        self.machine = state.machine;
        self.core = state.core.clone();
        Ok(fmi2OK)
    }

    /// `fmi2GetFMUstate`: everything but the identity (name, logger).
    pub fn fmu_state(&self) -> Saved {
        Saved {
            machine: self.machine,
            core: self.core.clone(),
        }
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
