//! The unsafe boundary: instance and FMU-state handles, NULL/length helpers and the panic
//! boundary around every entry point (after rustls-ffi's `ffi_panic_boundary!`).
//!
//! - An `fmi2Component` is a `Box<InstanceHandle>` turned into a raw pointer; an
//!   `fmi2FMUstate` a `Box<StateHandle>`. Each starts with a magic number that is checked
//!   on every call and cleared on free: a pointer that is not ours, or one already freed
//!   and reused, is refused instead of being used (a best-effort check: reading 8 bytes
//!   behind a wild pointer is all it can do).
//! - A panic inside a call is caught, logged as fmi2Fatal, and leaves the instance in the
//!   `fatal` state, in which every later call is refused (fmi2Error) until it is freed.
//! - A NULL array with length 0 is an empty slice; NULL with length > 0 is fmi2Error with
//!   a message naming the argument.

use std::any::Any;
use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

use super::categories::Category;
use super::fmu_state::Saved;
use super::instance::{Failure, FmiResult, Instance};
use super::logger::Logger;
use super::state_machine::{check, Call, MachineState};
use super::types::fmi2Status::{self, *};
use super::types::{fmi2CallbackFunctions, fmi2Component, fmi2FMUstate};
use crate::fmi2::handle::Tagged;

const INSTANCE_MAGIC: u64 = 0x5452_494c_4159_4552; // "TRILAYER"
const STATE_MAGIC: u64 = 0x5452_494c_5354_4154; // "TRILSTAT"

type InstanceHandle = Tagged<Instance, INSTANCE_MAGIC>;

/// An FMU state handed to the importer.
pub type StateHandle = Tagged<Saved, STATE_MAGIC>;

pub fn into_component(instance: Instance) -> fmi2Component {
    InstanceHandle::into_raw(instance)
}

/// # Safety
/// As [`Tagged::get`] for an instance of this layer.
unsafe fn handle<'a>(c: fmi2Component) -> Option<&'a mut InstanceHandle> {
    // SAFETY: forwarded contract of this function.
    unsafe { InstanceHandle::get(c) }
}

/// `fmi2FreeInstance`: frees in every state; NULL and foreign pointers are ignored.
///
/// # Safety
/// `c` is NULL or a pointer from [`into_component`] (a foreign pointer to readable
/// memory is refused by the magic number); `c` is not used again by the importer.
pub unsafe fn free_component(c: fmi2Component) {
    // SAFETY: forwarded contract of this function.
    unsafe { InstanceHandle::free(c) };
}

pub fn panic_text(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".to_string()
    }
}

pub fn category_of(status: fmi2Status) -> Category {
    match status {
        fmi2Warning => Category::StatusWarning,
        fmi2Discard => Category::StatusDiscard,
        fmi2Fatal => Category::StatusFatal,
        _ => Category::StatusError,
    }
}

/// Run `f` on the instance behind `c`, after the state-machine check, inside the panic
/// boundary; log a failure with the function name and return its status.
///
/// # Safety
/// As [`free_component`], without the last clause. `f` may do unsafe pointer work on the call's other arguments.
pub unsafe fn guarded(
    c: fmi2Component,
    call: Call,
    f: impl FnOnce(&mut Instance) -> FmiResult,
) -> fmi2Status {
    // SAFETY: forwarded contract of this function.
    let Some(h) = (unsafe { handle(c) }) else {
        // No instance, so no logger to tell: the status is all the importer gets.
        return fmi2Error;
    };
    let instance = &mut h.value;
    if let Err(text) = check(call, instance.machine) {
        instance.logger.log(fmi2Error, Category::StatusError, &text);
        return fmi2Error;
    }
    run(instance, call, f)
}

/// [`guarded`] without the state-machine check, for a function whose only answer is an
/// explanation (fmi2CancelStep). A broken (fatal) instance is still refused.
///
/// # Safety
/// As [`guarded`].
pub unsafe fn guarded_unchecked(
    c: fmi2Component,
    call: Call,
    f: impl FnOnce(&mut Instance) -> FmiResult,
) -> fmi2Status {
    // SAFETY: forwarded contract of this function.
    let Some(h) = (unsafe { handle(c) }) else {
        return fmi2Error;
    };
    let instance = &mut h.value;
    if instance.machine == MachineState::Fatal {
        if let Err(text) = check(call, MachineState::Fatal) {
            instance.logger.log(fmi2Error, Category::StatusError, &text);
        }
        return fmi2Error;
    }
    run(instance, call, f)
}

fn run(
    instance: &mut Instance,
    call: Call,
    f: impl FnOnce(&mut Instance) -> FmiResult,
) -> fmi2Status {
    instance.call = call.name();
    match catch_unwind(AssertUnwindSafe(|| f(&mut *instance))) {
        Ok(Ok(status)) => status,
        Ok(Err(Failure { status, message })) => {
            instance.logger.log(
                status,
                category_of(status),
                &format!("{}: {message}", call.name()),
            );
            status
        }
        Err(payload) => {
            instance.machine = MachineState::Fatal;
            instance.logger.log(
                fmi2Fatal,
                Category::StatusFatal,
                &format!(
                    "{}: internal error (panic: {}); the instance is unusable, free it",
                    call.name(),
                    panic_text(payload.as_ref())
                ),
            );
            fmi2Fatal
        }
    }
}

/// `fmi2Instantiate`'s panic boundary: a panic is logged (if there is a logger) and
/// returns NULL.
pub fn guarded_instantiate(
    callbacks: &fmi2CallbackFunctions,
    f: impl FnOnce() -> fmi2Component,
) -> fmi2Component {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(c) => c,
        Err(payload) => {
            let text = format!(
                "fmi2Instantiate: internal error (panic: {})",
                panic_text(payload.as_ref())
            );
            // The logger call itself cannot panic; guard it anyway, never unwind into C.
            let _ = catch_unwind(AssertUnwindSafe(|| {
                Logger::new(callbacks, "", true).log(fmi2Fatal, Category::StatusFatal, &text)
            }));
            std::ptr::null_mut()
        }
    }
}

// ---- argument helpers ------------------------------------------------------------------

/// What `slice` and `slice_mut` require of a non-empty array: non-null, aligned, and
/// `n` elements no larger than `isize::MAX` bytes (the preconditions of `from_raw_parts`
/// this code can check).
fn check_array<T>(ptr: *const T, n: usize, arg: &str) -> Result<(), Failure> {
    if ptr.is_null() {
        return Err(Failure::error(format!(
            "argument {arg} is NULL but its length is {n}"
        )));
    }
    if !ptr.is_aligned()
        || n.checked_mul(size_of::<T>())
            .filter(|&b| b <= isize::MAX as usize)
            .is_none()
    {
        return Err(Failure::error(format!(
            "argument {arg}: invalid pointer or length {n}"
        )));
    }
    Ok(())
}

/// `ptr[0..n]` as a slice; NULL is fine only with `n == 0`.
///
/// # Safety
/// If non-null, `ptr` points to `n` initialized, aligned `T`s that stay valid and are not
/// written during the call (the FMI contract for input arrays).
pub unsafe fn slice<'a, T>(ptr: *const T, n: usize, arg: &str) -> Result<&'a [T], Failure> {
    if n == 0 {
        return Ok(&[]);
    }
    check_array(ptr, n, arg)?;
    // SAFETY: non-null, aligned, size fits isize; validity per the caller's contract.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// `ptr[0..n]` as a mutable slice; NULL is fine only with `n == 0`.
///
/// # Safety
/// If non-null, `ptr` points to `n` writable, aligned `T`s not aliased during the call.
pub unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, arg: &str) -> Result<&'a mut [T], Failure> {
    if n == 0 {
        return Ok(&mut []);
    }
    check_array(ptr.cast_const(), n, arg)?;
    // SAFETY: non-null, aligned, size fits isize; validity and exclusivity per the caller.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// A single output argument (`size_t*`, `fmi2Real*`, ...).
///
/// # Safety
/// If non-null, `ptr` is writable and aligned.
pub unsafe fn out_ref<'a, T>(ptr: *mut T, arg: &str) -> Result<&'a mut T, Failure> {
    if ptr.is_null() || !ptr.is_aligned() {
        return Err(Failure::error(format!("argument {arg} is NULL")));
    }
    // SAFETY: non-null and aligned; writable per the caller's contract.
    Ok(unsafe { &mut *ptr })
}

/// A C string argument as UTF-8 text.
///
/// # Safety
/// If non-null, `ptr` points to a NUL-terminated string valid during the call.
pub unsafe fn text<'a>(ptr: *const c_char, arg: &str) -> Result<&'a str, Failure> {
    if ptr.is_null() {
        return Err(Failure::error(format!("argument {arg} is NULL")));
    }
    // SAFETY: non-null and NUL-terminated per the caller's contract.
    let s = unsafe { CStr::from_ptr(ptr) };
    s.to_str()
        .map_err(|_| Failure::error(format!("argument {arg} is not UTF-8")))
}

// ---- FMU states ---------------------------------------------------------------------------

pub fn into_fmu_state(state: Saved) -> fmi2FMUstate {
    StateHandle::into_raw(state)
}

/// The FMU state behind `s`.
///
/// # Safety
/// As [`Tagged::get`] for a state of this layer.
pub unsafe fn fmu_state<'a>(s: fmi2FMUstate, arg: &str) -> Result<&'a mut StateHandle, Failure> {
    if s.is_null() {
        return Err(Failure::error(format!("argument {arg} is NULL")));
    }
    // SAFETY: forwarded contract of this function.
    unsafe { StateHandle::get(s) }.ok_or_else(|| {
        Failure::error(format!(
            "argument {arg} is not an FMU state of this FMU (or was freed)"
        ))
    })
}

/// `fmi2FreeFMUstate` of `*s`: NULL is a no-op; `*s` is set to NULL.
///
/// # Safety
/// As [`fmu_state`] for `*s`.
pub unsafe fn free_fmu_state(s: &mut fmi2FMUstate) -> Result<(), Failure> {
    if s.is_null() {
        return Ok(());
    }
    // SAFETY: forwarded contract; `fmu_state` refuses what is not ours before `free`.
    unsafe { fmu_state(*s, "*FMUstate") }?;
    // SAFETY: as above; checked just now.
    unsafe { StateHandle::free(*s) };
    *s = std::ptr::null_mut();
    Ok(())
}

#[cfg(test)]
mod tests {
    use std::ffi::{c_void, CStr};
    use std::sync::Mutex;

    use super::*;
    use crate::fmi2::types::*;

    type Records = Mutex<Vec<(fmi2Status, String)>>;

    extern "C" fn record(
        env: fmi2ComponentEnvironment,
        _name: fmi2String,
        status: fmi2Status,
        _category: fmi2String,
        _format: fmi2String,
        message: fmi2String,
    ) {
        // SAFETY: the test passes a live `Records` as env and the FMU a C string.
        let (log, text) = unsafe { (&*(env as *const Records), CStr::from_ptr(message)) };
        if let Ok(mut r) = log.lock() {
            r.push((status, text.to_string_lossy().into_owned()));
        }
    }

    // The logger below is a non-variadic function called through the variadic logger
    // type, which is sound only where both calls pass arguments alike; the tests in
    // tests/ use the testkit's real C-variadic logger instead (a unit test of this crate
    // cannot link the testkit, which links this crate).
    #[test]
    #[cfg_attr(
        not(all(
            any(target_os = "linux", target_os = "freebsd"),
            any(target_arch = "x86_64", target_arch = "aarch64")
        )),
        ignore = "needs the x86-64 or AArch64 Linux calling convention"
    )]
    fn a_panic_becomes_fatal_and_the_instance_is_refused_afterwards() {
        let log: Records = Mutex::new(Vec::new());
        type Fixed = extern "C" fn(
            fmi2ComponentEnvironment,
            fmi2String,
            fmi2Status,
            fmi2String,
            fmi2String,
            fmi2String,
        );
        // SAFETY: on the SysV x86-64 / AArch64 Linux ABIs a
        // variadic call with pointer/int arguments reaches a non-variadic callee intact.
        let logger = unsafe { std::mem::transmute::<Fixed, fmi2CallbackLogger>(record) };
        let cb = fmi2CallbackFunctions {
            logger: Some(logger),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: &log as *const Records as *mut c_void,
        };
        let guid = crate::variables::guid();
        let Ok(instance) = Instance::instantiate("p", fmi2CoSimulation, &guid, &cb, false) else {
            panic!("instantiate");
        };
        let c = into_component(instance);
        // SAFETY: `c` is live until free_component below.
        unsafe {
            assert_eq!(guarded(c, Call::GetReal, |_| panic!("boom")), fmi2Fatal);
            assert_eq!(guarded(c, Call::DoStep, |_| Ok(fmi2OK)), fmi2Error);
            assert_eq!(
                guarded_unchecked(c, Call::CancelStep, |_| Ok(fmi2OK)),
                fmi2Error
            );
            assert_eq!(guarded(c, Call::GetVersion, |_| Ok(fmi2OK)), fmi2OK);
            free_component(c);
        }
        let r = log.lock().map(|r| r.clone()).unwrap_or_default();
        assert_eq!(
            r,
            vec![
                (
                    fmi2Fatal,
                    "fmi2GetReal: internal error (panic: boom); the instance is unusable, free it"
                        .to_string()
                ),
                (
                    fmi2Error,
                    "fmi2DoStep: illegal call sequence (state fatal)".to_string()
                ),
                (
                    fmi2Error,
                    "fmi2CancelStep: illegal call sequence (state fatal)".to_string()
                ),
            ]
        );
    }

    #[test]
    fn slices_from_null_only_when_empty() {
        // SAFETY: NULL pointers, which the helpers must handle without dereferencing.
        unsafe {
            assert_eq!(
                slice::<u32>(std::ptr::null(), 0, "vr[]").map(<[u32]>::len),
                Ok(0)
            );
            let e = slice::<u32>(std::ptr::null(), 3, "vr[]").unwrap_err();
            assert_eq!(e.message, "argument vr[] is NULL but its length is 3");
            assert!(slice_mut::<f64>(std::ptr::null_mut(), 0, "value[]").is_ok());
            assert!(out_ref::<usize>(std::ptr::null_mut(), "size").is_err());
            let huge =
                slice::<f64>(std::ptr::dangling::<f64>(), usize::MAX / 4, "value[]").unwrap_err();
            assert!(huge.message.contains("invalid pointer or length"));
        }
    }
}
