//! The C types of FMI 3.0 (`fmi3PlatformTypes.h`, `fmi3FunctionTypes.h`), transcribed once.
//!
//! Enumerations the importer passes *to* us (`fmi3DependencyKind`,
//! `fmi3IntervalQualifier` as output only) are not needed as Rust enums; `fmi3Status` is
//! only ever produced by this crate, so it is a `repr(C)` enum with the header's values.
//! `fmi3Boolean` and `fmi3Clock` are C `bool`: one byte, which Rust's `bool` is (same size,
//! alignment and ABI as C99 `_Bool`). A C caller passing a byte other than 0 or 1 through
//! an `fmi3Boolean` breaks the C contract too (it is undefined behaviour in C as well).
//!
//! The names follow the standard's spelling, hence the lint exemptions.
//! Transcribed whole: a few values (e.g. the `Pending` status, `fmi3True`) are not used
//! by this FMU.
#![allow(
    non_camel_case_types,
    non_snake_case,
    non_upper_case_globals,
    dead_code,
    missing_docs
)]

use std::ffi::{c_char, c_void};

// ---- fmi3PlatformTypes.h -------------------------------------------------------------------

/// The value of `fmi3Version` (returned by fmi3GetVersion).
pub const fmi3Version: &std::ffi::CStr = c"3.0";

pub type fmi3Instance = *mut c_void;
pub type fmi3InstanceEnvironment = *mut c_void;
pub type fmi3FMUState = *mut c_void;
pub type fmi3ValueReference = u32;
pub type fmi3Float32 = f32;
pub type fmi3Float64 = f64;
pub type fmi3Int8 = i8;
pub type fmi3UInt8 = u8;
pub type fmi3Int16 = i16;
pub type fmi3UInt16 = u16;
pub type fmi3Int32 = i32;
pub type fmi3UInt32 = u32;
pub type fmi3Int64 = i64;
pub type fmi3UInt64 = u64;
pub type fmi3Boolean = bool;
pub type fmi3Char = c_char;
pub type fmi3String = *const fmi3Char;
pub type fmi3Byte = u8;
pub type fmi3Binary = *const fmi3Byte;
pub type fmi3Clock = bool;

pub const fmi3True: fmi3Boolean = true;
pub const fmi3False: fmi3Boolean = false;

// ---- fmi3FunctionTypes.h: enums -------------------------------------------------------------

/// `typedef enum { fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal } fmi3Status;`
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum fmi3Status {
    fmi3OK = 0,
    fmi3Warning = 1,
    fmi3Discard = 2,
    fmi3Error = 3,
    fmi3Fatal = 4,
}

impl From<crate::fmi::status::Status> for fmi3Status {
    /// The status cast at the edge: the neutral values are this header's.
    fn from(s: crate::fmi::status::Status) -> fmi3Status {
        use crate::fmi::status::Status;
        match s {
            Status::Ok => fmi3Status::fmi3OK,
            Status::Warning => fmi3Status::fmi3Warning,
            Status::Discard => fmi3Status::fmi3Discard,
            Status::Error => fmi3Status::fmi3Error,
            Status::Fatal => fmi3Status::fmi3Fatal,
        }
    }
}

/// `fmi3DependencyKind` (written by fmi3GetVariableDependencies only).
#[repr(transparent)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct fmi3DependencyKind(pub std::ffi::c_int);

/// `fmi3IntervalQualifier` (written by fmi3GetIntervalDecimal/Fraction only).
#[repr(transparent)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct fmi3IntervalQualifier(pub std::ffi::c_int);

// ---- fmi3FunctionTypes.h: callbacks -----------------------------------------------------------

/// `typedef void (*fmi3LogMessageCallback)(fmi3InstanceEnvironment, fmi3Status,
/// fmi3String category, fmi3String message);` — not variadic, unlike FMI 2.0's logger.
pub type fmi3LogMessageCallback =
    unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String);
pub type fmi3ClockUpdateCallback = unsafe extern "C" fn(fmi3InstanceEnvironment);
pub type fmi3IntermediateUpdateCallback = unsafe extern "C" fn(
    fmi3InstanceEnvironment,
    fmi3Float64,
    fmi3Boolean,
    fmi3Boolean,
    fmi3Boolean,
    fmi3Boolean,
    *mut fmi3Boolean,
    *mut fmi3Float64,
);
pub type fmi3LockPreemptionCallback = unsafe extern "C" fn();
pub type fmi3UnlockPreemptionCallback = unsafe extern "C" fn();

// ---- fmi3FunctionTypes.h: the function types ------------------------------------------------
// Every callback argument is nullable (`Option<fn>`, the layout of a nullable C pointer).

type I = fmi3Instance;
type S = fmi3Status;
type Vr = *const fmi3ValueReference;

// Common functions.
pub type fmi3GetVersionTYPE = unsafe extern "C" fn() -> *const c_char;
pub type fmi3SetDebugLoggingTYPE =
    unsafe extern "C" fn(I, fmi3Boolean, usize, *const fmi3String) -> S;
pub type fmi3InstantiateModelExchangeTYPE = unsafe extern "C" fn(
    fmi3String,
    fmi3String,
    fmi3String,
    fmi3Boolean,
    fmi3Boolean,
    fmi3InstanceEnvironment,
    Option<fmi3LogMessageCallback>,
) -> I;
pub type fmi3InstantiateCoSimulationTYPE = unsafe extern "C" fn(
    fmi3String,
    fmi3String,
    fmi3String,
    fmi3Boolean,
    fmi3Boolean,
    fmi3Boolean,
    fmi3Boolean,
    Vr,
    usize,
    fmi3InstanceEnvironment,
    Option<fmi3LogMessageCallback>,
    Option<fmi3IntermediateUpdateCallback>,
) -> I;
pub type fmi3InstantiateScheduledExecutionTYPE = unsafe extern "C" fn(
    fmi3String,
    fmi3String,
    fmi3String,
    fmi3Boolean,
    fmi3Boolean,
    fmi3InstanceEnvironment,
    Option<fmi3LogMessageCallback>,
    Option<fmi3ClockUpdateCallback>,
    Option<fmi3LockPreemptionCallback>,
    Option<fmi3UnlockPreemptionCallback>,
) -> I;
pub type fmi3FreeInstanceTYPE = unsafe extern "C" fn(I);
pub type fmi3EnterInitializationModeTYPE =
    unsafe extern "C" fn(I, fmi3Boolean, fmi3Float64, fmi3Float64, fmi3Boolean, fmi3Float64) -> S;
pub type fmi3ExitInitializationModeTYPE = unsafe extern "C" fn(I) -> S;
pub type fmi3EnterEventModeTYPE = unsafe extern "C" fn(I) -> S;
pub type fmi3TerminateTYPE = unsafe extern "C" fn(I) -> S;
pub type fmi3ResetTYPE = unsafe extern "C" fn(I) -> S;

// Getters and setters: `(instance, valueReferences[], nValueReferences, values[], nValues)`.
pub type fmi3GetFloat32TYPE = unsafe extern "C" fn(I, Vr, usize, *mut fmi3Float32, usize) -> S;
pub type fmi3GetFloat64TYPE = unsafe extern "C" fn(I, Vr, usize, *mut fmi3Float64, usize) -> S;
pub type fmi3GetInt8TYPE = unsafe extern "C" fn(I, Vr, usize, *mut fmi3Int8, usize) -> S;
pub type fmi3GetUInt8TYPE = unsafe extern "C" fn(I, Vr, usize, *mut fmi3UInt8, usize) -> S;
pub type fmi3GetInt16TYPE = unsafe extern "C" fn(I, Vr, usize, *mut fmi3Int16, usize) -> S;
pub type fmi3GetUInt16TYPE = unsafe extern "C" fn(I, Vr, usize, *mut fmi3UInt16, usize) -> S;
pub type fmi3GetInt32TYPE = unsafe extern "C" fn(I, Vr, usize, *mut fmi3Int32, usize) -> S;
pub type fmi3GetUInt32TYPE = unsafe extern "C" fn(I, Vr, usize, *mut fmi3UInt32, usize) -> S;
pub type fmi3GetInt64TYPE = unsafe extern "C" fn(I, Vr, usize, *mut fmi3Int64, usize) -> S;
pub type fmi3GetUInt64TYPE = unsafe extern "C" fn(I, Vr, usize, *mut fmi3UInt64, usize) -> S;
pub type fmi3GetBooleanTYPE = unsafe extern "C" fn(I, Vr, usize, *mut fmi3Boolean, usize) -> S;
pub type fmi3GetStringTYPE = unsafe extern "C" fn(I, Vr, usize, *mut fmi3String, usize) -> S;
pub type fmi3GetBinaryTYPE =
    unsafe extern "C" fn(I, Vr, usize, *mut usize, *mut fmi3Binary, usize) -> S;
pub type fmi3GetClockTYPE = unsafe extern "C" fn(I, Vr, usize, *mut fmi3Clock) -> S;
pub type fmi3SetFloat32TYPE = unsafe extern "C" fn(I, Vr, usize, *const fmi3Float32, usize) -> S;
pub type fmi3SetFloat64TYPE = unsafe extern "C" fn(I, Vr, usize, *const fmi3Float64, usize) -> S;
pub type fmi3SetInt8TYPE = unsafe extern "C" fn(I, Vr, usize, *const fmi3Int8, usize) -> S;
pub type fmi3SetUInt8TYPE = unsafe extern "C" fn(I, Vr, usize, *const fmi3UInt8, usize) -> S;
pub type fmi3SetInt16TYPE = unsafe extern "C" fn(I, Vr, usize, *const fmi3Int16, usize) -> S;
pub type fmi3SetUInt16TYPE = unsafe extern "C" fn(I, Vr, usize, *const fmi3UInt16, usize) -> S;
pub type fmi3SetInt32TYPE = unsafe extern "C" fn(I, Vr, usize, *const fmi3Int32, usize) -> S;
pub type fmi3SetUInt32TYPE = unsafe extern "C" fn(I, Vr, usize, *const fmi3UInt32, usize) -> S;
pub type fmi3SetInt64TYPE = unsafe extern "C" fn(I, Vr, usize, *const fmi3Int64, usize) -> S;
pub type fmi3SetUInt64TYPE = unsafe extern "C" fn(I, Vr, usize, *const fmi3UInt64, usize) -> S;
pub type fmi3SetBooleanTYPE = unsafe extern "C" fn(I, Vr, usize, *const fmi3Boolean, usize) -> S;
pub type fmi3SetStringTYPE = unsafe extern "C" fn(I, Vr, usize, *const fmi3String, usize) -> S;
pub type fmi3SetBinaryTYPE =
    unsafe extern "C" fn(I, Vr, usize, *const usize, *const fmi3Binary, usize) -> S;
pub type fmi3SetClockTYPE = unsafe extern "C" fn(I, Vr, usize, *const fmi3Clock) -> S;

// Variable dependencies.
pub type fmi3GetNumberOfVariableDependenciesTYPE =
    unsafe extern "C" fn(I, fmi3ValueReference, *mut usize) -> S;
pub type fmi3GetVariableDependenciesTYPE = unsafe extern "C" fn(
    I,
    fmi3ValueReference,
    *mut usize,
    *mut fmi3ValueReference,
    *mut usize,
    *mut fmi3DependencyKind,
    usize,
) -> S;

// FMU state.
pub type fmi3GetFMUStateTYPE = unsafe extern "C" fn(I, *mut fmi3FMUState) -> S;
pub type fmi3SetFMUStateTYPE = unsafe extern "C" fn(I, fmi3FMUState) -> S;
pub type fmi3FreeFMUStateTYPE = unsafe extern "C" fn(I, *mut fmi3FMUState) -> S;
pub type fmi3SerializedFMUStateSizeTYPE = unsafe extern "C" fn(I, fmi3FMUState, *mut usize) -> S;
pub type fmi3SerializeFMUStateTYPE =
    unsafe extern "C" fn(I, fmi3FMUState, *mut fmi3Byte, usize) -> S;
pub type fmi3DeserializeFMUStateTYPE =
    unsafe extern "C" fn(I, *const fmi3Byte, usize, *mut fmi3FMUState) -> S;

// Partial derivatives.
pub type fmi3GetDirectionalDerivativeTYPE = unsafe extern "C" fn(
    I,
    Vr,
    usize,
    Vr,
    usize,
    *const fmi3Float64,
    usize,
    *mut fmi3Float64,
    usize,
) -> S;
pub type fmi3GetAdjointDerivativeTYPE = fmi3GetDirectionalDerivativeTYPE;

// Configuration mode, clocks, discrete states.
pub type fmi3EnterConfigurationModeTYPE = unsafe extern "C" fn(I) -> S;
pub type fmi3ExitConfigurationModeTYPE = unsafe extern "C" fn(I) -> S;
pub type fmi3GetIntervalDecimalTYPE =
    unsafe extern "C" fn(I, Vr, usize, *mut fmi3Float64, *mut fmi3IntervalQualifier) -> S;
pub type fmi3GetIntervalFractionTYPE = unsafe extern "C" fn(
    I,
    Vr,
    usize,
    *mut fmi3UInt64,
    *mut fmi3UInt64,
    *mut fmi3IntervalQualifier,
) -> S;
pub type fmi3GetShiftDecimalTYPE = unsafe extern "C" fn(I, Vr, usize, *mut fmi3Float64) -> S;
pub type fmi3GetShiftFractionTYPE =
    unsafe extern "C" fn(I, Vr, usize, *mut fmi3UInt64, *mut fmi3UInt64) -> S;
pub type fmi3SetIntervalDecimalTYPE = unsafe extern "C" fn(I, Vr, usize, *const fmi3Float64) -> S;
pub type fmi3SetIntervalFractionTYPE =
    unsafe extern "C" fn(I, Vr, usize, *const fmi3UInt64, *const fmi3UInt64) -> S;
pub type fmi3SetShiftDecimalTYPE = unsafe extern "C" fn(I, Vr, usize, *const fmi3Float64) -> S;
pub type fmi3SetShiftFractionTYPE =
    unsafe extern "C" fn(I, Vr, usize, *const fmi3UInt64, *const fmi3UInt64) -> S;
pub type fmi3EvaluateDiscreteStatesTYPE = unsafe extern "C" fn(I) -> S;
pub type fmi3UpdateDiscreteStatesTYPE = unsafe extern "C" fn(
    I,
    *mut fmi3Boolean,
    *mut fmi3Boolean,
    *mut fmi3Boolean,
    *mut fmi3Boolean,
    *mut fmi3Boolean,
    *mut fmi3Float64,
) -> S;

// Model Exchange.
pub type fmi3EnterContinuousTimeModeTYPE = unsafe extern "C" fn(I) -> S;
pub type fmi3CompletedIntegratorStepTYPE =
    unsafe extern "C" fn(I, fmi3Boolean, *mut fmi3Boolean, *mut fmi3Boolean) -> S;
pub type fmi3SetTimeTYPE = unsafe extern "C" fn(I, fmi3Float64) -> S;
pub type fmi3SetContinuousStatesTYPE = unsafe extern "C" fn(I, *const fmi3Float64, usize) -> S;
pub type fmi3GetContinuousStateDerivativesTYPE =
    unsafe extern "C" fn(I, *mut fmi3Float64, usize) -> S;
pub type fmi3GetEventIndicatorsTYPE = unsafe extern "C" fn(I, *mut fmi3Float64, usize) -> S;
pub type fmi3GetContinuousStatesTYPE = unsafe extern "C" fn(I, *mut fmi3Float64, usize) -> S;
pub type fmi3GetNominalsOfContinuousStatesTYPE =
    unsafe extern "C" fn(I, *mut fmi3Float64, usize) -> S;
pub type fmi3GetNumberOfEventIndicatorsTYPE = unsafe extern "C" fn(I, *mut usize) -> S;
pub type fmi3GetNumberOfContinuousStatesTYPE = unsafe extern "C" fn(I, *mut usize) -> S;

// Co-Simulation.
pub type fmi3EnterStepModeTYPE = unsafe extern "C" fn(I) -> S;
pub type fmi3GetOutputDerivativesTYPE =
    unsafe extern "C" fn(I, Vr, usize, *const fmi3Int32, *mut fmi3Float64, usize) -> S;
pub type fmi3DoStepTYPE = unsafe extern "C" fn(
    I,
    fmi3Float64,
    fmi3Float64,
    fmi3Boolean,
    *mut fmi3Boolean,
    *mut fmi3Boolean,
    *mut fmi3Boolean,
    *mut fmi3Float64,
) -> S;

// Scheduled Execution.
pub type fmi3ActivateModelPartitionTYPE =
    unsafe extern "C" fn(I, fmi3ValueReference, fmi3Float64) -> S;

const _: () = {
    assert!(size_of::<fmi3Boolean>() == 1 && align_of::<fmi3Boolean>() == 1);
    assert!(size_of::<fmi3Status>() == size_of::<std::ffi::c_int>());
    assert!(size_of::<Option<fmi3LogMessageCallback>>() == size_of::<*const c_void>());
};
