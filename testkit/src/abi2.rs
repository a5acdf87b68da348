//! The FMI 2.0 C ABI as an importer sees it: the types of `fmi2TypesPlatform.h` and
//! `fmi2FunctionTypes.h`, and the functions of `fmi2Functions.h` (Co-Simulation and Model Exchange) declared `extern "C"`.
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

use std::ffi::c_char;

// The C types, from the FMU crate (one transcription of the headers for both sides).
pub use trilayer_fmu::abi::fmi2::*;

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
    // Model Exchange.
    pub fn fmi2EnterEventMode(_: fmi2Component) -> fmi2Status;
    pub fn fmi2NewDiscreteStates(_: fmi2Component, _: *mut fmi2EventInfo) -> fmi2Status;
    pub fn fmi2EnterContinuousTimeMode(_: fmi2Component) -> fmi2Status;
    pub fn fmi2CompletedIntegratorStep(
        _: fmi2Component,
        _: fmi2Boolean,
        _: *mut fmi2Boolean,
        _: *mut fmi2Boolean,
    ) -> fmi2Status;
    pub fn fmi2SetTime(_: fmi2Component, _: fmi2Real) -> fmi2Status;
    pub fn fmi2SetContinuousStates(_: fmi2Component, _: *const fmi2Real, _: usize) -> fmi2Status;
    pub fn fmi2GetDerivatives(_: fmi2Component, _: *mut fmi2Real, _: usize) -> fmi2Status;
    pub fn fmi2GetEventIndicators(_: fmi2Component, _: *mut fmi2Real, _: usize) -> fmi2Status;
    pub fn fmi2GetContinuousStates(_: fmi2Component, _: *mut fmi2Real, _: usize) -> fmi2Status;
    pub fn fmi2GetNominalsOfContinuousStates(
        _: fmi2Component,
        _: *mut fmi2Real,
        _: usize,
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
    let _: fmi2EnterEventModeTYPE = fmi2EnterEventMode;
    let _: fmi2NewDiscreteStatesTYPE = fmi2NewDiscreteStates;
    let _: fmi2EnterContinuousTimeModeTYPE = fmi2EnterContinuousTimeMode;
    let _: fmi2CompletedIntegratorStepTYPE = fmi2CompletedIntegratorStep;
    let _: fmi2SetTimeTYPE = fmi2SetTime;
    let _: fmi2SetContinuousStatesTYPE = fmi2SetContinuousStates;
    let _: fmi2GetRealVectorTYPE = fmi2GetDerivatives;
    let _: fmi2GetRealVectorTYPE = fmi2GetEventIndicators;
    let _: fmi2GetRealVectorTYPE = fmi2GetContinuousStates;
    let _: fmi2GetRealVectorTYPE = fmi2GetNominalsOfContinuousStates;
};
