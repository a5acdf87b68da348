//! The get/set rules of both versions, through the variable table (`crate::variables`,
//! value reference = index; FMI 3.0 adds the independent variable `time` after the table).
//! Batched calls are all or nothing: every value reference and value is checked first, and
//! only then is anything read or written, so a refused call changes nothing and writes no
//! output. Nothing is allocated per call.
//!
//! Rules (FMI 2.0 §4.2.4, FMI 3.0 §2.3, with the importer-friendly deviations each
//! version's call-order table documents):
//! - inputs may be set in instantiated, initialization mode and while stepping;
//! - parameters (all `fixed`) before ExitInitializationMode only;
//! - outputs, calculated parameters and `time` never;
//! - a Real / Float64 must be finite (NaN or ±Inf is refused naming the variable);
//! - outputs read before ExitInitializationMode are the initial outputs, computed from the
//!   current parameters and inputs.

#![forbid(unsafe_code)]

use crate::variables::{time_value_reference, variables, Causality, Slot, VarType, Variable};

use super::instance::Instance;
use super::status::{sim_failure, Failure, FmiResult, Status};
use super::version::{Machine, Version};

/// What a value reference names.
#[derive(Clone, Copy)]
pub enum Target {
    /// The independent variable `time` (FMI 3.0).
    Time,
    /// A row of the table.
    Var(&'static Variable),
}

/// What `vr` names, checked to be of the type `want` the function handles (compared as
/// types, not as names: this runs for every value reference of every call).
pub fn lookup<V: Version>(vr: u32, want: VarType) -> Result<Target, Failure> {
    if V::HAS_TIME && vr == time_value_reference() {
        return if want == VarType::Real {
            Ok(Target::Time)
        } else {
            Err(wrong_type::<V>(
                vr,
                "time",
                VarType::Real,
                V::type_name(want),
            ))
        };
    }
    let v = variables().get(vr as usize).ok_or_else(|| unknown(vr))?;
    if v.ty != want {
        return Err(wrong_type::<V>(vr, &v.name, v.ty, V::type_name(want)));
    }
    Ok(Target::Var(v))
}

/// The refusal of `vr` by a function of a type (`want`, the version's name) that no
/// variable of this FMU has: `vr` is unknown or of another type.
pub fn refuse_type<V: Version>(vr: u32, want: &str) -> Failure {
    if V::HAS_TIME && vr == time_value_reference() {
        return wrong_type::<V>(vr, "time", VarType::Real, want);
    }
    match variables().get(vr as usize) {
        None => unknown(vr),
        Some(v) => wrong_type::<V>(vr, &v.name, v.ty, want),
    }
}

fn unknown(vr: u32) -> Failure {
    Failure::error(format!("unknown value reference {vr}"))
}

fn wrong_type<V: Version>(vr: u32, name: &str, have: VarType, want: &str) -> Failure {
    Failure::error(format!(
        "variable {name} (value reference {vr}) is {}, not {want}",
        V::type_name(have)
    ))
}

/// Entry k of a state-sized vector, for the state variables of the table, which name the
/// state vector of the default parameters only (n = 5, with inertia). Under other
/// parameters (possible in Co-Simulation, whose importers may read every variable) the
/// entry is not defined: NaN, not an error, so that reading all variables never fails.
fn state_entry(x: &[f64], k: usize) -> f64 {
    if x.len() == crate::variables::state_variables().len() {
        x[k]
    } else {
        f64::NAN
    }
}

fn no_value(vr: u32) -> Failure {
    Failure::error(format!("internal: no value for value reference {vr}"))
}

fn not_settable(v: &Variable) -> Failure {
    Failure::error(format!("internal: {} not settable", v.name))
}

impl<V: Version> Instance<V> {
    /// May the variable `target` be set now? `Err` says why not.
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
            Causality::Parameter if self.machine.configuring() => Ok(v),
            Causality::Parameter => Err(Failure::error(format!(
                "fixed parameter {} (value reference {vr}) cannot be set in state {}; only before {}",
                v.name,
                self.machine.name(),
                V::name(V::EXIT_INITIALIZATION_MODE)
            ))),
            Causality::Output => Err(Failure::error(format!(
                "output {} (value reference {vr}) cannot be set",
                v.name
            ))),
            Causality::CalculatedParameter => Err(Failure::error(format!(
                "calculated parameter {} (value reference {vr}) cannot be set",
                v.name
            ))),
            Causality::Local => Err(Failure::error(format!(
                "local variable {} (value reference {vr}) cannot be set; states are set \
                 with SetContinuousStates (Model Exchange)",
                v.name
            ))),
        }
    }

    /// Get Real (FMI 2.0) / Float64 (FMI 3.0).
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> FmiResult {
        V::check_lengths(vrs.len(), out.len())?;
        let want = VarType::Real;
        // Two passes over the table (an index each), so that nothing is allocated per call.
        let mut need_sim = false;
        for &vr in vrs {
            if let Target::Var(v) = lookup::<V>(vr, want)? {
                need_sim |= matches!(
                    v.slot,
                    Slot::Output(_) | Slot::Calculated(_) | Slot::State(_) | Slot::Derivative(_)
                );
            }
        }
        if need_sim {
            self.core.prepare().map_err(sim_failure)?;
        }
        let core = &self.core;
        for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
            *o = match lookup::<V>(vr, want)? {
                Target::Time => core.time(),
                Target::Var(v) => match v.slot {
                    Slot::RealParam { get, .. } => get(core.params()),
                    Slot::Input(which) => core.input(which),
                    Slot::Output(id) => core.outputs().get(id),
                    Slot::Calculated(id) => core.constants().get(id),
                    Slot::State(k) => state_entry(core.state_vector(), k),
                    Slot::Derivative(k) => state_entry(core.derivatives(), k),
                    _ => return Err(no_value(vr)),
                },
            };
        }
        Ok(Status::Ok)
    }

    /// Set Real / Float64; an input far outside the physical scale is a Warning.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> FmiResult {
        V::check_lengths(vrs.len(), values.len())?;
        let want = VarType::Real;
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = self.check_settable(lookup::<V>(vr, want)?, vr)?;
            if !x.is_finite() {
                return Err(Failure::error(format!(
                    "value {x} for {} (value reference {vr}) is not finite",
                    v.name
                )));
            }
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = self.check_settable(lookup::<V>(vr, want)?, vr)?;
            match v.slot {
                Slot::Input(which) => self.core.set_input(which, x),
                Slot::RealParam { set, .. } => set(self.core.params_mut(), x),
                _ => return Err(not_settable(v)),
            }
        }
        // An input far outside the physical scale is named now, before any step crawls.
        let warnings = self.core.take_input_warnings();
        Ok(self.log_warnings(&warnings))
    }

    /// Get Integer / Int32.
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> FmiResult {
        V::check_lengths(vrs.len(), out.len())?;
        let want = VarType::Integer;
        for &vr in vrs {
            lookup::<V>(vr, want)?;
        }
        for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
            *o = match lookup::<V>(vr, want)? {
                Target::Var(Variable {
                    slot: Slot::IntParam { get, .. },
                    ..
                }) => get(self.core.params()),
                _ => return Err(no_value(vr)),
            };
        }
        Ok(Status::Ok)
    }

    /// Set Integer / Int32.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> FmiResult {
        V::check_lengths(vrs.len(), values.len())?;
        let want = VarType::Integer;
        for &vr in vrs {
            self.check_settable(lookup::<V>(vr, want)?, vr)?;
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = self.check_settable(lookup::<V>(vr, want)?, vr)?;
            match v.slot {
                Slot::IntParam { set, .. } => set(self.core.params_mut(), x),
                _ => return Err(not_settable(v)),
            }
        }
        Ok(Status::Ok)
    }

    /// Get Boolean, as the version's C boolean (`fmi2Boolean` int, `fmi3Boolean` byte).
    pub fn get_boolean<B: From<bool>>(&mut self, vrs: &[u32], out: &mut [B]) -> FmiResult {
        V::check_lengths(vrs.len(), out.len())?;
        let want = VarType::Boolean;
        for &vr in vrs {
            lookup::<V>(vr, want)?;
        }
        for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
            *o = match lookup::<V>(vr, want)? {
                Target::Var(Variable {
                    slot: Slot::BoolParam { get, .. },
                    ..
                }) => B::from(get(self.core.params())),
                _ => return Err(no_value(vr)),
            };
        }
        Ok(Status::Ok)
    }

    /// Set Boolean: any non-zero value is true (C convention).
    pub fn set_boolean<B: Copy + Default + PartialEq>(
        &mut self,
        vrs: &[u32],
        values: &[B],
    ) -> FmiResult {
        V::check_lengths(vrs.len(), values.len())?;
        let want = VarType::Boolean;
        for &vr in vrs {
            self.check_settable(lookup::<V>(vr, want)?, vr)?;
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = self.check_settable(lookup::<V>(vr, want)?, vr)?;
            match v.slot {
                Slot::BoolParam { set, .. } => set(self.core.params_mut(), x != B::default()),
                _ => return Err(not_settable(v)),
            }
        }
        Ok(Status::Ok)
    }
}
