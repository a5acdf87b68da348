//! The importer's logger for the tests: `trilayer_testkit_logger` in src/logger.c, a real
//! C-variadic function of type `fmi2CallbackLogger`, compiled by build.rs with the target's
//! C compiler. It reads the variadic arguments with `va_arg` wherever the platform puts
//! them (registers or stack), so it is sound on every ABI, and passes the formatted message
//! to the Rust sink whose address is the first field of the componentEnvironment.
//!
//! A componentEnvironment for this logger is NULL (nothing is recorded) or the address of
//! a `#[repr(C)]` struct whose first field is a [`SinkFn`] ([`crate::fmi::Log`],
//! [`crate::fuzz::Sink`]).

use std::ffi::c_int;

use crate::abi2::{fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status, fmi2String};

extern "C" {
    /// src/logger.c: `void trilayer_testkit_logger(fmi2ComponentEnvironment,
    /// fmi2String instance, fmi2Status, fmi2String category, fmi2String message, ...)`.
    pub fn trilayer_testkit_logger(
        env: fmi2ComponentEnvironment,
        instance: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    );
}

/// What the C logger calls with the message formatted: `(env, instance, status, category,
/// format, message)`. For the format "%s", `message` is the variadic argument as the FMU
/// passed it (possibly NULL); any other format is expanded by `vsnprintf`.
pub type SinkFn =
    extern "C" fn(fmi2ComponentEnvironment, fmi2String, c_int, fmi2String, fmi2String, fmi2String);

/// The C-variadic logger as the FMU's callback type (no cast: the declaration above has
/// exactly the type of `fmi2CallbackLogger`).
pub fn logger() -> fmi2CallbackLogger {
    trilayer_testkit_logger
}

/// The status a sink received, back as the enum (`None`: not an fmi2Status value).
pub fn status(code: c_int) -> Option<fmi2Status> {
    use fmi2Status::*;
    [
        fmi2OK,
        fmi2Warning,
        fmi2Discard,
        fmi2Error,
        fmi2Fatal,
        fmi2Pending,
    ]
    .into_iter()
    .find(|s| *s as c_int == code)
}
