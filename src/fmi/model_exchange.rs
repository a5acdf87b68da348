//! Model Exchange on the neutral instance, for every version: the importer's solver owns
//! time and the continuous states; the instance evaluates derivatives, outputs and the
//! exact directional derivatives there (src/simulation/model_exchange.rs). Each version
//! adds its exports, its call-order rows and the states it moves to (event mode,
//! continuous-time mode), which it passes in.
//!
//! The model has no events: its laws clamp where they leave their fitted windows, and
//! C_V is held below |u| = 0.25 V, which makes kinks of f (a jump of ∂f/∂y, f itself
//! continuous), not discontinuities; an importer's error control steps over a kink as the
//! FMU's own solver does. So there are no event indicators, no time events, and the event
//! iteration ends at once.

#![forbid(unsafe_code)]

use crate::simulation::{Known, Unknown};
use crate::variables::{state_index, variables, Slot};

use super::instance::Instance;
use super::status::{sim_failure, Failure, FmiResult, Status};
use super::version::Version;

/// What NewDiscreteStates reports: the event iteration is over, nothing changed.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EventInfo {
    pub new_discrete_states_needed: bool,
    pub terminate_simulation: bool,
    pub nominals_changed: bool,
    pub values_changed: bool,
    pub next_event_time: Option<f64>,
}

fn kind(me: bool) -> &'static str {
    if me {
        "Model Exchange"
    } else {
        "Co-Simulation"
    }
}

impl<V: Version> Instance<V> {
    /// Ok if the instance is of the kind `me` (Model Exchange if true); else the refusal
    /// naming both kinds.
    pub fn require_kind(&self, me: bool) -> Result<(), Failure> {
        if self.model_exchange == me {
            Ok(())
        } else {
            Err(Failure::error(format!(
                "a {} function; this instance was instantiated for {}",
                kind(me),
                kind(self.model_exchange)
            )))
        }
    }

    /// ExitInitializationMode of a Model Exchange instance: the state vector must be the
    /// modelDescription's; then as in Co-Simulation, into `event_mode`.
    pub fn exit_initialization_mode_me(&mut self, event_mode: V::State) -> FmiResult {
        self.core.check_model_exchange().map_err(sim_failure)?;
        self.core.initialize().map_err(sim_failure)?;
        let warnings = self.core.take_warnings();
        self.machine = event_mode;
        Ok(self.log_warnings(&warnings))
    }

    /// EnterEventMode, EnterContinuousTimeMode: a change of mode, nothing else.
    pub fn enter_mode(&mut self, mode: V::State) -> FmiResult {
        self.require_kind(true)?;
        self.machine = mode;
        Ok(Status::Ok)
    }

    /// NewDiscreteStates: no discrete states, no events.
    pub fn new_discrete_states(&mut self) -> FmiResult<EventInfo> {
        self.require_kind(true)?;
        Ok(EventInfo::default())
    }

    /// CompletedIntegratorStep: no event to enter, no step to end; the warnings of the
    /// laws driven beyond their range since the last call are logged here.
    pub fn completed_integrator_step(&mut self) -> FmiResult<Status> {
        self.require_kind(true)?;
        let warnings = self.core.take_warnings();
        Ok(self.log_warnings(&warnings))
    }

    pub fn set_time(&mut self, t: f64) -> FmiResult {
        self.require_kind(true)?;
        self.core.set_time(t).map_err(sim_failure)?;
        Ok(Status::Ok)
    }

    fn check_nx(&mut self, nx: usize, what: &str) -> Result<(), Failure> {
        self.core.prepare().map_err(sim_failure)?;
        let dim = self.core.state_vector().len();
        if nx != dim {
            return Err(Failure::error(format!(
                "{what} = {nx}, but the model has {dim} continuous states"
            )));
        }
        Ok(())
    }

    pub fn set_continuous_states(&mut self, x: &[f64]) -> FmiResult {
        self.require_kind(true)?;
        self.check_nx(x.len(), "nx")?;
        self.core.set_state_vector(x).map_err(sim_failure)?;
        Ok(Status::Ok)
    }

    pub fn get_continuous_states(&mut self, out: &mut [f64]) -> FmiResult {
        self.require_kind(true)?;
        self.check_nx(out.len(), "nx")?;
        out.copy_from_slice(self.core.state_vector());
        Ok(Status::Ok)
    }

    pub fn get_derivatives(&mut self, out: &mut [f64]) -> FmiResult {
        self.require_kind(true)?;
        self.check_nx(out.len(), "nx")?;
        let f = self.core.derivatives();
        if let Some(k) = f.iter().position(|v| !v.is_finite()) {
            return Err(Failure {
                status: Status::Discard,
                message: format!(
                    "the derivative of state {k} is not finite at time {} (the mass matrix is \
                 not positive definite there): reduce the step",
                    self.core.time()
                ),
            });
        }
        out.copy_from_slice(f);
        Ok(Status::Ok)
    }

    pub fn get_nominals(&mut self, out: &mut [f64]) -> FmiResult {
        self.require_kind(true)?;
        self.check_nx(out.len(), "nx")?;
        let nominals = self.core.nominals().map_err(sim_failure)?;
        out.copy_from_slice(&nominals);
        Ok(Status::Ok)
    }

    /// The FMU has no event indicators: only ni = 0 is accepted.
    pub fn get_event_indicators(&mut self, ni: usize) -> FmiResult {
        self.require_kind(true)?;
        if ni != 0 {
            return Err(Failure::error(format!(
                "ni = {ni}, but the FMU has no event indicators (numberOfEventIndicators=\"0\")"
            )));
        }
        Ok(Status::Ok)
    }

    /// GetDirectionalDerivative: `out = ∂unknowns/∂knowns · seed` from the exact
    /// linearization. Unknowns are outputs, state derivatives and (Model Exchange) states;
    /// knowns are inputs and (Model Exchange) continuous states.
    pub fn directional_derivative(
        &mut self,
        unknown_vrs: &[u32],
        known_vrs: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> FmiResult {
        V::check_lengths(known_vrs.len(), seed.len())?;
        V::check_lengths(unknown_vrs.len(), out.len())?;
        let (unknowns, knowns) = self.resolve(unknown_vrs, known_vrs)?;
        self.core
            .directional_derivative(&unknowns, &knowns, seed, out)
            .map_err(sim_failure)?;
        Ok(Status::Ok)
    }

    /// GetAdjointDerivative (FMI 3.0): `out = seedᵀ · ∂unknowns/∂knowns`, the same
    /// entries transposed.
    pub fn adjoint_derivative(
        &mut self,
        unknown_vrs: &[u32],
        known_vrs: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> FmiResult {
        V::check_lengths(unknown_vrs.len(), seed.len())?;
        V::check_lengths(known_vrs.len(), out.len())?;
        let (unknowns, knowns) = self.resolve(unknown_vrs, known_vrs)?;
        self.core
            .adjoint_derivative(&unknowns, &knowns, seed, out)
            .map_err(sim_failure)?;
        Ok(Status::Ok)
    }

    /// The unknowns and knowns of a partial-derivative call, checked.
    fn resolve(
        &mut self,
        unknown_vrs: &[u32],
        known_vrs: &[u32],
    ) -> Result<(Vec<Unknown>, Vec<Known>), Failure> {
        let me = self.model_exchange;
        let var = |vr: u32| {
            variables()
                .get(vr as usize)
                .ok_or_else(|| Failure::error(format!("unknown value reference {vr}")))
        };
        let mut unknowns = Vec::with_capacity(unknown_vrs.len());
        for &vr in unknown_vrs {
            let v = var(vr)?;
            unknowns.push(match v.slot {
                Slot::Output(id) => Unknown::Output(id),
                Slot::Derivative(k) => Unknown::Derivative(k),
                Slot::State(k) if me => Unknown::State(k),
                _ => {
                    return Err(Failure::error(format!(
                        "{} (value reference {vr}) is not an unknown: outputs{}",
                        v.name,
                        if me {
                            ", state derivatives and states"
                        } else {
                            " and state derivatives"
                        }
                    )))
                }
            });
        }
        let mut knowns = Vec::with_capacity(known_vrs.len());
        for &vr in known_vrs {
            let v = var(vr)?;
            let known = match (v.slot, state_index(vr)) {
                (Slot::Input(which), _) => Known::Input(which),
                (_, Some(k)) if me => Known::State(k),
                _ => {
                    return Err(Failure::error(format!(
                        "{} (value reference {vr}) is not a known: {}",
                        v.name,
                        if me {
                            "inputs and continuous states"
                        } else {
                            "in Co-Simulation the knowns are the inputs"
                        }
                    )))
                }
            };
            knowns.push(known);
        }
        // States and derivatives name the modelDescription's state vector.
        let by_state = unknowns.iter().any(|u| !matches!(u, Unknown::Output(_)))
            || knowns.iter().any(|k| matches!(k, Known::State(_)));
        if me || by_state {
            self.core.check_model_exchange().map_err(sim_failure)?;
        }
        Ok((unknowns, knowns))
    }
}
