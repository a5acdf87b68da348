//! The FMI 3.0 C ABI as an importer sees it: the types of `fmi3PlatformTypes.h` and
//! `fmi3FunctionTypes.h`, and the functions of `fmi3Functions.h` declared `extern "C"`,
//! resolved (as in [`crate::abi2`]) to the FMU's `#[no_mangle]` exports linked through its
//! rlib. `fmi3Boolean` and `fmi3Clock` are C `bool`, which Rust's `bool` is.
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
pub use trilayer_fmu::abi::fmi3::*;

type I = fmi3Instance;
type S = fmi3Status;
type Vr = *const fmi3ValueReference;

// ---- fmi3Functions.h ---------------------------------------------------------------------

// Linked from the FMU's rlib (the `use trilayer_fmu as _` in lib.rs keeps it on the
// link line).
extern "C" {
    pub fn fmi3GetVersion() -> *const c_char;
    pub fn fmi3SetDebugLogging(_: I, _: fmi3Boolean, _: usize, _: *const fmi3String) -> S;
    pub fn fmi3InstantiateModelExchange(
        _: fmi3String,
        _: fmi3String,
        _: fmi3String,
        _: fmi3Boolean,
        _: fmi3Boolean,
        _: fmi3InstanceEnvironment,
        _: Option<fmi3LogMessageCallback>,
    ) -> I;
    pub fn fmi3InstantiateCoSimulation(
        _: fmi3String,
        _: fmi3String,
        _: fmi3String,
        _: fmi3Boolean,
        _: fmi3Boolean,
        _: fmi3Boolean,
        _: fmi3Boolean,
        _: Vr,
        _: usize,
        _: fmi3InstanceEnvironment,
        _: Option<fmi3LogMessageCallback>,
        _: Option<fmi3IntermediateUpdateCallback>,
    ) -> I;
    pub fn fmi3InstantiateScheduledExecution(
        _: fmi3String,
        _: fmi3String,
        _: fmi3String,
        _: fmi3Boolean,
        _: fmi3Boolean,
        _: fmi3InstanceEnvironment,
        _: Option<fmi3LogMessageCallback>,
        _: Option<fmi3ClockUpdateCallback>,
        _: Option<fmi3LockPreemptionCallback>,
        _: Option<fmi3UnlockPreemptionCallback>,
    ) -> I;
    pub fn fmi3FreeInstance(_: I);
    pub fn fmi3EnterInitializationMode(
        _: I,
        _: fmi3Boolean,
        _: fmi3Float64,
        _: fmi3Float64,
        _: fmi3Boolean,
        _: fmi3Float64,
    ) -> S;
    pub fn fmi3ExitInitializationMode(_: I) -> S;
    pub fn fmi3EnterEventMode(_: I) -> S;
    pub fn fmi3Terminate(_: I) -> S;
    pub fn fmi3Reset(_: I) -> S;
    pub fn fmi3GetFloat32(_: I, _: Vr, _: usize, _: *mut fmi3Float32, _: usize) -> S;
    pub fn fmi3GetFloat64(_: I, _: Vr, _: usize, _: *mut fmi3Float64, _: usize) -> S;
    pub fn fmi3GetInt8(_: I, _: Vr, _: usize, _: *mut fmi3Int8, _: usize) -> S;
    pub fn fmi3GetUInt8(_: I, _: Vr, _: usize, _: *mut fmi3UInt8, _: usize) -> S;
    pub fn fmi3GetInt16(_: I, _: Vr, _: usize, _: *mut fmi3Int16, _: usize) -> S;
    pub fn fmi3GetUInt16(_: I, _: Vr, _: usize, _: *mut fmi3UInt16, _: usize) -> S;
    pub fn fmi3GetInt32(_: I, _: Vr, _: usize, _: *mut fmi3Int32, _: usize) -> S;
    pub fn fmi3GetUInt32(_: I, _: Vr, _: usize, _: *mut fmi3UInt32, _: usize) -> S;
    pub fn fmi3GetInt64(_: I, _: Vr, _: usize, _: *mut fmi3Int64, _: usize) -> S;
    pub fn fmi3GetUInt64(_: I, _: Vr, _: usize, _: *mut fmi3UInt64, _: usize) -> S;
    pub fn fmi3GetBoolean(_: I, _: Vr, _: usize, _: *mut fmi3Boolean, _: usize) -> S;
    pub fn fmi3GetString(_: I, _: Vr, _: usize, _: *mut fmi3String, _: usize) -> S;
    pub fn fmi3GetBinary(_: I, _: Vr, _: usize, _: *mut usize, _: *mut fmi3Binary, _: usize) -> S;
    pub fn fmi3GetClock(_: I, _: Vr, _: usize, _: *mut fmi3Clock) -> S;
    pub fn fmi3SetFloat32(_: I, _: Vr, _: usize, _: *const fmi3Float32, _: usize) -> S;
    pub fn fmi3SetFloat64(_: I, _: Vr, _: usize, _: *const fmi3Float64, _: usize) -> S;
    pub fn fmi3SetInt8(_: I, _: Vr, _: usize, _: *const fmi3Int8, _: usize) -> S;
    pub fn fmi3SetUInt8(_: I, _: Vr, _: usize, _: *const fmi3UInt8, _: usize) -> S;
    pub fn fmi3SetInt16(_: I, _: Vr, _: usize, _: *const fmi3Int16, _: usize) -> S;
    pub fn fmi3SetUInt16(_: I, _: Vr, _: usize, _: *const fmi3UInt16, _: usize) -> S;
    pub fn fmi3SetInt32(_: I, _: Vr, _: usize, _: *const fmi3Int32, _: usize) -> S;
    pub fn fmi3SetUInt32(_: I, _: Vr, _: usize, _: *const fmi3UInt32, _: usize) -> S;
    pub fn fmi3SetInt64(_: I, _: Vr, _: usize, _: *const fmi3Int64, _: usize) -> S;
    pub fn fmi3SetUInt64(_: I, _: Vr, _: usize, _: *const fmi3UInt64, _: usize) -> S;
    pub fn fmi3SetBoolean(_: I, _: Vr, _: usize, _: *const fmi3Boolean, _: usize) -> S;
    pub fn fmi3SetString(_: I, _: Vr, _: usize, _: *const fmi3String, _: usize) -> S;
    pub fn fmi3SetBinary(
        _: I,
        _: Vr,
        _: usize,
        _: *const usize,
        _: *const fmi3Binary,
        _: usize,
    ) -> S;
    pub fn fmi3SetClock(_: I, _: Vr, _: usize, _: *const fmi3Clock) -> S;
    pub fn fmi3GetNumberOfVariableDependencies(_: I, _: fmi3ValueReference, _: *mut usize) -> S;
    pub fn fmi3GetVariableDependencies(
        _: I,
        _: fmi3ValueReference,
        _: *mut usize,
        _: *mut fmi3ValueReference,
        _: *mut usize,
        _: *mut fmi3DependencyKind,
        _: usize,
    ) -> S;
    pub fn fmi3GetFMUState(_: I, _: *mut fmi3FMUState) -> S;
    pub fn fmi3SetFMUState(_: I, _: fmi3FMUState) -> S;
    pub fn fmi3FreeFMUState(_: I, _: *mut fmi3FMUState) -> S;
    pub fn fmi3SerializedFMUStateSize(_: I, _: fmi3FMUState, _: *mut usize) -> S;
    pub fn fmi3SerializeFMUState(_: I, _: fmi3FMUState, _: *mut fmi3Byte, _: usize) -> S;
    pub fn fmi3DeserializeFMUState(_: I, _: *const fmi3Byte, _: usize, _: *mut fmi3FMUState) -> S;
    pub fn fmi3GetDirectionalDerivative(
        _: I,
        _: Vr,
        _: usize,
        _: Vr,
        _: usize,
        _: *const fmi3Float64,
        _: usize,
        _: *mut fmi3Float64,
        _: usize,
    ) -> S;
    pub fn fmi3GetAdjointDerivative(
        _: I,
        _: Vr,
        _: usize,
        _: Vr,
        _: usize,
        _: *const fmi3Float64,
        _: usize,
        _: *mut fmi3Float64,
        _: usize,
    ) -> S;
    pub fn fmi3EnterConfigurationMode(_: I) -> S;
    pub fn fmi3ExitConfigurationMode(_: I) -> S;
    pub fn fmi3GetIntervalDecimal(
        _: I,
        _: Vr,
        _: usize,
        _: *mut fmi3Float64,
        _: *mut fmi3IntervalQualifier,
    ) -> S;
    pub fn fmi3GetIntervalFraction(
        _: I,
        _: Vr,
        _: usize,
        _: *mut fmi3UInt64,
        _: *mut fmi3UInt64,
        _: *mut fmi3IntervalQualifier,
    ) -> S;
    pub fn fmi3GetShiftDecimal(_: I, _: Vr, _: usize, _: *mut fmi3Float64) -> S;
    pub fn fmi3GetShiftFraction(_: I, _: Vr, _: usize, _: *mut fmi3UInt64, _: *mut fmi3UInt64)
        -> S;
    pub fn fmi3SetIntervalDecimal(_: I, _: Vr, _: usize, _: *const fmi3Float64) -> S;
    pub fn fmi3SetIntervalFraction(
        _: I,
        _: Vr,
        _: usize,
        _: *const fmi3UInt64,
        _: *const fmi3UInt64,
    ) -> S;
    pub fn fmi3SetShiftDecimal(_: I, _: Vr, _: usize, _: *const fmi3Float64) -> S;
    pub fn fmi3SetShiftFraction(
        _: I,
        _: Vr,
        _: usize,
        _: *const fmi3UInt64,
        _: *const fmi3UInt64,
    ) -> S;
    pub fn fmi3EvaluateDiscreteStates(_: I) -> S;
    pub fn fmi3UpdateDiscreteStates(
        _: I,
        _: *mut fmi3Boolean,
        _: *mut fmi3Boolean,
        _: *mut fmi3Boolean,
        _: *mut fmi3Boolean,
        _: *mut fmi3Boolean,
        _: *mut fmi3Float64,
    ) -> S;
    pub fn fmi3EnterContinuousTimeMode(_: I) -> S;
    pub fn fmi3CompletedIntegratorStep(
        _: I,
        _: fmi3Boolean,
        _: *mut fmi3Boolean,
        _: *mut fmi3Boolean,
    ) -> S;
    pub fn fmi3SetTime(_: I, _: fmi3Float64) -> S;
    pub fn fmi3SetContinuousStates(_: I, _: *const fmi3Float64, _: usize) -> S;
    pub fn fmi3GetContinuousStateDerivatives(_: I, _: *mut fmi3Float64, _: usize) -> S;
    pub fn fmi3GetEventIndicators(_: I, _: *mut fmi3Float64, _: usize) -> S;
    pub fn fmi3GetContinuousStates(_: I, _: *mut fmi3Float64, _: usize) -> S;
    pub fn fmi3GetNominalsOfContinuousStates(_: I, _: *mut fmi3Float64, _: usize) -> S;
    pub fn fmi3GetNumberOfEventIndicators(_: I, _: *mut usize) -> S;
    pub fn fmi3GetNumberOfContinuousStates(_: I, _: *mut usize) -> S;
    pub fn fmi3EnterStepMode(_: I) -> S;
    pub fn fmi3GetOutputDerivatives(
        _: I,
        _: Vr,
        _: usize,
        _: *const fmi3Int32,
        _: *mut fmi3Float64,
        _: usize,
    ) -> S;
    pub fn fmi3DoStep(
        _: I,
        _: fmi3Float64,
        _: fmi3Float64,
        _: fmi3Boolean,
        _: *mut fmi3Boolean,
        _: *mut fmi3Boolean,
        _: *mut fmi3Boolean,
        _: *mut fmi3Float64,
    ) -> S;
    pub fn fmi3ActivateModelPartition(_: I, _: fmi3ValueReference, _: fmi3Float64) -> S;
}

// Each declaration has the type of its `fmi3XxxTYPE`: a mismatch does not compile.
const _: () = {
    let _: fmi3GetVersionTYPE = fmi3GetVersion;
    let _: fmi3SetDebugLoggingTYPE = fmi3SetDebugLogging;
    let _: fmi3InstantiateModelExchangeTYPE = fmi3InstantiateModelExchange;
    let _: fmi3InstantiateCoSimulationTYPE = fmi3InstantiateCoSimulation;
    let _: fmi3InstantiateScheduledExecutionTYPE = fmi3InstantiateScheduledExecution;
    let _: fmi3FreeInstanceTYPE = fmi3FreeInstance;
    let _: fmi3EnterInitializationModeTYPE = fmi3EnterInitializationMode;
    let _: fmi3ExitInitializationModeTYPE = fmi3ExitInitializationMode;
    let _: fmi3EnterEventModeTYPE = fmi3EnterEventMode;
    let _: fmi3TerminateTYPE = fmi3Terminate;
    let _: fmi3ResetTYPE = fmi3Reset;
    let _: fmi3GetFloat32TYPE = fmi3GetFloat32;
    let _: fmi3GetFloat64TYPE = fmi3GetFloat64;
    let _: fmi3GetInt8TYPE = fmi3GetInt8;
    let _: fmi3GetUInt8TYPE = fmi3GetUInt8;
    let _: fmi3GetInt16TYPE = fmi3GetInt16;
    let _: fmi3GetUInt16TYPE = fmi3GetUInt16;
    let _: fmi3GetInt32TYPE = fmi3GetInt32;
    let _: fmi3GetUInt32TYPE = fmi3GetUInt32;
    let _: fmi3GetInt64TYPE = fmi3GetInt64;
    let _: fmi3GetUInt64TYPE = fmi3GetUInt64;
    let _: fmi3GetBooleanTYPE = fmi3GetBoolean;
    let _: fmi3GetStringTYPE = fmi3GetString;
    let _: fmi3GetBinaryTYPE = fmi3GetBinary;
    let _: fmi3GetClockTYPE = fmi3GetClock;
    let _: fmi3SetFloat32TYPE = fmi3SetFloat32;
    let _: fmi3SetFloat64TYPE = fmi3SetFloat64;
    let _: fmi3SetInt8TYPE = fmi3SetInt8;
    let _: fmi3SetUInt8TYPE = fmi3SetUInt8;
    let _: fmi3SetInt16TYPE = fmi3SetInt16;
    let _: fmi3SetUInt16TYPE = fmi3SetUInt16;
    let _: fmi3SetInt32TYPE = fmi3SetInt32;
    let _: fmi3SetUInt32TYPE = fmi3SetUInt32;
    let _: fmi3SetInt64TYPE = fmi3SetInt64;
    let _: fmi3SetUInt64TYPE = fmi3SetUInt64;
    let _: fmi3SetBooleanTYPE = fmi3SetBoolean;
    let _: fmi3SetStringTYPE = fmi3SetString;
    let _: fmi3SetBinaryTYPE = fmi3SetBinary;
    let _: fmi3SetClockTYPE = fmi3SetClock;
    let _: fmi3GetNumberOfVariableDependenciesTYPE = fmi3GetNumberOfVariableDependencies;
    let _: fmi3GetVariableDependenciesTYPE = fmi3GetVariableDependencies;
    let _: fmi3GetFMUStateTYPE = fmi3GetFMUState;
    let _: fmi3SetFMUStateTYPE = fmi3SetFMUState;
    let _: fmi3FreeFMUStateTYPE = fmi3FreeFMUState;
    let _: fmi3SerializedFMUStateSizeTYPE = fmi3SerializedFMUStateSize;
    let _: fmi3SerializeFMUStateTYPE = fmi3SerializeFMUState;
    let _: fmi3DeserializeFMUStateTYPE = fmi3DeserializeFMUState;
    let _: fmi3GetDirectionalDerivativeTYPE = fmi3GetDirectionalDerivative;
    let _: fmi3GetAdjointDerivativeTYPE = fmi3GetAdjointDerivative;
    let _: fmi3EnterConfigurationModeTYPE = fmi3EnterConfigurationMode;
    let _: fmi3ExitConfigurationModeTYPE = fmi3ExitConfigurationMode;
    let _: fmi3GetIntervalDecimalTYPE = fmi3GetIntervalDecimal;
    let _: fmi3GetIntervalFractionTYPE = fmi3GetIntervalFraction;
    let _: fmi3GetShiftDecimalTYPE = fmi3GetShiftDecimal;
    let _: fmi3GetShiftFractionTYPE = fmi3GetShiftFraction;
    let _: fmi3SetIntervalDecimalTYPE = fmi3SetIntervalDecimal;
    let _: fmi3SetIntervalFractionTYPE = fmi3SetIntervalFraction;
    let _: fmi3SetShiftDecimalTYPE = fmi3SetShiftDecimal;
    let _: fmi3SetShiftFractionTYPE = fmi3SetShiftFraction;
    let _: fmi3EvaluateDiscreteStatesTYPE = fmi3EvaluateDiscreteStates;
    let _: fmi3UpdateDiscreteStatesTYPE = fmi3UpdateDiscreteStates;
    let _: fmi3EnterContinuousTimeModeTYPE = fmi3EnterContinuousTimeMode;
    let _: fmi3CompletedIntegratorStepTYPE = fmi3CompletedIntegratorStep;
    let _: fmi3SetTimeTYPE = fmi3SetTime;
    let _: fmi3SetContinuousStatesTYPE = fmi3SetContinuousStates;
    let _: fmi3GetContinuousStateDerivativesTYPE = fmi3GetContinuousStateDerivatives;
    let _: fmi3GetEventIndicatorsTYPE = fmi3GetEventIndicators;
    let _: fmi3GetContinuousStatesTYPE = fmi3GetContinuousStates;
    let _: fmi3GetNominalsOfContinuousStatesTYPE = fmi3GetNominalsOfContinuousStates;
    let _: fmi3GetNumberOfEventIndicatorsTYPE = fmi3GetNumberOfEventIndicators;
    let _: fmi3GetNumberOfContinuousStatesTYPE = fmi3GetNumberOfContinuousStates;
    let _: fmi3EnterStepModeTYPE = fmi3EnterStepMode;
    let _: fmi3GetOutputDerivativesTYPE = fmi3GetOutputDerivatives;
    let _: fmi3DoStepTYPE = fmi3DoStep;
    let _: fmi3ActivateModelPartitionTYPE = fmi3ActivateModelPartition;
};
