//! Model Exchange on the same core: the importer's solver integrates the state vector
//! (the layout of src/model/system.rs) and the FMU evaluates. Setting the time or the
//! states puts the integrator at that point (cold); derivatives, outputs and the exact
//! linearization (src/model/linearization.rs) are computed there for the held inputs,
//! once per change. The FMU-state codec saves the same time and state as in
//! Co-Simulation, so get/set/serialize work unchanged.
//!
//! The modelDescription lists one fixed state vector, that of the default parameters
//! ([`crate::variables::state_variables`]): a parameter set with another state count
//! (another `n`, or `massless`) is refused for Model Exchange by
//! [`Simulation::check_model_exchange`].

#![forbid(unsafe_code)]

use crate::model::{output_row, InputVar, Linearization, OutputId};

use super::{SimError, Simulation};

/// An unknown of a directional derivative.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unknown {
    /// The derivative of state k.
    Derivative(usize),
    /// An output.
    Output(OutputId),
    /// State k itself (an initial unknown).
    State(usize),
}

/// A known of a directional derivative.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Known {
    /// State k.
    State(usize),
    /// An input.
    Input(InputVar),
}

impl Simulation {
    /// Model Exchange needs the state count the modelDescription lists: `Err` names the
    /// parameters that change it.
    pub fn check_model_exchange(&mut self) -> Result<(), SimError> {
        let want = crate::variables::state_variables().len();
        self.prepare()?;
        let have = self.state_vector().len();
        if have != want {
            return Err(SimError::Argument(format!(
                "Model Exchange supports the state vector of the modelDescription only \
                 ({want} states: n = {}, massless = false); n = {}, massless = {} give {have} \
                 states. Use Co-Simulation for those",
                crate::model::Params::default().n,
                self.params.n,
                self.params.massless
            )));
        }
        Ok(())
    }

    /// Set the time of the state (Model Exchange); the state stays.
    pub fn set_time(&mut self, t: f64) -> Result<(), SimError> {
        if !t.is_finite() {
            return Err(SimError::Argument(format!("time {t} is not finite")));
        }
        self.prepare()?;
        let y = self.state_vector().to_vec();
        self.set_point(t, &y)
    }

    /// Set the whole state vector (Model Exchange), at the current time.
    pub fn set_state_vector(&mut self, x: &[f64]) -> Result<(), SimError> {
        self.prepare()?;
        let dim = self.state_vector().len();
        if x.len() != dim {
            return Err(SimError::Argument(format!(
                "{} continuous states given, the model has {dim}",
                x.len()
            )));
        }
        if let Some(k) = x.iter().position(|v| !v.is_finite()) {
            return Err(SimError::Argument(format!(
                "state {k} = {} is not finite",
                x[k]
            )));
        }
        self.set_point(self.time(), x)
    }

    fn set_point(&mut self, t: f64, y: &[f64]) -> Result<(), SimError> {
        let Some(n) = self.numerics.as_mut() else {
            return Err(SimError::Argument("internal: no numerics".into()));
        };
        n.set_point(t, y);
        self.last_successful_time = t;
        Ok(())
    }

    /// The state derivatives at `time()` for the held inputs; empty before the numerics
    /// exist ([`Simulation::prepare`]).
    pub fn derivatives(&self) -> &[f64] {
        self.numerics.as_ref().map_or(&[], |n| n.derivatives())
    }

    /// The nominal of each state: the scale the FMU's own integrator weighs its error
    /// with (`Actuator::tolerances` at rtol = 1), so that an importer's absolute tolerance
    /// `rtol · nominal` controls the error as the Co-Simulation does.
    pub fn nominals(&mut self) -> Result<Vec<f64>, SimError> {
        self.prepare()?;
        let Some(n) = self.numerics.as_mut() else {
            return Err(SimError::Argument("internal: no numerics".into()));
        };
        Ok(n.actuator().tolerances(1.0).atol)
    }

    /// The exact linearization at `time()` for the held inputs (built on demand).
    pub fn linearization(&mut self) -> Result<&Linearization, SimError> {
        self.prepare()?;
        match self.numerics.as_ref() {
            Some(n) => Ok(n.linearization()),
            None => Err(SimError::Argument("internal: no numerics".into())),
        }
    }

    /// `out[i] = Σ_j ∂unknowns[i]/∂knowns[j] · seed[j]` at `time()` (the directional
    /// derivative of FMI's GetDirectionalDerivative), from the exact linearization.
    pub fn directional_derivative(
        &mut self,
        unknowns: &[Unknown],
        knowns: &[Known],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), SimError> {
        if knowns.len() != seed.len() || unknowns.len() != out.len() {
            return Err(SimError::Argument(format!(
                "internal: {} knowns with {} seeds, {} unknowns with {} results",
                knowns.len(),
                seed.len(),
                unknowns.len(),
                out.len()
            )));
        }
        let lin = self.checked_linearization(unknowns, knowns, seed)?;
        for (o, u) in out.iter_mut().zip(unknowns) {
            *o = knowns
                .iter()
                .zip(seed)
                .map(|(k, s)| s * partial(lin, *u, *k))
                .sum();
        }
        Ok(())
    }
}

impl Simulation {
    /// `out[j] = Σ_i seed[i] · ∂unknowns[i]/∂knowns[j]` at `time()` (FMI 3.0's
    /// GetAdjointDerivative: the transposed product), from the same linearization.
    pub fn adjoint_derivative(
        &mut self,
        unknowns: &[Unknown],
        knowns: &[Known],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), SimError> {
        if unknowns.len() != seed.len() || knowns.len() != out.len() {
            return Err(SimError::Argument(format!(
                "internal: {} unknowns with {} seeds, {} knowns with {} results",
                unknowns.len(),
                seed.len(),
                knowns.len(),
                out.len()
            )));
        }
        let lin = self.checked_linearization(unknowns, knowns, seed)?;
        for (o, k) in out.iter_mut().zip(knowns) {
            *o = unknowns
                .iter()
                .zip(seed)
                .map(|(u, s)| s * partial(lin, *u, *k))
                .sum();
        }
        Ok(())
    }

    /// The linearization at `time()`, after checking what both products need: a finite
    /// seed and state indices inside the state vector.
    fn checked_linearization(
        &mut self,
        unknowns: &[Unknown],
        knowns: &[Known],
        seed: &[f64],
    ) -> Result<&Linearization, SimError> {
        if let Some(k) = seed.iter().position(|v| !v.is_finite()) {
            return Err(SimError::Argument(format!(
                "seed {k} = {} is not finite",
                seed[k]
            )));
        }
        let lin = self.linearization()?;
        let dim = lin.a.nrows();
        let bad = |k: usize| k >= dim;
        if let Some(k) = unknowns.iter().find_map(|u| match u {
            Unknown::Derivative(k) | Unknown::State(k) if bad(*k) => Some(*k),
            _ => None,
        }) {
            return Err(SimError::Argument(format!("no state {k} (dim {dim})")));
        }
        if let Some(k) = knowns.iter().find_map(|u| match u {
            Known::State(k) if bad(*k) => Some(*k),
            _ => None,
        }) {
            return Err(SimError::Argument(format!("no state {k} (dim {dim})")));
        }
        Ok(lin)
    }
}

/// One entry ∂unknown/∂known of the linearization.
fn partial(lin: &Linearization, u: Unknown, k: Known) -> f64 {
    match (u, k) {
        (Unknown::Derivative(r), Known::State(c)) => lin.a[(r, c)],
        (Unknown::Derivative(r), Known::Input(w)) => lin.b[(r, w.index())],
        (Unknown::Output(o), Known::State(c)) => lin.c[(output_row(o), c)],
        (Unknown::Output(o), Known::Input(w)) => lin.d[(output_row(o), w.index())],
        (Unknown::State(r), Known::State(c)) => f64::from(u8::from(r == c)),
        (Unknown::State(_), Known::Input(_)) => 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Params, OUTPUT_IDS};

    fn running() -> Simulation {
        let mut sim = Simulation::new(Params::default(), 1e-6, 0.0).unwrap();
        sim.set_input(InputVar::U, 1.1);
        sim.do_step(0.05).unwrap();
        sim
    }

    #[test]
    fn states_and_time_set_where_the_derivatives_are_evaluated() {
        let mut sim = running();
        let y = sim.state_vector().to_vec();
        let f = sim.derivatives().to_vec();
        // Away and back: the same point gives the same derivatives, bit for bit.
        let mut z = y.clone();
        z[0] *= 1.5;
        sim.set_state_vector(&z).unwrap();
        assert_ne!(sim.derivatives(), &f[..]);
        sim.set_state_vector(&y).unwrap();
        assert_eq!(sim.derivatives(), &f[..]);
        // The model is autonomous under held inputs: time changes nothing but the clock.
        sim.set_time(3.0).unwrap();
        assert_eq!(sim.time(), 3.0);
        assert_eq!(sim.state_vector(), &y[..]);
        assert_eq!(sim.derivatives(), &f[..]);
        // The energy rates are the power balance's terms: dW_in/dt = U·i.
        let e = y.len() - crate::model::ENERGIES;
        let i = sim.outputs().i;
        assert!((f[e] - 1.1 * i).abs() <= 1e-12 * f[e].abs());
    }

    #[test]
    fn bad_states_and_times_are_refused_and_change_nothing() {
        let mut sim = running();
        let y = sim.state_vector().to_vec();
        let e = sim.set_state_vector(&y[..3]).unwrap_err().to_string();
        assert!(
            e.contains("3 continuous states given, the model has 22"),
            "{e}"
        );
        let mut bad = y.clone();
        bad[7] = f64::INFINITY;
        let e = sim.set_state_vector(&bad).unwrap_err().to_string();
        assert!(e.contains("state 7 = inf is not finite"), "{e}");
        assert!(sim.set_time(f64::NAN).is_err());
        assert_eq!(sim.state_vector(), &y[..]);
    }

    #[test]
    fn model_exchange_needs_the_default_state_vector() {
        let mut sim = Simulation::with_start_values();
        assert!(sim.check_model_exchange().is_ok());
        sim.params_mut().n = 7;
        let e = sim.check_model_exchange().unwrap_err().to_string();
        assert!(e.contains("n = 7") && e.contains("28 states"), "{e}");
        sim.params_mut().n = 5;
        sim.params_mut().massless = true;
        let e = sim.check_model_exchange().unwrap_err().to_string();
        assert!(e.contains("massless = true"), "{e}");
    }

    #[test]
    fn products_are_the_linearization_and_its_transpose() {
        let mut sim = running();
        let lin = sim.linearization().unwrap().clone();
        let dim = lin.a.nrows();
        let unknowns: Vec<Unknown> = (0..dim)
            .map(Unknown::Derivative)
            .chain(OUTPUT_IDS.iter().map(|&o| Unknown::Output(o)))
            .collect();
        let knowns: Vec<Known> = (0..dim)
            .map(Known::State)
            .chain(InputVar::ALL.map(Known::Input))
            .collect();
        let seed: Vec<f64> = (0..knowns.len()).map(|k| 1.0 + k as f64).collect();
        let mut out = vec![0.0; unknowns.len()];
        sim.directional_derivative(&unknowns, &knowns, &seed, &mut out)
            .unwrap();
        // [A B; C D]·seed, formed here from the matrices.
        let (sx, su) = seed.split_at(dim);
        let sx = nalgebra::DVector::from_column_slice(sx);
        let su = nalgebra::DVector::from_column_slice(su);
        let want_f = &lin.a * &sx + &lin.b * &su;
        let want_h = &lin.c * &sx + &lin.d * &su;
        let want: Vec<f64> = want_f.iter().chain(want_h.iter()).copied().collect();
        for (k, (a, b)) in out.iter().zip(&want).enumerate() {
            assert!(
                (a - b).abs() <= 1e-12 * b.abs().max(1e-300),
                "{k}: {a} vs {b}"
            );
        }
        // The adjoint with a unit seed is a row.
        let r = 3;
        let unit: Vec<f64> = (0..unknowns.len())
            .map(|k| f64::from(u8::from(k == r)))
            .collect();
        let mut row = vec![0.0; knowns.len()];
        sim.adjoint_derivative(&unknowns, &knowns, &unit, &mut row)
            .unwrap();
        for (c, x) in row.iter().take(dim).enumerate() {
            assert_eq!(*x, lin.a[(r, c)]);
        }
        assert_eq!(row[dim], lin.b[(r, 0)]);
        // ∂i/∂U is positive (the line conducts) and equals D's entry.
        let mut di = [0.0];
        sim.directional_derivative(
            &[Unknown::Output(OutputId::I)],
            &[Known::Input(InputVar::U)],
            &[1.0],
            &mut di,
        )
        .unwrap();
        assert!(di[0] > 0.0);
        // A NaN seed is refused and writes nothing.
        let mut keep = [7.0];
        assert!(sim
            .directional_derivative(
                &[Unknown::Output(OutputId::I)],
                &[Known::Input(InputVar::U)],
                &[f64::NAN],
                &mut keep
            )
            .is_err());
        assert_eq!(keep, [7.0]);
    }
}
