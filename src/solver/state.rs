//! The integrator's complete state as plain data, and the check that a state from
//! outside (bytes) is one an integrator can continue from.
//!
//! Everything that affects the future of a run is here: time, states, the step-size
//! proposal, the controller's memory, its flags, the tolerances, the work counters and,
//! while the integrator is ahead of its output point, the look-ahead (look_ahead.rs).
//! The Jacobian and the factorization are not: Rodas4 evaluates and factorizes them
//! afresh at the start of every step, so a restored run recomputes exactly the same ones.
//!
//! The byte format is the simulation's (src/simulation/state_codec.rs).

use super::look_ahead::LookAhead;
use super::{Stats, Tolerances};

/// Bit of [`IntegratorState::flags`]: the controller has an accepted step in its memory
/// (the Gustafsson predictor may use `h_acc`, `err_acc`).
pub const FLAG_HISTORY: u64 = 1;
/// Bit of [`IntegratorState::flags`]: the last attempt was rejected (no growth next).
pub const FLAG_REJECTED: u64 = 2;
/// Bit of [`IntegratorState::flags`]: the next step starts with an initial step-size estimate.
pub const FLAG_NEED_INIT: u64 = 4;
/// Bit of [`IntegratorState::flags`]: the input jumped at the step start; the first attempt
/// tries the carried proposal and may shrink below the usual ratio limit.
pub const FLAG_JUMP: u64 = 8;
const FLAGS_KNOWN: u64 = FLAG_HISTORY | FLAG_REJECTED | FLAG_NEED_INIT | FLAG_JUMP;

/// A snapshot of a [`super::Rodas4`]: restore it with `set_state` and the run continues
/// bit for bit.
#[derive(Clone, Debug, PartialEq)]
pub struct IntegratorState {
    /// The integrator's own time, s (past the output point when `look_ahead` is set).
    pub t: f64,
    /// The integrator's own state vector.
    pub y: Vec<f64>,
    /// Step size proposed for the next step.
    pub h: f64,
    /// Size of the last accepted step (Gustafsson predictor memory).
    pub h_acc: f64,
    /// Error norm of the last accepted step, at least 1e-2 (Gustafsson predictor memory).
    pub err_acc: f64,
    /// Controller flags (bits): 1 a step history exists, 2 the last step was rejected,
    /// 4 the next step must estimate its initial size, 8 the input jumped at the step start.
    pub flags: u64,
    /// Cumulative work counters.
    pub stats: Stats,
    /// Error weights.
    pub tol: Tolerances,
    /// The output point inside the last step and that step's continuous extension, while
    /// the integrator is ahead of the output point.
    pub look_ahead: Option<LookAhead>,
}

impl IntegratorState {
    /// Is this a state an integrator can continue from? Checks what bytes from outside
    /// could break: finite numbers, positive step sizes, known flags, tolerances, and a
    /// look-ahead whose output point lies inside its step, before the integrator's time.
    pub fn check(&self) -> Result<(), String> {
        let (t, h, h_acc, err_acc) = (self.t, self.h, self.h_acc, self.err_acc);
        if !t.is_finite() {
            return Err(format!("time {t} is not finite"));
        }
        if !(h.is_finite() && h > 0.0 && h_acc.is_finite() && h_acc >= 0.0) {
            return Err(format!("step sizes h = {h}, h_acc = {h_acc} are not valid"));
        }
        if !(err_acc.is_finite() && err_acc >= 0.0) {
            return Err(format!("error memory {err_acc} is not valid"));
        }
        if self.flags & !FLAGS_KNOWN != 0 {
            return Err(format!("unknown flags {:#x}", self.flags));
        }
        let tol = &self.tol;
        if !(tol.rtol.is_finite() && tol.rtol > 0.0)
            || tol.atol.len() != self.y.len()
            || tol.atol.iter().any(|a| !(a.is_finite() && *a >= 0.0))
        {
            return Err("tolerances are not positive and finite".into());
        }
        if let Some(i) = self.y.iter().position(|v| !v.is_finite()) {
            return Err(format!("y[{i}] is not finite"));
        }
        if let Some(la) = &self.look_ahead {
            let (t_out, t0, h_step) = (la.t_out, la.t0, la.h);
            // The output point lies inside the last step, before the integrator's time.
            let ordered = t0 <= t_out && t_out < t && t0 + h_step >= t_out;
            let finite = t0.is_finite() && t_out.is_finite() && h_step.is_finite();
            if !(finite && h_step > 0.0 && ordered) {
                return Err(format!(
                    "look-ahead t_out = {t_out}, step [{t0}, +{h_step}] does not fit t = {t}"
                ));
            }
            let dim = self.y.len();
            if [&la.y0, &la.d1, &la.d2].iter().any(|p| p.len() != dim) {
                return Err("look-ahead coefficients do not match the dimension".into());
            }
            if [&la.y0, &la.d1, &la.d2]
                .iter()
                .any(|p| p.iter().any(|v| !v.is_finite()))
            {
                return Err("look-ahead coefficients are not finite".into());
            }
        }
        Ok(())
    }
}
