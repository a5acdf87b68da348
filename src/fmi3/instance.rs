//! One FMI 3.0 Co-Simulation instance, in safe Rust: life cycle, fmi3DoStep and the FMU
//! state. The numerics and everything an FMU state captures are the same [`Dynamic`] the
//! FMI 2.0 layer uses (parameters, experiment, inputs, the simulation), so both FMUs run
//! the very same computation; only the state machine, the logger and the C types differ.
//! Get/set is in `dispatch.rs`, the state's byte format in `fmu_state.rs`.

use crate::fmi2::categories::Category;
use crate::fmi2::instance::{sim_failure, Dynamic, Failure, FmiResult};
use crate::fmi2::types::fmi2Status::{self, *};
use crate::simulation::SimError;
use crate::variables::InputVar;

use super::logger::Logger;
use super::state_machine::MachineState;
use super::types::{fmi3InstanceEnvironment, fmi3LogMessageCallback};

/// The instantiation token of the FMI 3.0 FMU: the interface's GUID, which changes with
/// every change of a variable, unit or the crate version (`crate::variables::guid`).
pub fn instantiation_token() -> String {
    crate::variables::guid()
}

/// What fmi3DoStep reports besides its status.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepReport {
    pub last_successful_time: f64,
}

pub struct Instance {
    pub logger: Logger,
    /// Name of the FMI function being executed, for messages logged from inside it.
    pub call: &'static str,
    pub machine: MachineState,
    pub d: Dynamic,
}

/// Relative tolerance for comparing communication points and the stop time, as in FMI 2.0
/// (docs/importers.md, items 3 to 5).
const TIME_RTOL: f64 = 1e-12;

fn time_close(a: f64, b: f64) -> bool {
    (a - b).abs() <= TIME_RTOL * a.abs().max(b.abs()).max(1.0)
}

/// `[min, max]` of the `rtol` parameter in the variable table.
fn rtol_range() -> (f64, f64) {
    let v = crate::variables::by_name("rtol");
    let lo = v.and_then(|v| v.min).unwrap_or(f64::MIN_POSITIVE);
    let hi = v.and_then(|v| v.max).unwrap_or(1.0);
    (lo, hi)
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
        let logger = Logger::new(a.log_message, a.env, a.instance_name, a.logging_on);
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
            d: Dynamic::start(),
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
    /// parameter, clamped into its range with a warning, exactly as in FMI 2.0.
    pub fn enter_initialization_mode(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> FmiResult {
        if let Some(tol) = tolerance {
            if !(tol > 0.0 && tol.is_finite()) {
                return Err(Failure::error(format!(
                    "tolerance {tol} must be positive and finite"
                )));
            }
        }
        if !start_time.is_finite() {
            return Err(Failure::error(format!(
                "startTime {start_time} is not finite"
            )));
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                return Err(Failure::error(format!(
                    "stopTime {stop} must be finite and not before startTime {start_time}"
                )));
            }
        }
        let mut status = fmi2OK;
        let tolerance = tolerance.map(|tol| {
            let (lo, hi) = rtol_range();
            let clamped = tol.clamp(lo, hi);
            if clamped != tol {
                self.log(
                    fmi2Warning,
                    Category::StatusWarning,
                    &format!("tolerance {tol:e} is outside [{lo:e}, {hi:e}]; using {clamped:e}"),
                );
                status = fmi2Warning;
            }
            clamped
        });
        self.d.tolerance = tolerance;
        self.d.start_time = start_time;
        self.d.stop_time = stop_time;
        self.d.last_successful_time = start_time;
        self.d.sim = None;
        self.machine = MachineState::InitializationMode;
        Ok(status)
    }

    /// Builds the simulation for good; an invalid parameter is an fmi3Error (and so, by the
    /// FMI 3.0 rule, ends in Terminated: fmi3Reset, correct it, initialize again).
    pub fn exit_initialization_mode(&mut self) -> FmiResult {
        let sim = self.d.sim()?;
        let time = sim.time();
        let warnings = sim.take_warnings();
        self.d.last_successful_time = time;
        self.machine = MachineState::StepMode;
        Ok(self.log_warnings(&warnings))
    }

    /// `fmi3DoStep`: from the FMU's time to `current + h`, exactly; inputs held over the
    /// step (FMI 3.0 has no input derivatives). On a solver failure the result is a
    /// Discard with the last good time in `report`.
    pub fn do_step(&mut self, current: f64, h: f64, report: &mut StepReport) -> FmiResult {
        report.last_successful_time = self.d.last_successful_time;
        if !(h > 0.0 && h.is_finite()) {
            return Err(Failure::error(format!(
                "communicationStepSize {h} must be positive and finite"
            )));
        }
        if !current.is_finite() {
            return Err(Failure::error(format!(
                "currentCommunicationPoint {current} is not finite"
            )));
        }
        let stop_time = self.d.stop_time;
        let sim = self.d.sim()?;
        let t = sim.time();
        if !time_close(current, t) {
            return Err(Failure::error(format!(
                "currentCommunicationPoint {current} is not the FMU's time {t}"
            )));
        }
        let t_end = current + h;
        let step = if current == t { h } else { t_end - t };
        if let Some(stop) = stop_time {
            if t_end > stop && !time_close(t_end, stop) {
                return Err(Failure::error(format!(
                    "the step from {current} by {h} ends at {t_end}, past stopTime {stop}"
                )));
            }
        }
        if step.is_nan() || step <= 0.0 {
            return Err(Failure::error(format!(
                "the step from the FMU's time {t} to {t_end} is empty"
            )));
        }
        for which in InputVar::ALL {
            sim.set_input_derivative(which, 0.0);
        }
        let stats_before = sim.stats();
        let result = sim.do_step(step);
        let Some(sim) = self.d.sim.as_mut() else {
            return Err(Failure::error("internal: simulation missing after step"));
        };
        for which in InputVar::ALL {
            self.d.inputs[which.index()] = sim.input(which);
        }
        let warnings = sim.take_warnings();
        let stats_after = sim.stats();
        let time_after = sim.time();
        match result {
            Ok(()) => {
                self.d.last_successful_time = time_after;
                report.last_successful_time = time_after;
                if self.logger.is_enabled(Category::Solver) {
                    self.log(
                        fmi2OK,
                        Category::Solver,
                        &format!(
                            "t = {t} -> {time_after}: {} steps, {} rejected, {} rhs, {} Jacobians, {} LU, {} solves",
                            stats_after.steps - stats_before.steps,
                            stats_after.rejected - stats_before.rejected,
                            stats_after.rhs_evals - stats_before.rhs_evals,
                            stats_after.jac_evals - stats_before.jac_evals,
                            stats_after.lu_decomps - stats_before.lu_decomps,
                            stats_after.solves - stats_before.solves,
                        ),
                    );
                }
                Ok(self.log_warnings(&warnings))
            }
            Err(e) => {
                self.log_warnings(&warnings);
                let failure = sim_failure(&e);
                if let SimError::Solver {
                    last_successful_time,
                    ..
                } = e
                {
                    self.d.last_successful_time = last_successful_time;
                    report.last_successful_time = last_successful_time;
                    self.machine = MachineState::StepDiscarded;
                }
                Err(failure)
            }
        }
    }

    pub fn terminate(&mut self) -> FmiResult {
        self.machine = MachineState::Terminated;
        Ok(fmi2OK)
    }

    /// Back to the start values and Instantiated; the logging settings stay.
    pub fn reset(&mut self) -> FmiResult {
        self.d = Dynamic::start();
        self.machine = MachineState::Instantiated;
        Ok(fmi2OK)
    }

    /// The FMU state: the machine state and the whole [`Dynamic`].
    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            machine: self.machine,
            d: self.d.clone(),
        }
    }

    /// `fmi3SetFMUState`: the instance takes over the whole saved state, parameters and
    /// machine state included; a state saved before initialization stays uninitialized.
    pub fn restore(&mut self, s: &Snapshot) -> FmiResult {
        self.machine = s.machine;
        self.d = s.d.clone();
        Ok(fmi2OK)
    }

    /// Why a function of fmi3Functions.h does not apply to this FMU.
    pub fn not_provided(&self, why: &str) -> FmiResult {
        Err(Failure::error(format!("not provided: {why}")))
    }
}

/// What an FMI 3.0 FMU state holds.
#[derive(Clone, Debug)]
pub struct Snapshot {
    pub machine: MachineState,
    pub d: Dynamic,
}
