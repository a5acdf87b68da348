//! The FMI 3.0 shapes of get/set: `nValues` beside `nValueReferences`, and the types this
//! FMU has no variables of. Float64, Int32 and Boolean are the neutral rules
//! (`src/fmi/access.rs`, with `time` as the value reference after the table), which the
//! exports call directly.
//!
//! Every variable is a scalar, so `nValues` must equal `nValueReferences`; the functions
//! are written against `nValues` (one value per reference *element*), so array variables
//! would change only how many values each reference takes (see docs/importers.md).

#![forbid(unsafe_code)]

use crate::fmi::access::refuse_type;
use crate::fmi::status::{Failure, FmiResult, Status};

use super::Fmi3;

/// `nValues` against the number of scalar elements the references name.
pub fn check_n_values(n_vr: usize, n_values: usize) -> Result<(), Failure> {
    if n_vr != n_values {
        return Err(Failure::error(format!(
            "nValues = {n_values} but the {n_vr} value references name {n_vr} scalar values (every variable of this FMU is a scalar)"
        )));
    }
    Ok(())
}

/// Refuse any value reference for a type this FMU has no variables of, naming the
/// variable's real type (or the reference as unknown).
pub fn no_variables_of(want: &str, vrs: &[u32]) -> FmiResult {
    match vrs.first() {
        None => Ok(Status::Ok),
        Some(&vr) => Err(refuse_type::<Fmi3>(vr, want)),
    }
}
