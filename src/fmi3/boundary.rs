//! The unsafe boundary of FMI 3.0: the instance and FMU-state handles and the panic
//! boundary, after `fmi2/boundary.rs`, whose argument helpers (`slice`, `slice_mut`,
//! `out_ref`, `text`) and panic text this layer uses as they are.
//!
//! - An `fmi3Instance` is a `Box<InstanceHandle>` as a raw pointer, an `fmi3FMUState` a
//!   `Box<StateHandle>`; each starts with a magic number of its own (not the FMI 2.0 ones:
//!   an FMI 2.0 component or state passed here is refused), checked on every call and
//!   cleared on free.
//! - The safe code speaks the shared `Failure`/`FmiResult` with fmi2Status, whose five
//!   values are FMI 3.0's; [`status3`] converts at the boundary.
//! - After every call, the FMI 3.0 rule: an fmi3Error leaves the instance in Terminated
//!   (`state_machine.rs`); a caught panic is fmi3Fatal and leaves it `fatal`.

use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::fmi2::boundary::{category_of, panic_text};
use crate::fmi2::categories::Category;
use crate::fmi2::instance::{Failure, FmiResult};
use crate::fmi2::types::fmi2Status;

use super::fmu_state::Saved;
use super::instance::Instance;
use super::logger::Logger;
use super::state_machine::{check, Call, MachineState};
use super::types::fmi3Status::{self, *};
use super::types::{fmi3FMUState, fmi3Instance};
use crate::fmi2::handle::Tagged;

const INSTANCE_MAGIC: u64 = 0x5452_494c_4659_4d33; // "TRILFYM3"
const STATE_MAGIC: u64 = 0x5452_494c_5354_4133; // "TRILSTA3"

type InstanceHandle = Tagged<Instance, INSTANCE_MAGIC>;

/// An FMU state handed to the importer.
pub type StateHandle = Tagged<Saved, STATE_MAGIC>;

/// The FMI 3.0 status of a shared-code status (the same numbers; fmi2Pending, which
/// nothing here produces, becomes fmi3Error).
pub fn status3(s: fmi2Status) -> fmi3Status {
    match s {
        fmi2Status::fmi2OK => fmi3OK,
        fmi2Status::fmi2Warning => fmi3Warning,
        fmi2Status::fmi2Discard => fmi3Discard,
        fmi2Status::fmi2Fatal => fmi3Fatal,
        fmi2Status::fmi2Error | fmi2Status::fmi2Pending => fmi3Error,
    }
}

pub fn into_instance(instance: Instance) -> fmi3Instance {
    InstanceHandle::into_raw(instance)
}

/// # Safety
/// As [`Tagged::get`] for an instance of this layer.
unsafe fn handle<'a>(c: fmi3Instance) -> Option<&'a mut InstanceHandle> {
    // SAFETY: forwarded contract of this function.
    unsafe { InstanceHandle::get(c) }
}

/// `fmi3FreeInstance`: frees in every state; NULL and foreign pointers are ignored.
///
/// # Safety
/// As [`handle`]; `c` is not used again by the importer.
pub unsafe fn free_instance(c: fmi3Instance) {
    // SAFETY: forwarded contract of this function.
    unsafe { InstanceHandle::free(c) };
}

/// Run `f` on the instance behind `c`, after the state-machine check, inside the panic
/// boundary; log a failure with the function name; apply the error rule.
///
/// # Safety
/// As [`free_instance`], without the last clause. `f` may do unsafe pointer work on the
/// call's other arguments.
pub unsafe fn guarded(
    c: fmi3Instance,
    call: Call,
    f: impl FnOnce(&mut Instance) -> FmiResult,
) -> fmi3Status {
    // SAFETY: forwarded contract of this function.
    let Some(h) = (unsafe { handle(c) }) else {
        return fmi3Error;
    };
    let instance = &mut h.value;
    if let Err(text) = check(call, instance.machine) {
        instance.logger.log(fmi3Error, Category::StatusError, &text);
        enter_terminated(instance);
        return fmi3Error;
    }
    instance.call = call.name();
    let status = match catch_unwind(AssertUnwindSafe(|| f(&mut *instance))) {
        Ok(Ok(status)) => status3(status),
        Ok(Err(Failure { status, message })) => {
            instance.logger.log(
                status3(status),
                category_of(status),
                &format!("{}: {message}", call.name()),
            );
            status3(status)
        }
        Err(payload) => {
            instance.machine = MachineState::Fatal;
            instance.logger.log(
                fmi3Fatal,
                Category::StatusFatal,
                &format!(
                    "{}: internal error (panic: {}); the instance is unusable, free it",
                    call.name(),
                    panic_text(payload.as_ref())
                ),
            );
            fmi3Fatal
        }
    };
    if status == fmi3Error {
        enter_terminated(instance);
    }
    status
}

/// FMI 3.0 §2.3: an fmi3Error in FMU State Settable leads to Terminated (not out of fatal).
fn enter_terminated(instance: &mut Instance) {
    if instance.machine != MachineState::Fatal {
        instance.machine = MachineState::Terminated;
    }
}

/// The instantiate functions' panic boundary: a panic is logged (if there is a logger)
/// and returns NULL.
pub fn guarded_instantiate(
    logger: impl FnOnce() -> Logger,
    name: &str,
    f: impl FnOnce() -> fmi3Instance,
) -> fmi3Instance {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(c) => c,
        Err(payload) => {
            let text = format!(
                "{name}: internal error (panic: {})",
                panic_text(payload.as_ref())
            );
            let _ = catch_unwind(AssertUnwindSafe(|| {
                logger().log(fmi3Fatal, Category::StatusFatal, &text)
            }));
            std::ptr::null_mut()
        }
    }
}

// ---- FMU states ---------------------------------------------------------------------------

pub fn into_fmu_state(state: Saved) -> fmi3FMUState {
    StateHandle::into_raw(state)
}

/// The FMU state behind `s`.
///
/// # Safety
/// As [`Tagged::get`] for a state of this layer.
pub unsafe fn fmu_state<'a>(s: fmi3FMUState, arg: &str) -> Result<&'a mut StateHandle, Failure> {
    if s.is_null() {
        return Err(Failure::error(format!("argument {arg} is NULL")));
    }
    // SAFETY: forwarded contract of this function.
    unsafe { StateHandle::get(s) }.ok_or_else(|| {
        Failure::error(format!(
            "argument {arg} is not an FMU state of this FMI 3.0 FMU (or was freed)"
        ))
    })
}

/// `fmi3FreeFMUState` of `*s`: NULL is a no-op; `*s` is set to NULL.
///
/// # Safety
/// As [`fmu_state`] for `*s`.
pub unsafe fn free_fmu_state(s: &mut fmi3FMUState) -> Result<(), Failure> {
    if s.is_null() {
        return Ok(());
    }
    // SAFETY: forwarded contract; `fmu_state` refuses what is not ours before `free`.
    unsafe { fmu_state(*s, "*FMUState") }?;
    // SAFETY: as above; checked just now.
    unsafe { StateHandle::free(*s) };
    *s = std::ptr::null_mut();
    Ok(())
}
