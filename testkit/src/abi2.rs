//! The FMI 2.0 C ABI as an importer sees it: the types of `fmi2TypesPlatform.h` and
//! `fmi2FunctionTypes.h`, and the 34 functions of `fmi2Functions.h` declared `extern "C"`.
//! The declarations resolve to the FMU's `#[no_mangle]` exports, which the test binary
//! links through the FMU's rlib: the tests call exactly the symbols an importer loads,
//! never the FMU's Rust modules (those are private).
//!
//! Enumerations the importer passes to the FMU (`fmi2Type`, `fmi2StatusKind`) are
//! `c_int` newtypes, so that a test can pass any integer; `fmi2Status` is the header's
//! enum (the FMU only ever returns its six values).
//!
//! The names follow the standards' spelling, hence the lint exemptions.
#![allow(
    non_camel_case_types,
    non_snake_case,
    non_upper_case_globals,
    dead_code
)]

use std::ffi::{c_char, c_int, c_uint, c_void};

// ---- fmi2TypesPlatform.h ("default") -------------------------------------------------

/// The value of `fmi2TypesPlatform` for the default platform types.
pub const fmi2TypesPlatform: &std::ffi::CStr = c"default";
/// The value of `fmi2Version`.
pub const fmi2Version: &std::ffi::CStr = c"2.0";

pub type fmi2Component = *mut c_void;
pub type fmi2ComponentEnvironment = *mut c_void;
pub type fmi2FMUstate = *mut c_void;
pub type fmi2ValueReference = c_uint;
pub type fmi2Real = f64;
pub type fmi2Integer = c_int;
pub type fmi2Boolean = c_int;
pub type fmi2Char = c_char;
pub type fmi2String = *const fmi2Char;
pub type fmi2Byte = c_char;

pub const fmi2True: fmi2Boolean = 1;
pub const fmi2False: fmi2Boolean = 0;

// ---- fmi2FunctionTypes.h: enums -------------------------------------------------------

/// `typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;`
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum fmi2Status {
    fmi2OK = 0,
    fmi2Warning = 1,
    fmi2Discard = 2,
    fmi2Error = 3,
    fmi2Fatal = 4,
    fmi2Pending = 5,
}

/// `typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;`
#[repr(transparent)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct fmi2Type(pub c_int);
pub const fmi2ModelExchange: fmi2Type = fmi2Type(0);
pub const fmi2CoSimulation: fmi2Type = fmi2Type(1);

/// `typedef enum { fmi2DoStepStatus, fmi2PendingStatus, fmi2LastSuccessfulTime, fmi2Terminated } fmi2StatusKind;`
#[repr(transparent)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct fmi2StatusKind(pub c_int);
pub const fmi2DoStepStatus: fmi2StatusKind = fmi2StatusKind(0);
pub const fmi2PendingStatus: fmi2StatusKind = fmi2StatusKind(1);
pub const fmi2LastSuccessfulTime: fmi2StatusKind = fmi2StatusKind(2);
pub const fmi2Terminated: fmi2StatusKind = fmi2StatusKind(3);

// ---- fmi2FunctionTypes.h: callbacks ---------------------------------------------------

/// `typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String instanceName,
/// fmi2Status, fmi2String category, fmi2String message, ...);` (printf-style, C-variadic).
pub type fmi2CallbackLogger = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    ...
);
pub type fmi2CallbackAllocateMemory = unsafe extern "C" fn(usize, usize) -> *mut c_void;
pub type fmi2CallbackFreeMemory = unsafe extern "C" fn(*mut c_void);
pub type fmi2StepFinished = unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status);

/// `fmi2CallbackFunctions`. Every function pointer is nullable (`Option<fn>` has the
/// layout of a nullable C function pointer): FMPy passes `stepFinished = NULL`, and
/// this FMU never uses the memory callbacks (`canNotUseMemoryManagementFunctions`).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct fmi2CallbackFunctions {
    pub logger: Option<fmi2CallbackLogger>,
    pub allocateMemory: Option<fmi2CallbackAllocateMemory>,
    pub freeMemory: Option<fmi2CallbackFreeMemory>,
    pub stepFinished: Option<fmi2StepFinished>,
    pub componentEnvironment: fmi2ComponentEnvironment,
}

// ---- fmi2FunctionTypes.h: the 34 function types -----------------------------------------

// Common functions.
pub type fmi2GetTypesPlatformTYPE = unsafe extern "C" fn() -> *const c_char;
pub type fmi2GetVersionTYPE = unsafe extern "C" fn() -> *const c_char;
pub type fmi2SetDebugLoggingTYPE =
    unsafe extern "C" fn(fmi2Component, fmi2Boolean, usize, *const fmi2String) -> fmi2Status;
pub type fmi2InstantiateTYPE = unsafe extern "C" fn(
    fmi2String,
    fmi2Type,
    fmi2String,
    fmi2String,
    *const fmi2CallbackFunctions,
    fmi2Boolean,
    fmi2Boolean,
) -> fmi2Component;
pub type fmi2FreeInstanceTYPE = unsafe extern "C" fn(fmi2Component);
pub type fmi2SetupExperimentTYPE = unsafe extern "C" fn(
    fmi2Component,
    fmi2Boolean,
    fmi2Real,
    fmi2Real,
    fmi2Boolean,
    fmi2Real,
) -> fmi2Status;
pub type fmi2EnterInitializationModeTYPE = unsafe extern "C" fn(fmi2Component) -> fmi2Status;
pub type fmi2ExitInitializationModeTYPE = unsafe extern "C" fn(fmi2Component) -> fmi2Status;
pub type fmi2TerminateTYPE = unsafe extern "C" fn(fmi2Component) -> fmi2Status;
pub type fmi2ResetTYPE = unsafe extern "C" fn(fmi2Component) -> fmi2Status;
pub type fmi2GetRealTYPE = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *mut fmi2Real,
) -> fmi2Status;
pub type fmi2GetIntegerTYPE = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *mut fmi2Integer,
) -> fmi2Status;
pub type fmi2GetBooleanTYPE = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *mut fmi2Boolean,
) -> fmi2Status;
pub type fmi2GetStringTYPE = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *mut fmi2String,
) -> fmi2Status;
pub type fmi2SetRealTYPE = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2Real,
) -> fmi2Status;
pub type fmi2SetIntegerTYPE = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2Integer,
) -> fmi2Status;
pub type fmi2SetBooleanTYPE = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2Boolean,
) -> fmi2Status;
pub type fmi2SetStringTYPE = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2String,
) -> fmi2Status;
pub type fmi2GetFMUstateTYPE = unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
pub type fmi2SetFMUstateTYPE = unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> fmi2Status;
pub type fmi2FreeFMUstateTYPE =
    unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
pub type fmi2SerializedFMUstateSizeTYPE =
    unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut usize) -> fmi2Status;
pub type fmi2SerializeFMUstateTYPE =
    unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut fmi2Byte, usize) -> fmi2Status;
pub type fmi2DeSerializeFMUstateTYPE =
    unsafe extern "C" fn(fmi2Component, *const fmi2Byte, usize, *mut fmi2FMUstate) -> fmi2Status;
pub type fmi2GetDirectionalDerivativeTYPE = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2ValueReference,
    usize,
    *const fmi2Real,
    *mut fmi2Real,
) -> fmi2Status;

// Co-Simulation functions.
pub type fmi2SetRealInputDerivativesTYPE = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2Integer,
    *const fmi2Real,
) -> fmi2Status;
pub type fmi2GetRealOutputDerivativesTYPE = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2Integer,
    *mut fmi2Real,
) -> fmi2Status;
pub type fmi2DoStepTYPE =
    unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status;
pub type fmi2CancelStepTYPE = unsafe extern "C" fn(fmi2Component) -> fmi2Status;
pub type fmi2GetStatusTYPE =
    unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Status) -> fmi2Status;
pub type fmi2GetRealStatusTYPE =
    unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Real) -> fmi2Status;
pub type fmi2GetIntegerStatusTYPE =
    unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Integer) -> fmi2Status;
pub type fmi2GetBooleanStatusTYPE =
    unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Boolean) -> fmi2Status;
pub type fmi2GetStringStatusTYPE =
    unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2String) -> fmi2Status;

// ---- fmi2Functions.h ---------------------------------------------------------------------

// Linked from the FMU's rlib (the `use trilayer_fmu as _` in lib.rs keeps it on the
// link line).
extern "C" {
    pub fn fmi2GetTypesPlatform() -> *const c_char;
    pub fn fmi2GetVersion() -> *const c_char;
    pub fn fmi2SetDebugLogging(
        _: fmi2Component,
        _: fmi2Boolean,
        _: usize,
        _: *const fmi2String,
    ) -> fmi2Status;
    pub fn fmi2Instantiate(
        _: fmi2String,
        _: fmi2Type,
        _: fmi2String,
        _: fmi2String,
        _: *const fmi2CallbackFunctions,
        _: fmi2Boolean,
        _: fmi2Boolean,
    ) -> fmi2Component;
    pub fn fmi2FreeInstance(_: fmi2Component);
    pub fn fmi2SetupExperiment(
        _: fmi2Component,
        _: fmi2Boolean,
        _: fmi2Real,
        _: fmi2Real,
        _: fmi2Boolean,
        _: fmi2Real,
    ) -> fmi2Status;
    pub fn fmi2EnterInitializationMode(_: fmi2Component) -> fmi2Status;
    pub fn fmi2ExitInitializationMode(_: fmi2Component) -> fmi2Status;
    pub fn fmi2Terminate(_: fmi2Component) -> fmi2Status;
    pub fn fmi2Reset(_: fmi2Component) -> fmi2Status;
    pub fn fmi2GetReal(
        _: fmi2Component,
        _: *const fmi2ValueReference,
        _: usize,
        _: *mut fmi2Real,
    ) -> fmi2Status;
    pub fn fmi2GetInteger(
        _: fmi2Component,
        _: *const fmi2ValueReference,
        _: usize,
        _: *mut fmi2Integer,
    ) -> fmi2Status;
    pub fn fmi2GetBoolean(
        _: fmi2Component,
        _: *const fmi2ValueReference,
        _: usize,
        _: *mut fmi2Boolean,
    ) -> fmi2Status;
    pub fn fmi2GetString(
        _: fmi2Component,
        _: *const fmi2ValueReference,
        _: usize,
        _: *mut fmi2String,
    ) -> fmi2Status;
    pub fn fmi2SetReal(
        _: fmi2Component,
        _: *const fmi2ValueReference,
        _: usize,
        _: *const fmi2Real,
    ) -> fmi2Status;
    pub fn fmi2SetInteger(
        _: fmi2Component,
        _: *const fmi2ValueReference,
        _: usize,
        _: *const fmi2Integer,
    ) -> fmi2Status;
    pub fn fmi2SetBoolean(
        _: fmi2Component,
        _: *const fmi2ValueReference,
        _: usize,
        _: *const fmi2Boolean,
    ) -> fmi2Status;
    pub fn fmi2SetString(
        _: fmi2Component,
        _: *const fmi2ValueReference,
        _: usize,
        _: *const fmi2String,
    ) -> fmi2Status;
    pub fn fmi2GetFMUstate(_: fmi2Component, _: *mut fmi2FMUstate) -> fmi2Status;
    pub fn fmi2SetFMUstate(_: fmi2Component, _: fmi2FMUstate) -> fmi2Status;
    pub fn fmi2FreeFMUstate(_: fmi2Component, _: *mut fmi2FMUstate) -> fmi2Status;
    pub fn fmi2SerializedFMUstateSize(
        _: fmi2Component,
        _: fmi2FMUstate,
        _: *mut usize,
    ) -> fmi2Status;
    pub fn fmi2SerializeFMUstate(
        _: fmi2Component,
        _: fmi2FMUstate,
        _: *mut fmi2Byte,
        _: usize,
    ) -> fmi2Status;
    pub fn fmi2DeSerializeFMUstate(
        _: fmi2Component,
        _: *const fmi2Byte,
        _: usize,
        _: *mut fmi2FMUstate,
    ) -> fmi2Status;
    pub fn fmi2GetDirectionalDerivative(
        _: fmi2Component,
        _: *const fmi2ValueReference,
        _: usize,
        _: *const fmi2ValueReference,
        _: usize,
        _: *const fmi2Real,
        _: *mut fmi2Real,
    ) -> fmi2Status;
    pub fn fmi2SetRealInputDerivatives(
        _: fmi2Component,
        _: *const fmi2ValueReference,
        _: usize,
        _: *const fmi2Integer,
        _: *const fmi2Real,
    ) -> fmi2Status;
    pub fn fmi2GetRealOutputDerivatives(
        _: fmi2Component,
        _: *const fmi2ValueReference,
        _: usize,
        _: *const fmi2Integer,
        _: *mut fmi2Real,
    ) -> fmi2Status;
    pub fn fmi2DoStep(_: fmi2Component, _: fmi2Real, _: fmi2Real, _: fmi2Boolean) -> fmi2Status;
    pub fn fmi2CancelStep(_: fmi2Component) -> fmi2Status;
    pub fn fmi2GetStatus(_: fmi2Component, _: fmi2StatusKind, _: *mut fmi2Status) -> fmi2Status;
    pub fn fmi2GetRealStatus(_: fmi2Component, _: fmi2StatusKind, _: *mut fmi2Real) -> fmi2Status;
    pub fn fmi2GetIntegerStatus(
        _: fmi2Component,
        _: fmi2StatusKind,
        _: *mut fmi2Integer,
    ) -> fmi2Status;
    pub fn fmi2GetBooleanStatus(
        _: fmi2Component,
        _: fmi2StatusKind,
        _: *mut fmi2Boolean,
    ) -> fmi2Status;
    pub fn fmi2GetStringStatus(
        _: fmi2Component,
        _: fmi2StatusKind,
        _: *mut fmi2String,
    ) -> fmi2Status;
}

// Each declaration has the type of its `fmi2XxxTYPE`: a mismatch does not compile.
const _: () = {
    let _: fmi2GetTypesPlatformTYPE = fmi2GetTypesPlatform;
    let _: fmi2GetVersionTYPE = fmi2GetVersion;
    let _: fmi2SetDebugLoggingTYPE = fmi2SetDebugLogging;
    let _: fmi2InstantiateTYPE = fmi2Instantiate;
    let _: fmi2FreeInstanceTYPE = fmi2FreeInstance;
    let _: fmi2SetupExperimentTYPE = fmi2SetupExperiment;
    let _: fmi2EnterInitializationModeTYPE = fmi2EnterInitializationMode;
    let _: fmi2ExitInitializationModeTYPE = fmi2ExitInitializationMode;
    let _: fmi2TerminateTYPE = fmi2Terminate;
    let _: fmi2ResetTYPE = fmi2Reset;
    let _: fmi2GetRealTYPE = fmi2GetReal;
    let _: fmi2GetIntegerTYPE = fmi2GetInteger;
    let _: fmi2GetBooleanTYPE = fmi2GetBoolean;
    let _: fmi2GetStringTYPE = fmi2GetString;
    let _: fmi2SetRealTYPE = fmi2SetReal;
    let _: fmi2SetIntegerTYPE = fmi2SetInteger;
    let _: fmi2SetBooleanTYPE = fmi2SetBoolean;
    let _: fmi2SetStringTYPE = fmi2SetString;
    let _: fmi2GetFMUstateTYPE = fmi2GetFMUstate;
    let _: fmi2SetFMUstateTYPE = fmi2SetFMUstate;
    let _: fmi2FreeFMUstateTYPE = fmi2FreeFMUstate;
    let _: fmi2SerializedFMUstateSizeTYPE = fmi2SerializedFMUstateSize;
    let _: fmi2SerializeFMUstateTYPE = fmi2SerializeFMUstate;
    let _: fmi2DeSerializeFMUstateTYPE = fmi2DeSerializeFMUstate;
    let _: fmi2GetDirectionalDerivativeTYPE = fmi2GetDirectionalDerivative;
    let _: fmi2SetRealInputDerivativesTYPE = fmi2SetRealInputDerivatives;
    let _: fmi2GetRealOutputDerivativesTYPE = fmi2GetRealOutputDerivatives;
    let _: fmi2DoStepTYPE = fmi2DoStep;
    let _: fmi2CancelStepTYPE = fmi2CancelStep;
    let _: fmi2GetStatusTYPE = fmi2GetStatus;
    let _: fmi2GetRealStatusTYPE = fmi2GetRealStatus;
    let _: fmi2GetIntegerStatusTYPE = fmi2GetIntegerStatus;
    let _: fmi2GetBooleanStatusTYPE = fmi2GetBooleanStatus;
    let _: fmi2GetStringStatusTYPE = fmi2GetStringStatus;
};
