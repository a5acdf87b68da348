//! The numerics of one instance: the model ([`Actuator`]), the integrator ([`Rodas4`]),
//! the input function the integrator assumed, the cached outputs and the warning record.
//!
//! Communication points that change nothing cost almost nothing: the integrator steps past
//! `time() + h` (`Rodas4::advance_past`) and reports the state there from its continuous
//! extension; the next step continues from the integrator's own state when the input
//! over it is the very function the steps assumed (the same held value, or the same ramp,
//! bit for bit). A changed input value is a discontinuity of the right-hand side: the
//! integrator lands on the communication point, so that no step straddles the jump, and
//! its first step from there tries the carried step size, with its own error estimate to
//! tell a small change from a large one (`notify_discontinuity`); a changed slope only
//! lands it.
//! A step that starts with such a change lands exactly on its end (the importer is
//! likely to change the input again there, and a look-ahead would be thrown away).
//!
//! The look-ahead is not bounded by the experiment's stop time: the model is defined for
//! every t, one step past the stop time costs one step, and the FMU and the safe core
//! then take the same steps whatever stop time the importer declares.

use std::cell::{OnceCell, RefCell};

use crate::model::{
    scale, Actuator, ClampEvents, Constants, Input, InputVar, Linearization, Outputs, Params,
};
use crate::solver::{OdeSystem, Rodas4, SolverError};

use super::SimError;

/// Default bound on solver step attempts per `do_step`.
pub const DEFAULT_MAX_STEPS: u64 = 100_000;

/// The work budget of one `do_step` of `h` seconds, in solver step attempts (accepted or
/// rejected): ([`BUDGET_BASE`] + [`BUDGET_PER_SECOND`]·h)·max(1, (10⁻⁶/rtol)^¼), at most
/// `max_steps`. The factor follows the step count of the 4th-order method, which grows as
/// rtol^(−¼) below the default tolerance. Counted, never timed, so a run ends the same
/// way on every machine. Normal runs stay far below it (docs/reliability.md gives the
/// measured work); a step that can only crawl, e.g. under a tip force far beyond EI/L²,
/// ends with [`SimError::Solver`] and says why.
pub fn step_budget(h: f64, rtol: f64, max_steps: u64) -> u64 {
    // sqrt(sqrt(·)), not powf(0.25): IEEE-exact, so the budget is the same on every platform.
    let tolerance_factor = (1e-6 / rtol).sqrt().sqrt().max(1.0);
    let budget = (BUDGET_BASE as f64 + BUDGET_PER_SECOND as f64 * h) * tolerance_factor;
    if budget < max_steps as f64 {
        budget as u64
    } else {
        max_steps
    }
}

/// Step attempts every `do_step` may use, whatever its length (start-up after a jump).
pub const BUDGET_BASE: u64 = 2_000;
/// Step attempts per simulated second beyond the base: a mean step of 100 µs.
pub const BUDGET_PER_SECOND: u64 = 10_000;

fn event_bits(e: ClampEvents) -> u64 {
    e.sigma_top as u64 | (e.sigma_bot as u64) << 1 | (e.c_v as u64) << 2 | (e.e_p as u64) << 3
}

#[derive(Clone, Debug)]
pub(super) struct Numerics {
    /// The model. Behind a RefCell so that `outputs(&self)` can evaluate it on demand;
    /// everything else reaches it through `get_mut` (no run-time borrow).
    actuator: RefCell<Actuator>,
    /// The calculated parameters (a copy of the model's, readable without a borrow).
    constants: Constants,
    solver: Rodas4,
    /// The input function the integrator's steps assumed (`Input::at`), from the last
    /// landing or restart on.
    pub(super) assumed: Input,
    /// The inputs held now, as the outputs see them.
    held: [f64; 3],
    /// The outputs at (time, state, held inputs), once computed; emptied by every change.
    outputs: OnceCell<Outputs>,
    /// The state derivatives and the linearization there, the same way (Model Exchange,
    /// directional derivatives).
    derivatives: OnceCell<Vec<f64>>,
    linearization: OnceCell<Linearization>,
    /// Laws already warned about in this run (bits of `event_bits`).
    pub(super) warned: u64,
    /// Laws clamped since the last `take_warnings`.
    pub(super) pending: u64,
    /// Inputs already named as far outside the physical scale (bit = input index), and
    /// the warnings not yet taken.
    pub(super) inputs_warned: u8,
    input_warnings: Vec<String>,
}

impl Numerics {
    /// The model at rest (docs/model.md §5 initial state) at `start_time`, the inputs zero.
    pub(super) fn new(params: Params, rtol: f64, start_time: f64) -> Result<Self, SimError> {
        let actuator = Actuator::new(params).map_err(|e| SimError::Param {
            parameter: e.parameter,
            message: e.message,
        })?;
        let dim = actuator.dim();
        let mut solver = Rodas4::new(dim, actuator.tolerances(rtol));
        let mut y0 = vec![0.0; dim];
        actuator.initial_state(&mut y0);
        solver.reset(start_time, &y0);
        Ok(Numerics {
            constants: actuator.constants().clone(),
            actuator: RefCell::new(actuator),
            solver,
            assumed: Input {
                t0: start_time,
                ..Input::default()
            },
            held: [0.0; 3],
            outputs: OnceCell::new(),
            derivatives: OnceCell::new(),
            linearization: OnceCell::new(),
            warned: 0,
            pending: 0,
            inputs_warned: 0,
            input_warnings: Vec::new(),
        })
    }

    pub(super) fn time(&self) -> f64 {
        self.solver.t()
    }

    pub(super) fn solver(&self) -> &Rodas4 {
        &self.solver
    }

    pub(super) fn solver_mut(&mut self) -> &mut Rodas4 {
        &mut self.solver
    }

    pub(super) fn dim(&mut self) -> usize {
        self.actuator.get_mut().dim()
    }

    pub(super) fn constants(&self) -> &Constants {
        &self.constants
    }

    /// The outputs at `time()`, evaluated on the first call after a change.
    pub(super) fn outputs(&self) -> &Outputs {
        self.outputs.get_or_init(|| {
            let mut out = Outputs::default();
            self.with_held_model(|act, t, y| act.outputs(t, y, &mut out));
            out
        })
    }

    /// Empty the caches of everything computed at (time, state, held inputs).
    fn invalidate(&mut self) {
        self.outputs.take();
        self.derivatives.take();
        self.linearization.take();
    }

    /// The model at (time, state, held inputs): what the caches are computed with.
    fn with_held_model<T>(&self, f: impl FnOnce(&mut Actuator, f64, &[f64]) -> T) -> Option<T> {
        // Only these getters borrow at run time, and never re-entrantly.
        let mut act = self.actuator.try_borrow_mut().ok()?;
        let t = self.solver.t();
        act.set_input(held(t, &self.held));
        Some(f(&mut act, t, self.solver.y()))
    }

    /// The state derivatives ẏ = f(t, y) at `time()` for the held inputs (once per change).
    pub(super) fn derivatives(&self) -> &[f64] {
        self.derivatives.get_or_init(|| {
            let mut f = vec![0.0; self.solver.dim()];
            self.with_held_model(|act, t, y| act.rhs(t, y, &mut f));
            f
        })
    }

    /// The exact linearization at `time()` for the held inputs (once per change).
    pub(super) fn linearization(&self) -> &Linearization {
        self.linearization.get_or_init(|| {
            let mut lin = Linearization::zeros(self.solver.dim());
            self.with_held_model(|act, t, y| act.linearize(t, y, &mut lin));
            lin
        })
    }

    /// Model Exchange: the importer sets time and state; the integrator restarts there
    /// (cold), and the inputs hold from `t` on.
    pub(super) fn set_point(&mut self, t: f64, y: &[f64]) {
        self.solver.reset(t, y);
        self.assumed = held(t, &self.held);
        self.invalidate();
    }

    /// The model (Model Exchange: nominals, parameters of the state layout).
    pub(super) fn actuator(&mut self) -> &mut Actuator {
        self.actuator.get_mut()
    }

    /// Hold `value` of `which` (the outputs are recomputed when next read).
    pub(super) fn input_set(&mut self, which: InputVar, value: f64) {
        let k = which.index();
        if value.to_bits() == self.held[k].to_bits() {
            return;
        }
        self.held[k] = value;
        self.check_scale(which, value);
        self.invalidate();
    }

    /// The held inputs of a restored state, as they were (no new warnings).
    pub(super) fn held_restore(&mut self, inputs: [f64; 3]) {
        self.held = inputs;
        self.invalidate();
    }

    /// Name an input far outside the physical scale (src/model/scale.rs), once per
    /// input and run.
    fn check_scale(&mut self, which: InputVar, value: f64) {
        let bit = 1 << which.index();
        if self.inputs_warned & bit != 0 {
            return;
        }
        let a = self.actuator.get_mut();
        let (p, c) = (a.params(), a.constants());
        let warning = match which {
            InputVar::U => scale::voltage_warning("U", value, p),
            InputVar::FTipX => scale::force_warning("F_tip_x", value, p, c),
            InputVar::FTipY => scale::force_warning("F_tip_y", value, p, c),
        };
        if let Some(w) = warning {
            self.inputs_warned |= bit;
            self.input_warnings.push(w);
        }
    }

    pub(super) fn take_input_warnings(&mut self) -> Vec<String> {
        std::mem::take(&mut self.input_warnings)
    }

    pub(super) fn take_warnings(&mut self) -> Vec<String> {
        let mut out = self.take_input_warnings();
        // Events raised by an `outputs` evaluation are in the model's record too.
        let actuator = self.actuator.get_mut();
        self.pending |= event_bits(actuator.take_clamp_events());
        let new = self.pending & !self.warned;
        self.warned |= self.pending;
        self.pending = 0;
        let params = actuator.params();
        out.extend(
            (0..4)
                .filter(|b| new & (1 << b) != 0)
                .map(|b| scale::law_warning(b, params)),
        );
        out
    }

    /// Advance by `h` (checked by the caller: positive, and `time() + h > time()`), the
    /// inputs ramped with `slopes`; afterwards `inputs` hold their values at the time
    /// reached, as the model computed them.
    pub(super) fn step(
        &mut self,
        h: f64,
        rtol: f64,
        max_steps: u64,
        inputs: &mut [f64; 3],
        slopes: &[f64; 3],
    ) -> Result<(), SimError> {
        let t0 = self.solver.t();
        let t_end = t0 + h;
        // An importer that changed an input at this point will likely change it at the
        // next one too (a control loop): then steps land on t_end, as a look-ahead past it
        // would be thrown away; after an unchanged point they may step past it.
        let changed = self.assume_input(t0, inputs, slopes);
        let horizon = if changed { t_end } else { f64::INFINITY };
        let actuator = self.actuator.get_mut();
        actuator.set_input(self.assumed);
        let mut sys = Driven {
            actuator,
            ramped: self.assumed.du != 0.0 || self.assumed.df_tip.iter().any(|s| *s != 0.0),
        };
        let budget = step_budget(h, rtol, max_steps);
        let result = self.solver.advance_past(&mut sys, t_end, horizon, budget);
        // The inputs now hold their values at the time reached (t_end, or the last
        // accepted time on failure); the ramp is over either way.
        let reached = self.solver.t();
        let (u, f) = self.assumed.at(reached);
        for (k, v) in [u, f[0], f[1]].into_iter().enumerate() {
            if slopes[k] != 0.0 {
                inputs[k] = v;
            }
        }
        self.held = *inputs;
        self.invalidate();
        result.map_err(|e| {
            let mut message = e.to_string();
            if budget < max_steps && matches!(e, SolverError::TooManySteps { .. }) {
                message.push_str(&format!(
                    ": the work budget of this doStep ({h} s at rtol {rtol:e}: {BUDGET_BASE} + \
                     {BUDGET_PER_SECOND} step attempts per simulated second, more below rtol \
                     1e-6) is spent; the solver crawls, typically because an input is far \
                     outside the physical scale (see the warnings). Restore a saved state and \
                     continue with smaller inputs or shorter steps"
                ));
            }
            SimError::Solver {
                message,
                last_successful_time: reached,
            }
        })
    }

    /// Decide what the integrator may assume for the step from `t0`: when the inputs and
    /// slopes give the function it assumed already (bit for bit), it continues; a new
    /// value is a jump (land on `t0`, `notify_discontinuity`); new slopes alone are a kink
    /// (land on `t0`). Returns whether the function changed.
    fn assume_input(&mut self, t0: f64, inputs: &[f64; 3], slopes: &[f64; 3]) -> bool {
        let wanted = Input {
            t0,
            u: inputs[0],
            du: slopes[0],
            f_tip: [inputs[1], inputs[2]],
            df_tip: [slopes[1], slopes[2]],
        };
        let (u, f) = self.assumed.at(t0);
        let same =
            |a: [f64; 3], b: [f64; 3]| a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits());
        let a = &self.assumed;
        let values_kept = same([u, f[0], f[1]], *inputs);
        let slopes_kept = same([a.du, a.df_tip[0], a.df_tip[1]], *slopes);
        if !values_kept {
            self.solver.notify_discontinuity();
            self.assumed = wanted;
        } else if !slopes_kept {
            self.solver.land();
            self.assumed = wanted;
        }
        !(values_kept && slopes_kept)
    }
}

/// The inputs held at `values` from `t0` on.
fn held(t0: f64, values: &[f64; 3]) -> Input {
    Input {
        t0,
        u: values[0],
        du: 0.0,
        f_tip: [values[1], values[2]],
        df_tip: [0.0; 2],
    }
}

/// The actuator as the integrator sees it during one step. The model is autonomous
/// but for the input ramp, so with held inputs ∂f/∂t is exactly zero and its evaluation
/// (a full model evaluation, 7.5 % of the default run's instructions) is skipped. The
/// model's own ∂f/∂t is then ±0 in every component, which adds nothing: the results are
/// bit-identical either way.
struct Driven<'a> {
    actuator: &'a mut Actuator,
    ramped: bool,
}

impl OdeSystem for Driven<'_> {
    fn dim(&self) -> usize {
        self.actuator.dim()
    }
    fn rhs(&mut self, t: f64, y: &[f64], f: &mut [f64]) {
        self.actuator.rhs(t, y, f);
    }
    fn time_derivative(&mut self, t: f64, y: &[f64], dfdt: &mut [f64]) {
        if self.ramped {
            self.actuator.time_derivative(t, y, dfdt);
        } else {
            dfdt.fill(0.0);
        }
    }
    fn jacobian(&mut self, t: f64, y: &[f64]) {
        self.actuator.jacobian(t, y);
    }
    fn factorize(&mut self, c: f64) -> bool {
        self.actuator.factorize(c)
    }
    fn solve(&mut self, b: &mut [f64]) {
        self.actuator.solve(b);
    }
    fn kink_fraction(&self, y0: &[f64], y1: &[f64]) -> Option<f64> {
        self.actuator.kink_fraction(y0, y1)
    }
}
