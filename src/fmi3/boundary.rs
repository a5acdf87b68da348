//! The neutral guard (`src/fmi/guard.rs`) with the FMI 3.0 status at its edge: every export
//! of this layer that takes an instance runs in [`guarded`]; what the guard does — handle
//! check, call-order check, panic boundary, logging, and the FMI 3.0 rule that an fmi3Error
//! leaves the instance in Terminated (`Fmi3::after_error`) — is written once there.

use crate::fmi::guard;
use crate::fmi::status::FmiResult;

use super::instance::Instance;
use super::state_machine::Call;
use super::types::{fmi3Instance, fmi3Status};
use super::Fmi3;

/// Run `f` on the instance behind `c` inside the neutral guard; the FMI 3.0 status.
///
/// # Safety
/// As `crate::fmi::guard::guarded`: `c` is NULL, an instance of this layer not yet freed,
/// or a foreign pointer to readable memory. `f` may do unsafe pointer work on the call's
/// other arguments.
pub unsafe fn guarded(
    c: fmi3Instance,
    call: Call,
    f: impl FnOnce(&mut Instance) -> FmiResult,
) -> fmi3Status {
    // SAFETY: forwarded contract of this function.
    fmi3Status::from(unsafe { guard::guarded::<Fmi3>(c, call, f) })
}
