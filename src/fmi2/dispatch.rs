//! The FMI 2.0 part of get/set: `fmi2SetRealInputDerivatives` and the (absent) String
//! variables. Real, Integer and Boolean are the neutral rules (`src/fmi/access.rs`), which
//! the exports call directly. All or nothing, as there: every value reference and value is
//! checked first, and only then is anything written.

#![forbid(unsafe_code)]

use crate::fmi::access::{lookup, Target};
use crate::fmi::status::{Failure, FmiResult, Status};
use crate::fmi::version::Version;
use crate::model::InputVar;
use crate::variables::{Slot, VarType};

use super::instance::Instance;
use super::Fmi2;

impl Instance {
    /// The FMU has no String variables: an empty request succeeds, any value reference
    /// is refused.
    pub fn get_or_set_string(&self, vrs: &[u32]) -> FmiResult {
        match vrs.first() {
            None => Ok(Status::Ok),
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
        Fmi2::check_lengths(vrs.len(), values.len())?;
        Fmi2::check_lengths(vrs.len(), orders.len())?;
        // All or nothing without allocating: check into a copy, commit it at the end.
        let mut slopes = InputVar::ALL.map(|w| self.core.input_derivative(w));
        for ((&vr, &order), &x) in vrs.iter().zip(orders).zip(values) {
            let Target::Var(v) = lookup::<Fmi2>(vr, VarType::Real)? else {
                return Err(Failure::error(format!("internal: value reference {vr}")));
            };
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
        Ok(Status::Ok)
    }
}
