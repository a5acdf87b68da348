//! One co-simulation instance's numerics: the model, the integrator and the inputs.
//!
//! MOCK: this file is a temporary stand-in with the final public API (a lumped RC cell
//! integrated exactly) so that `fmi2/` and `build/` can be developed before `model/` and
//! `solver/` land. It is replaced by the real glue of Actuator + Rodas4.
//!
//! API contract (final):
//! - `Simulation::new(params, rtol, start_time)` validates the parameters;
//! - `set_input(which, value)` holds the value; `set_input_derivative(which, slope)`
//!   ramps it during the next `do_step` only; after `do_step` the input holds its value at
//!   the end of the step and the slope is back to 0;
//! - `do_step(h)` advances exactly to `time() + h`; on failure the instance keeps its last
//!   accepted state and the error carries `last_successful_time`;
//! - `serialize` writes the complete state (parameters, inputs, integrator) as bytes,
//!   `deserialize` rebuilds an identical instance: a restored run continues bit for bit.

use crate::model::{Constants, Outputs, Params};
use crate::solver::Stats;
use crate::variables::InputVar;

/// Why a call on a [`Simulation`] failed.
#[derive(Clone, Debug, PartialEq)]
pub enum SimError {
    /// A parameter broke a rule of MODEL.md §2.
    Param {
        parameter: &'static str,
        message: String,
    },
    /// The integrator gave up; the state is the last accepted one, at `last_successful_time`.
    Solver {
        message: String,
        last_successful_time: f64,
    },
    /// Serialized bytes could not be read.
    State(String),
    /// A bad argument (h <= 0, non-finite input, ...).
    Argument(String),
}

impl std::fmt::Display for SimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SimError::Param { parameter, message } => write!(f, "parameter {parameter}: {message}"),
            SimError::Solver {
                message,
                last_successful_time,
            } => {
                write!(
                    f,
                    "{message} (last successful time {last_successful_time} s)"
                )
            }
            SimError::State(m) => write!(f, "FMU state: {m}"),
            SimError::Argument(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for SimError {}

#[derive(Clone, Debug)]
pub struct Simulation {
    params: Params,
    rtol: f64,
    t: f64,
    q: f64,
    inputs: [f64; 3],
    slopes: [f64; 3],
    outputs: Outputs,
    constants: Constants,
    stats: Stats,
    max_steps: u64,
}

const R: f64 = 100.0;
const C: f64 = 1e-3;

impl Simulation {
    pub fn new(params: Params, rtol: f64, start_time: f64) -> Result<Self, SimError> {
        if !(params.l > 0.0 && params.l.is_finite()) {
            return Err(SimError::Param {
                parameter: "L",
                message: "must be positive and finite".into(),
            });
        }
        if params.n == 0 {
            return Err(SimError::Param {
                parameter: "n",
                message: "must be at least 1".into(),
            });
        }
        let mut s = Self {
            params,
            rtol,
            t: start_time,
            q: 0.0,
            inputs: [0.0; 3],
            slopes: [0.0; 3],
            outputs: Outputs::default(),
            constants: Constants {
                f: [10.0, 60.0, 170.0],
                ..Default::default()
            },
            stats: Stats::default(),
            max_steps: 100_000,
        };
        s.refresh();
        Ok(s)
    }
    pub fn params(&self) -> &Params {
        &self.params
    }
    pub fn rtol(&self) -> f64 {
        self.rtol
    }
    pub fn time(&self) -> f64 {
        self.t
    }
    pub fn constants(&self) -> &Constants {
        &self.constants
    }
    pub fn outputs(&self) -> &Outputs {
        &self.outputs
    }
    pub fn input(&self, which: InputVar) -> f64 {
        self.inputs[which.index()]
    }
    pub fn set_input(&mut self, which: InputVar, value: f64) {
        self.inputs[which.index()] = value;
        self.refresh();
    }
    pub fn set_input_derivative(&mut self, which: InputVar, slope: f64) {
        self.slopes[which.index()] = slope;
    }
    pub fn set_max_steps(&mut self, max_steps: u64) {
        self.max_steps = max_steps;
    }
    pub fn stats(&self) -> Stats {
        self.stats
    }
    pub fn take_warnings(&mut self) -> Vec<String> {
        Vec::new()
    }
    pub fn do_step(&mut self, h: f64) -> Result<(), SimError> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(SimError::Argument(format!(
                "step size h = {h} must be positive and finite"
            )));
        }
        let u = self.inputs[0] + 0.5 * self.slopes[0] * h;
        let q_inf = C * u;
        let q1 = q_inf + (self.q - q_inf) * (-h / (R * C)).exp();
        self.outputs.w_in += u * (q1 - self.q);
        self.q = q1;
        self.t += h;
        for k in 0..3 {
            self.inputs[k] += self.slopes[k] * h;
            self.slopes[k] = 0.0;
        }
        self.stats.steps += 1;
        self.refresh();
        Ok(())
    }
    fn refresh(&mut self) {
        let u = self.inputs[0];
        self.outputs.q = self.q;
        self.outputs.i = (u - self.q / C) / R;
        self.outputs.e_el = 0.5 * self.q * self.q / C;
        self.outputs.v = [u; 11];
    }
    pub fn serialize(&self, out: &mut Vec<u8>) {
        for x in [
            self.t,
            self.q,
            self.inputs[0],
            self.inputs[1],
            self.inputs[2],
            self.outputs.w_in,
            self.rtol,
        ] {
            out.extend_from_slice(&x.to_le_bytes());
        }
        out.extend_from_slice(&(self.params.n as u64).to_le_bytes());
    }
    pub fn deserialize(bytes: &[u8]) -> Result<Self, SimError> {
        if bytes.len() != 64 {
            return Err(SimError::State(format!(
                "expected 64 bytes, got {}",
                bytes.len()
            )));
        }
        let f = |k: usize| f64::from_le_bytes(bytes[8 * k..8 * k + 8].try_into().unwrap());
        let params = Params {
            n: u64::from_le_bytes(bytes[56..64].try_into().unwrap()) as usize,
            ..Params::default()
        };
        let mut s = Self::new(params, f(6), f(0))?;
        s.q = f(1);
        s.inputs = [f(2), f(3), f(4)];
        s.outputs.w_in = f(5);
        s.refresh();
        Ok(s)
    }
}
