//! `fmi3Get*` / `fmi3Set*` through the same variable table as FMI 2.0 (value reference =
//! index), plus the independent variable `time` (value reference [`time_value_reference`]).
//! Batched calls are all or nothing: every value reference and value is checked first,
//! then read or written, so a refused call writes no output and changes nothing.
//!
//! Every variable is a scalar, so `nValues` must equal `nValueReferences`; the functions
//! are written against `nValues` (one value per reference *element*), so array variables
//! would change only how many values each reference takes (see docs/importers.md).
//!
//! Rules (FMI 3.0 §2.3, with the FMI 2.0 layer's deviations, `state_machine.rs`): inputs
//! may be set in Instantiated, Initialization Mode and Step Mode; parameters (all `fixed`)
//! before fmi3ExitInitializationMode only; outputs, calculated parameters and `time` never;
//! a Float64 must be finite.

use crate::fmi2::instance::{sim_failure, Failure, FmiResult};
use crate::fmi2::types::fmi2Status::fmi2OK;
use crate::variables::{variables, Causality, Slot, VarType, Variable};

use super::instance::Instance;
use super::state_machine::MachineState;

/// The value reference of the independent variable `time`: the first one after the table.
pub fn time_value_reference() -> u32 {
    variables().len() as u32
}

/// The FMI 3.0 type name of a table type.
pub fn type_name(ty: VarType) -> &'static str {
    match ty {
        VarType::Real => "Float64",
        VarType::Integer => "Int32",
        VarType::Boolean => "Boolean",
    }
}

/// What a value reference names, checked to be of the type the function (`want`) handles.
#[derive(Clone, Copy)]
enum Target {
    Time,
    Var(&'static Variable),
}

fn lookup(vr: u32, want: &str) -> Result<Target, Failure> {
    if vr == time_value_reference() {
        return if want == "Float64" {
            Ok(Target::Time)
        } else {
            Err(Failure::error(format!(
                "variable time (value reference {vr}) is Float64, not {want}"
            )))
        };
    }
    let v = variables()
        .get(vr as usize)
        .ok_or_else(|| Failure::error(format!("unknown value reference {vr}")))?;
    let have = type_name(v.ty);
    if have != want {
        return Err(Failure::error(format!(
            "variable {} (value reference {vr}) is {have}, not {want}",
            v.name
        )));
    }
    Ok(Target::Var(v))
}

/// `nValues` against the number of scalar elements the references name.
pub fn check_n_values(n_vr: usize, n_values: usize) -> Result<(), Failure> {
    if n_vr != n_values {
        return Err(Failure::error(format!(
            "nValues = {n_values} but the {n_vr} value references name {n_vr} scalar values (every variable of this FMU is a scalar)"
        )));
    }
    Ok(())
}

/// Refuse any value reference for a type this FMU has no variables of.
pub fn no_variables_of(want: &str, vrs: &[u32]) -> FmiResult {
    match vrs.first() {
        None => Ok(fmi2OK),
        Some(&vr) => match lookup(vr, want) {
            Err(e) => Err(e),
            Ok(_) => Err(Failure::error(format!(
                "this FMU has no {want} variables (value reference {vr})"
            ))),
        },
    }
}

impl Instance {
    fn check_settable(&self, target: Target, vr: u32) -> Result<&'static Variable, Failure> {
        let v = match target {
            Target::Time => {
                return Err(Failure::error(format!(
                    "the independent variable time (value reference {vr}) cannot be set"
                )))
            }
            Target::Var(v) => v,
        };
        match v.causality {
            Causality::Input => Ok(v),
            Causality::Parameter => match self.machine {
                MachineState::Instantiated | MachineState::InitializationMode => Ok(v),
                state => Err(Failure::error(format!(
                    "fixed parameter {} (value reference {vr}) cannot be set in state {}; only before fmi3ExitInitializationMode",
                    v.name,
                    state.name()
                ))),
            },
            Causality::Output => Err(Failure::error(format!(
                "output {} (value reference {vr}) cannot be set",
                v.name
            ))),
            Causality::CalculatedParameter => Err(Failure::error(format!(
                "calculated parameter {} (value reference {vr}) cannot be set",
                v.name
            ))),
        }
    }

    pub fn get_float64(&mut self, vrs: &[u32], out: &mut [f64]) -> FmiResult {
        check_n_values(vrs.len(), out.len())?;
        let mut need_sim = false;
        for &vr in vrs {
            if let Target::Var(v) = lookup(vr, "Float64")? {
                need_sim |= matches!(v.slot, Slot::Output(_) | Slot::Calculated(_));
            }
        }
        if need_sim {
            self.core.prepare().map_err(sim_failure)?;
        }
        let core = &self.core;
        for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
            *o = match lookup(vr, "Float64")? {
                Target::Time => core.time(),
                Target::Var(v) => match v.slot {
                    Slot::RealParam { get, .. } => get(core.params()),
                    Slot::Input(which) => core.input(which),
                    Slot::Output(id) => core.outputs().get(id),
                    Slot::Calculated(id) => core.constants().get(id),
                    _ => return Err(Failure::error(format!("internal: no value for {}", v.name))),
                },
            };
        }
        Ok(fmi2OK)
    }

    pub fn set_float64(&mut self, vrs: &[u32], values: &[f64]) -> FmiResult {
        check_n_values(vrs.len(), values.len())?;
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = self.check_settable(lookup(vr, "Float64")?, vr)?;
            if !x.is_finite() {
                return Err(Failure::error(format!(
                    "value {x} for {} (value reference {vr}) is not finite",
                    v.name
                )));
            }
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = self.check_settable(lookup(vr, "Float64")?, vr)?;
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

    pub fn get_int32(&mut self, vrs: &[u32], out: &mut [i32]) -> FmiResult {
        check_n_values(vrs.len(), out.len())?;
        for &vr in vrs {
            lookup(vr, "Int32")?;
        }
        for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
            *o = match lookup(vr, "Int32")? {
                Target::Var(Variable {
                    slot: Slot::IntParam { get, .. },
                    ..
                }) => get(self.core.params()),
                _ => return Err(Failure::error(format!("internal: no Int32 value for {vr}"))),
            };
        }
        Ok(fmi2OK)
    }

    pub fn set_int32(&mut self, vrs: &[u32], values: &[i32]) -> FmiResult {
        check_n_values(vrs.len(), values.len())?;
        for &vr in vrs {
            self.check_settable(lookup(vr, "Int32")?, vr)?;
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = self.check_settable(lookup(vr, "Int32")?, vr)?;
            match v.slot {
                Slot::IntParam { set, .. } => set(self.core.params_mut(), x),
                _ => return Err(Failure::error(format!("internal: {} not settable", v.name))),
            }
        }
        Ok(fmi2OK)
    }

    /// Booleans as the bytes the C `bool`s are (`0` false, anything else true).
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [u8]) -> FmiResult {
        check_n_values(vrs.len(), out.len())?;
        for &vr in vrs {
            lookup(vr, "Boolean")?;
        }
        for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
            *o = match lookup(vr, "Boolean")? {
                Target::Var(Variable {
                    slot: Slot::BoolParam { get, .. },
                    ..
                }) => u8::from(get(self.core.params())),
                _ => {
                    return Err(Failure::error(format!(
                        "internal: no Boolean value for {vr}"
                    )))
                }
            };
        }
        Ok(fmi2OK)
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[u8]) -> FmiResult {
        check_n_values(vrs.len(), values.len())?;
        for &vr in vrs {
            self.check_settable(lookup(vr, "Boolean")?, vr)?;
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = self.check_settable(lookup(vr, "Boolean")?, vr)?;
            match v.slot {
                Slot::BoolParam { set, .. } => set(self.core.params_mut(), x != 0),
                _ => return Err(Failure::error(format!("internal: {} not settable", v.name))),
            }
        }
        Ok(fmi2OK)
    }
}
