//! One FMI 3.0 Co-Simulation instance, in safe Rust: life cycle, fmi3DoStep and the FMU
//! state. The instance is what is FMI 3.0's — the logger, the call-order state and the name
//! (in the logger) — around the same [`Simulation`] core the FMI 2.0 layer uses, which owns
//! parameters, experiment, inputs and numerics and every rule about them (src/simulation/),
//! so both FMUs run the very same computation. Get/set is in `dispatch.rs`, the state's
//! FMI 3.0 identity in `fmu_state.rs`.

use crate::fmi2::categories::Category;
use crate::fmi2::instance::{sim_failure, Failure, FmiResult};
use crate::fmi2::types::fmi2Status::{self, *};
use crate::simulation::{SimError, Simulation};

use super::fmu_state::Saved;
use super::logger::Logger;
use super::state_machine::MachineState;
use super::types::{fmi3InstanceEnvironment, fmi3LogMessageCallback};

/// The instantiation token of the FMI 3.0 FMU: the interface's GUID, which changes with
/// every change of a variable, unit or the crate version (`crate::variables::guid`).
pub fn instantiation_token() -> String {
    crate::variables::guid()
}

pub struct Instance {
    pub logger: Logger,
    /// Name of the FMI function being executed, for messages logged from inside it.
    pub call: &'static str,
    /// Where the instance is in the FMI 3.0 Co-Simulation call sequence.
    pub machine: MachineState,
    pub core: Simulation,
}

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
        let expected = instantiation_token();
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
        Ok(Instance {
            logger,
            call: "fmi3InstantiateCoSimulation",
            machine: MachineState::Instantiated,
            core: Simulation::with_start_values(),
        })
    }

    /// Log a message of the running function (its name first).
    pub fn log(&self, status: fmi2Status, category: Category, text: &str) {
        self.logger.log(
            super::boundary::status3(status),
            category,
            &format!("{}: {text}", self.call),
        );
    }

    pub fn log_warnings(&self, warnings: &[String]) -> fmi2Status {
        for w in warnings {
            self.log(fmi2Warning, Category::StatusWarning, w);
        }
        if warnings.is_empty() {
            fmi2OK
        } else {
            fmi2Warning
        }
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> FmiResult {
        self.logger
            .set_debug_logging(on, categories)
            .map_err(Failure::error)?;
        Ok(fmi2OK)
    }

    /// `fmi3EnterInitializationMode`: the experiment (FMI 2.0's fmi2SetupExperiment) and
    /// the step into Initialization Mode in one call. A tolerance overrides the `rtol`
    /// parameter, clamped into its range with a warning: the core's rule, as in FMI 2.0.
    pub fn enter_initialization_mode(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> FmiResult {
        let warnings = self
            .core
            .setup_experiment(tolerance, start_time, stop_time)
            .map_err(sim_failure)?;
        let status = self.log_warnings(&warnings);
        self.machine = MachineState::InitializationMode;
        Ok(status)
    }

    /// Builds the simulation for good; an invalid parameter is an fmi3Error (and so, by the
    /// FMI 3.0 rule, ends in Terminated: fmi3Reset, correct it, initialize again).
    pub fn exit_initialization_mode(&mut self) -> FmiResult {
        self.core.initialize().map_err(sim_failure)?;
        let warnings = self.core.take_warnings();
        self.machine = MachineState::StepMode;
        Ok(self.log_warnings(&warnings))
    }

    /// `fmi3DoStep`: from the FMU's time to `current + h`, exactly; inputs held over the
    /// step (FMI 3.0 has no input derivatives, so the core's slopes stay 0). On a solver
    /// failure the result is a Discard; [`Simulation::last_successful_time`] is then the
    /// last good time, which the export reports.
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
                    self.machine = MachineState::StepDiscarded;
                }
                Err(sim_failure(e))
            }
        }
    }

    pub fn terminate(&mut self) -> FmiResult {
        self.machine = MachineState::Terminated;
        Ok(fmi2OK)
    }

    /// Back to the start values and Instantiated; the logging settings stay.
    pub fn reset(&mut self) -> FmiResult {
        self.machine = MachineState::Instantiated;
        self.core = Simulation::with_start_values();
        Ok(fmi2OK)
    }

    /// `fmi3GetFMUState`: everything but the identity (name, logger).
    pub fn snapshot(&self) -> Saved {
        Saved {
            machine: self.machine,
            core: self.core.clone(),
        }
    }

    /// `fmi3SetFMUState`: the instance takes over the whole saved state, parameters and
    /// machine state included; a state saved before initialization stays uninitialized.
    pub fn restore(&mut self, s: &Saved) -> FmiResult {
        self.machine = s.machine;
        self.core = s.core.clone();
        Ok(fmi2OK)
    }

    /// Why a function of fmi3Functions.h does not apply to this FMU.
    pub fn not_provided(&self, why: &str) -> FmiResult {
        Err(Failure::error(format!("not provided: {why}")))
    }
}
