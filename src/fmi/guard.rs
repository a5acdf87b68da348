//! The one guard every export of every version runs in (after rustls-ffi's
//! `ffi_panic_boundary!` and Reference-FMUs' `allowedState()`): the handle check, the
//! call-order check against the version's table, the panic boundary, the logging of a
//! failure with the function's name, and the version's rule for the state after an Error.
//!
//! - A pointer that is not an instance of this version (NULL, foreign, freed, or of the
//!   other version) is refused with Error and nothing logged: there is no logger to reach.
//! - A panic inside a call is caught, logged as Fatal, and leaves the instance in the
//!   fatal state, in which every later call is refused until it is freed.

use std::ffi::c_void;
use std::panic::{catch_unwind, AssertUnwindSafe};

use super::args::panic_text;
use super::handle::Tagged;
use super::instance::Instance;
use super::logging::{Category, Log};
use super::status::{Failure, FmiResult, Status};
use super::version::{Machine, Version};

/// The pointer the importer gets for a new instance.
pub fn into_handle<V: Version>(instance: Instance<V>) -> *mut c_void {
    Tagged::into_raw(instance)
}

/// FreeInstance: frees in every state; NULL and foreign pointers are ignored.
///
/// # Safety
/// `p` is NULL, a pointer from [`into_handle`] of this version not yet freed, or a foreign
/// pointer to readable memory (which the magic number then refuses); `p` is not used again.
pub unsafe fn free_instance<V: Version>(p: *mut c_void) {
    // SAFETY: forwarded contract of this function.
    unsafe { Tagged::<Instance<V>>::free(p) };
}

/// Run `f` on the instance behind `p`, after the call-order check, inside the panic
/// boundary; log a failure with the function name; apply the version's error rule.
///
/// # Safety
/// As [`free_instance`], without the last clause. `f` may do unsafe pointer work on the
/// call's other arguments.
pub unsafe fn guarded<V: Version>(
    p: *mut c_void,
    call: V::Call,
    f: impl FnOnce(&mut Instance<V>) -> FmiResult,
) -> Status {
    // SAFETY: forwarded contract of this function.
    let Some(h) = (unsafe { Tagged::<Instance<V>>::get(p) }) else {
        // No instance, so no logger to tell: the status is all the importer gets.
        return Status::Error;
    };
    let instance = &mut h.value;
    if !V::allowed(call, instance.machine) {
        let text = V::illegal(call, instance.machine);
        instance
            .logger
            .log(Status::Error, Category::StatusError, &text);
        instance.machine = V::after_error(instance.machine);
        return Status::Error;
    }
    run(instance, call, f)
}

/// [`guarded`] without the call-order check, for a function whose only answer is an
/// explanation (FMI 2.0 fmi2CancelStep, whose state never occurs). A broken (fatal)
/// instance is still refused.
///
/// # Safety
/// As [`guarded`].
pub unsafe fn guarded_unchecked<V: Version>(
    p: *mut c_void,
    call: V::Call,
    f: impl FnOnce(&mut Instance<V>) -> FmiResult,
) -> Status {
    // SAFETY: forwarded contract of this function.
    let Some(h) = (unsafe { Tagged::<Instance<V>>::get(p) }) else {
        return Status::Error;
    };
    let instance = &mut h.value;
    if instance.machine == V::State::FATAL {
        if !V::allowed(call, V::State::FATAL) {
            let text = V::illegal(call, V::State::FATAL);
            instance
                .logger
                .log(Status::Error, Category::StatusError, &text);
        }
        return Status::Error;
    }
    run(instance, call, f)
}

fn run<V: Version>(
    instance: &mut Instance<V>,
    call: V::Call,
    f: impl FnOnce(&mut Instance<V>) -> FmiResult,
) -> Status {
    let name = V::name(call);
    instance.call = name;
    let status = match catch_unwind(AssertUnwindSafe(|| f(&mut *instance))) {
        Ok(Ok(status)) => status,
        Ok(Err(Failure { status, message })) => {
            instance
                .logger
                .log(status, status.category(), &format!("{name}: {message}"));
            status
        }
        Err(payload) => {
            instance.machine = V::State::FATAL;
            instance.logger.log(
                Status::Fatal,
                Category::StatusFatal,
                &format!(
                    "{name}: internal error (panic: {}); the instance is unusable, free it",
                    panic_text(payload.as_ref())
                ),
            );
            Status::Fatal
        }
    };
    if status == Status::Error {
        instance.machine = V::after_error(instance.machine);
    }
    status
}

/// An instantiate function's panic boundary: a panic is logged (with the logger `logger`
/// makes, if it has a callback) and the function returns NULL.
pub fn guarded_instantiate<L: Log>(
    logger: impl FnOnce() -> L,
    function: &str,
    f: impl FnOnce() -> *mut c_void,
) -> *mut c_void {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(c) => c,
        Err(payload) => {
            let text = format!(
                "{function}: internal error (panic: {})",
                panic_text(payload.as_ref())
            );
            // The logger call itself cannot panic; guard it anyway, never unwind into C.
            let _ = catch_unwind(AssertUnwindSafe(|| {
                logger().log(Status::Fatal, Category::StatusFatal, &text)
            }));
            std::ptr::null_mut()
        }
    }
}
