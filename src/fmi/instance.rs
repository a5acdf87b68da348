//! One FMU instance of any version, in safe Rust: what is FMI's — the version's logger, its
//! call-order state and the name of the running function — around one [`Simulation`], the
//! core that owns parameters, experiment, inputs and numerics and every rule about them
//! (src/simulation/). The life cycle both versions share is written here once; each version
//! adds only its own calls (`impl Instance<Fmi2>` in `src/fmi2/instance.rs`, ...). Nothing
//! is global, so any number of instances run side by side, on any threads.
//!
//! Before ExitInitializationMode parameters may still change, and a getter of an output
//! or a calculated parameter builds the numerics on demand; ExitInitializationMode builds
//! them for good, so an invalid parameter is reported there (Error naming the parameter).

#![forbid(unsafe_code)]

use crate::simulation::{SimError, Simulation};

use super::handle::Tag;
use super::logging::{Category, Log};
use super::status::{sim_failure, Failure, FmiResult, Status};
use super::version::{Machine, Version};

pub struct Instance<V: Version> {
    pub logger: V::Logger,
    /// Name of the FMI function being executed, for messages logged from inside it.
    pub call: &'static str,
    /// Where the instance is in the version's call sequence.
    pub machine: V::State,
    pub core: Simulation,
    /// Instantiated for Model Exchange (src/fmi/model_exchange.rs), else Co-Simulation.
    pub model_exchange: bool,
}

impl<V: Version> Tag for Instance<V> {
    const MAGIC: u64 = V::INSTANCE_MAGIC;
}

impl<V: Version> Instance<V> {
    /// A new instance with the start values, in the instantiated state; `call` names the
    /// instantiate function.
    pub fn new(logger: V::Logger, call: &'static str) -> Instance<V> {
        Instance {
            logger,
            call,
            machine: V::State::INSTANTIATED,
            core: Simulation::with_start_values(),
            model_exchange: false,
        }
    }

    /// Log a message of the running function (its name first).
    pub fn log(&self, status: Status, category: Category, text: &str) {
        self.logger
            .log(status, category, &format!("{}: {text}", self.call));
    }

    /// Log each warning; Warning if there was one, else OK.
    pub fn log_warnings(&self, warnings: &[String]) -> Status {
        for w in warnings {
            self.log(Status::Warning, Category::StatusWarning, w);
        }
        if warnings.is_empty() {
            Status::Ok
        } else {
            Status::Warning
        }
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> FmiResult {
        self.logger
            .set_debug_logging(on, categories)
            .map_err(Failure::error)?;
        Ok(Status::Ok)
    }

    /// The experiment (FMI 2.0 fmi2SetupExperiment; part of FMI 3.0's
    /// EnterInitializationMode). A tolerance overrides the `rtol` parameter, clamped into
    /// its range with a warning: the core's rule.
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
        self.machine = V::State::INITIALIZATION_MODE;
        Ok(Status::Ok)
    }

    /// Builds the numerics for good. An invalid parameter is an Error: the FMI 2.0
    /// instance stays in initializationMode (correct it, call again), the FMI 3.0 one goes
    /// to Terminated by its error rule.
    pub fn exit_initialization_mode(&mut self) -> FmiResult {
        self.core.initialize().map_err(sim_failure)?;
        let warnings = self.core.take_warnings();
        self.machine = V::State::STEPPING;
        Ok(self.log_warnings(&warnings))
    }

    /// DoStep: from the FMU's time to `current + h`, exactly. On a solver failure the
    /// result is a Discard and the instance is in the step-failed state;
    /// [`Simulation::last_successful_time`] is then the last good time.
    pub fn do_step(&mut self, current: f64, h: f64) -> FmiResult {
        let solver_log = self.logger.is_enabled(Category::Solver);
        let report = self.core.do_step_reported(current, h, solver_log);
        if let Some(line) = &report.work {
            self.log(Status::Ok, Category::Solver, line);
        }
        let status = self.log_warnings(&report.warnings);
        match report.result {
            Ok(()) => Ok(status),
            Err(e) => {
                if matches!(e, SimError::Solver { .. }) {
                    self.machine = V::State::STEP_FAILED;
                }
                Err(sim_failure(e))
            }
        }
    }

    pub fn terminate(&mut self) -> FmiResult {
        self.machine = V::State::TERMINATED;
        Ok(Status::Ok)
    }

    /// Back to the start values and instantiated; the logging settings stay.
    pub fn reset(&mut self) -> FmiResult {
        self.machine = V::State::INSTANTIATED;
        self.core = Simulation::with_start_values();
        Ok(Status::Ok)
    }
}
