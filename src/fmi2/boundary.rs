//! The neutral guard (`src/fmi/guard.rs`) with the FMI 2.0 status at its edge: every
//! export of this layer runs in [`guarded`] (or, for fmi2CancelStep, [`guarded_unchecked`]);
//! what the guard does — handle check, call-order check, panic boundary, logging — is
//! written once there.
//!
//! Every fmi2Error means "refused, no effect" (`Fmi2::after_error` keeps the state); a
//! caught panic is fmi2Fatal and leaves the instance `fatal`.

use crate::fmi::guard;
use crate::fmi::status::FmiResult;

use super::instance::Instance;
use super::state_machine::Call;
use super::types::{fmi2Component, fmi2Status};
use super::Fmi2;

/// Run `f` on the instance behind `c` inside the neutral guard; the FMI 2.0 status.
///
/// # Safety
/// As `crate::fmi::guard::guarded`: `c` is NULL, an instance of this layer not yet freed,
/// or a foreign pointer to readable memory. `f` may do unsafe pointer work on the call's
/// other arguments.
pub unsafe fn guarded(
    c: fmi2Component,
    call: Call,
    f: impl FnOnce(&mut Instance) -> FmiResult,
) -> fmi2Status {
    // SAFETY: forwarded contract of this function.
    fmi2Status::from(unsafe { guard::guarded::<Fmi2>(c, call, f) })
}

/// [`guarded`] without the call-order check (fmi2CancelStep); a fatal instance is refused.
///
/// # Safety
/// As [`guarded`].
pub unsafe fn guarded_unchecked(
    c: fmi2Component,
    call: Call,
    f: impl FnOnce(&mut Instance) -> FmiResult,
) -> fmi2Status {
    // SAFETY: forwarded contract of this function.
    fmi2Status::from(unsafe { guard::guarded_unchecked::<Fmi2>(c, call, f) })
}

#[cfg(test)]
mod tests {
    use std::ffi::{c_void, CStr};
    use std::sync::Mutex;

    use super::*;
    use crate::fmi::status::Status;
    use crate::fmi2::types::fmi2Status::*;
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
        let Ok(instance) = Instance::instantiate("p", fmi2CoSimulation, guid, &cb, false) else {
            panic!("instantiate");
        };
        let c = guard::into_handle(instance);
        // SAFETY: `c` is live until free_component below.
        unsafe {
            assert_eq!(guarded(c, Call::GetReal, |_| panic!("boom")), fmi2Fatal);
            assert_eq!(guarded(c, Call::DoStep, |_| Ok(Status::Ok)), fmi2Error);
            assert_eq!(
                guarded_unchecked(c, Call::CancelStep, |_| Ok(Status::Ok)),
                fmi2Error
            );
            assert_eq!(guarded(c, Call::GetVersion, |_| Ok(Status::Ok)), fmi2OK);
            guard::free_instance::<Fmi2>(c);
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
}
