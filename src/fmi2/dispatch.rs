//! `fmi2Get*` / `fmi2Set*` / `fmi2SetRealInputDerivatives` through the variable table
//! (`crate::variables`, value reference = index). Batched calls are all or nothing: every
//! value reference and value is checked first, and only then is anything read or
//! written, so a rejected call changes nothing and writes no output.
//!
//! Rules (FMI 2.0 CS, tables of 4.2.4, with the importer-friendly deviations noted in
//! `state_machine.rs`):
//! - inputs may be set in instantiated, initializationMode and stepComplete;
//! - parameters (all `fixed`) in instantiated and initializationMode only;
//! - outputs and calculated parameters never;
//! - a value must be finite (NaN or ±Inf is refused with a message naming the variable);
//! - outputs read before fmi2ExitInitializationMode are the initial outputs, computed
//!   from the current parameters and inputs.

use crate::model::InputVar;
use crate::variables::{variables, Causality, Slot, VarType, Variable};

use super::instance::{sim_failure, Failure, FmiResult, Instance};
use super::state_machine::MachineState;
use super::types::fmi2Status::fmi2OK;

/// The variable of `vr`, checked to be of type `ty`.
fn lookup(vr: u32, ty: VarType) -> Result<&'static Variable, Failure> {
    let v = variables()
        .get(vr as usize)
        .ok_or_else(|| Failure::error(format!("unknown value reference {vr}")))?;
    if v.ty != ty {
        return Err(Failure::error(format!(
            "variable {} (value reference {vr}) is {}, not {}",
            v.name,
            v.ty.fmi_name(),
            ty.fmi_name()
        )));
    }
    Ok(v)
}

fn check_lengths(vrs: usize, values: usize) -> Result<(), Failure> {
    if vrs != values {
        return Err(Failure::error(format!(
            "internal: {vrs} value references but {values} values"
        )));
    }
    Ok(())
}

impl Instance {
    /// May `v` be set now? `Err` says why not.
    fn check_settable(&self, v: &Variable) -> Result<(), Failure> {
        match v.causality {
            Causality::Input => Ok(()),
            Causality::Parameter => match self.machine {
                MachineState::Instantiated | MachineState::InitializationMode => Ok(()),
                state => Err(Failure::error(format!(
                    "fixed parameter {} (value reference {}) cannot be set in state {}; only before fmi2ExitInitializationMode",
                    v.name,
                    v.vr,
                    state.name()
                ))),
            },
            Causality::Output => Err(Failure::error(format!(
                "output {} (value reference {}) cannot be set",
                v.name, v.vr
            ))),
            Causality::CalculatedParameter => Err(Failure::error(format!(
                "calculated parameter {} (value reference {}) cannot be set",
                v.name, v.vr
            ))),
        }
    }

    /// Does reading `v` need the simulation (outputs and calculated parameters)?
    fn needs_sim(v: &Variable) -> bool {
        matches!(v.slot, Slot::Output(_) | Slot::Calculated(_))
    }

    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> FmiResult {
        check_lengths(vrs.len(), out.len())?;
        // Two passes over the table (an index each), so that nothing is allocated per call.
        let mut need_sim = false;
        for &vr in vrs {
            need_sim |= Self::needs_sim(lookup(vr, VarType::Real)?);
        }
        if need_sim {
            self.core.prepare().map_err(sim_failure)?;
        }
        let core = &self.core;
        for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
            let v = lookup(vr, VarType::Real)?;
            *o = match v.slot {
                Slot::RealParam { get, .. } => get(core.params()),
                Slot::Input(which) => core.input(which),
                Slot::Output(id) => core.outputs().get(id),
                Slot::Calculated(id) => core.constants().get(id),
                _ => return Err(Failure::error(format!("internal: no value for {}", v.name))),
            };
        }
        Ok(fmi2OK)
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> FmiResult {
        check_lengths(vrs.len(), values.len())?;
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = lookup(vr, VarType::Real)?;
            self.check_settable(v)?;
            if !x.is_finite() {
                return Err(Failure::error(format!(
                    "value {x} for {} (value reference {vr}) is not finite",
                    v.name
                )));
            }
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = lookup(vr, VarType::Real)?;
            match v.slot {
                Slot::Input(which) => self.core.set_input(which, x),
                Slot::RealParam { set, .. } => set(self.core.params_mut(), x),
                _ => return Err(Failure::error(format!("internal: {} not settable", v.name))),
            }
        }
        // An input far outside the physical scale is named now, before any step crawls.
        let warnings = self.core.take_input_warnings();
        Ok(self.log_warnings(&warnings))
    }

    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> FmiResult {
        check_lengths(vrs.len(), out.len())?;
        let vars = vrs
            .iter()
            .map(|&vr| lookup(vr, VarType::Integer))
            .collect::<Result<Vec<_>, _>>()?;
        for (v, o) in vars.iter().zip(out.iter_mut()) {
            *o = match v.slot {
                Slot::IntParam { get, .. } => get(self.core.params()),
                _ => return Err(Failure::error(format!("internal: no value for {}", v.name))),
            };
        }
        Ok(fmi2OK)
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> FmiResult {
        check_lengths(vrs.len(), values.len())?;
        let mut vars = Vec::with_capacity(vrs.len());
        for &vr in vrs {
            let v = lookup(vr, VarType::Integer)?;
            self.check_settable(v)?;
            vars.push(v);
        }
        for (v, &x) in vars.iter().zip(values) {
            match v.slot {
                Slot::IntParam { set, .. } => {
                    set(self.core.params_mut(), x);
                }
                _ => return Err(Failure::error(format!("internal: {} not settable", v.name))),
            }
        }
        Ok(fmi2OK)
    }

    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [i32]) -> FmiResult {
        check_lengths(vrs.len(), out.len())?;
        let vars = vrs
            .iter()
            .map(|&vr| lookup(vr, VarType::Boolean))
            .collect::<Result<Vec<_>, _>>()?;
        for (v, o) in vars.iter().zip(out.iter_mut()) {
            *o = match v.slot {
                Slot::BoolParam { get, .. } => i32::from(get(self.core.params())),
                _ => return Err(Failure::error(format!("internal: no value for {}", v.name))),
            };
        }
        Ok(fmi2OK)
    }

    /// Any non-zero fmi2Boolean is true (C convention).
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> FmiResult {
        check_lengths(vrs.len(), values.len())?;
        let mut vars = Vec::with_capacity(vrs.len());
        for &vr in vrs {
            let v = lookup(vr, VarType::Boolean)?;
            self.check_settable(v)?;
            vars.push(v);
        }
        for (v, &x) in vars.iter().zip(values) {
            match v.slot {
                Slot::BoolParam { set, .. } => {
                    set(self.core.params_mut(), x != 0);
                }
                _ => return Err(Failure::error(format!("internal: {} not settable", v.name))),
            }
        }
        Ok(fmi2OK)
    }

    /// The FMU has no String variables: an empty request succeeds, any value reference
    /// is refused.
    pub fn get_or_set_string(&self, vrs: &[u32]) -> FmiResult {
        match vrs.first() {
            None => Ok(fmi2OK),
            Some(vr) => Err(Failure::error(format!(
                "this FMU has no String variables (value reference {vr})"
            ))),
        }
    }

    /// `fmi2SetRealInputDerivatives`: order 1 of an input sets its slope for the next
    /// fmi2DoStep only (then it is 0 again); any other order is refused.
    pub fn set_real_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> FmiResult {
        check_lengths(vrs.len(), values.len())?;
        check_lengths(vrs.len(), orders.len())?;
        // All or nothing without allocating: check into a copy, commit it at the end.
        let mut slopes = InputVar::ALL.map(|w| self.core.input_derivative(w));
        for ((&vr, &order), &x) in vrs.iter().zip(orders).zip(values) {
            let v = lookup(vr, VarType::Real)?;
            let Slot::Input(which) = v.slot else {
                return Err(Failure::error(format!(
                    "{} (value reference {vr}) is not an input",
                    v.name
                )));
            };
            if order != 1 {
                return Err(Failure::error(format!(
                    "derivative order {order} of {} is not supported: inputs are interpolated linearly, order 1 only",
                    v.name
                )));
            }
            if !x.is_finite() {
                return Err(Failure::error(format!(
                    "derivative {x} of {} is not finite",
                    v.name
                )));
            }
            slopes[which.index()] = x;
        }
        for which in InputVar::ALL {
            self.core.set_input_derivative(which, slopes[which.index()]);
        }
        Ok(fmi2OK)
    }
}
