//! The FMI 3.0 functions that do not apply to this FMU: Scheduled Execution, clocks,
//! Configuration Mode, discrete states, variable dependencies and output derivatives
//! (Model Exchange and the partial derivatives are in `model_exchange.rs`). Each one logs why it does not apply and returns fmi3Error (the
//! two other instantiate functions: NULL), so by the FMI 3.0 rule the instance is then
//! Terminated. None of their array arguments is read. The derivative functions are refused
//! by the capabilities the modelDescription declares (`src/fmi/capabilities.rs`). At the
//! bottom: every export against its type of fmi3FunctionTypes.h, checked at compile time.
//!
//! Safety contract: as in `exports.rs`.
#![allow(non_snake_case)]

use std::ptr::null_mut;

use crate::fmi::capabilities::{refuse, Capability};
use crate::fmi::logging::{Category, Log};
use crate::fmi::status::Status;

use super::boundary::guarded;
use super::exports::*;
use super::logger::Logger;
use super::model_exchange::*;
use super::state_machine::Call;
use super::types::*;
use super::Fmi3;

/// Log why an instantiate function other than Co-Simulation returns NULL.
fn refuse_instantiate(
    function: &str,
    why: &str,
    loggingOn: bool,
    env: fmi3InstanceEnvironment,
    logMessage: Option<fmi3LogMessageCallback>,
) -> fmi3Instance {
    let _ = std::panic::catch_unwind(|| {
        Logger::new(logMessage, env, loggingOn).log(
            Status::Error,
            Category::StatusError,
            &format!("{function}: {why}"),
        )
    });
    null_mut()
}

/// Scheduled Execution is not supported: logs why and returns NULL.
///
/// # Safety
/// Strings are NULL or NUL-terminated; a non-NULL `logMessage` is callable.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: Option<fmi3LogMessageCallback>,
    _clockUpdate: Option<fmi3ClockUpdateCallback>,
    _lockPreemption: Option<fmi3LockPreemptionCallback>,
    _unlockPreemption: Option<fmi3UnlockPreemptionCallback>,
) -> fmi3Instance {
    refuse_instantiate(
        "fmi3InstantiateScheduledExecution",
        "Scheduled Execution is not supported: this FMU is Co-Simulation only",
        loggingOn,
        instanceEnvironment,
        logMessage,
    )
}

/// Exports that do not apply to this FMU. Each one, for an instance in a state where the
/// function may be called, logs "not provided: <why>" and returns fmi3Error (so the instance
/// is Terminated); no argument but the instance is read. The call's `Call` variant has the
/// function's name without the `fmi3` prefix.
macro_rules! not_provided {
    ($($why:literal: $($name:ident($($arg:ident: $ty:ty),* $(,)?) => $call:ident;)+)+) => {$($(
        #[doc = concat!("Not provided: ", $why, ".")]
        ///
        /// # Safety
        /// Common contract; no other argument is read.
        #[no_mangle]
        pub unsafe extern "C" fn $name(instance: fmi3Instance $(, $arg: $ty)*) -> fmi3Status {
            // SAFETY: common contract; no other argument is read.
            unsafe { guarded(instance, Call::$call, |i| i.not_provided($why)) }
        }
    )+)+};
}

not_provided! {
    "this FMU has no clocks":
        fmi3GetClock(
            _valueReferences: *const fmi3ValueReference,
            _nValueReferences: usize,
            _values: *mut fmi3Clock,
        ) => GetClock;
        fmi3SetClock(
            _valueReferences: *const fmi3ValueReference,
            _nValueReferences: usize,
            _values: *const fmi3Clock,
        ) => SetClock;
        fmi3GetIntervalDecimal(
            _valueReferences: *const fmi3ValueReference,
            _nValueReferences: usize,
            _intervals: *mut fmi3Float64,
            _qualifiers: *mut fmi3IntervalQualifier,
        ) => GetIntervalDecimal;
        fmi3GetIntervalFraction(
            _valueReferences: *const fmi3ValueReference,
            _nValueReferences: usize,
            _counters: *mut fmi3UInt64,
            _resolutions: *mut fmi3UInt64,
            _qualifiers: *mut fmi3IntervalQualifier,
        ) => GetIntervalFraction;
        fmi3GetShiftDecimal(
            _valueReferences: *const fmi3ValueReference,
            _nValueReferences: usize,
            _shifts: *mut fmi3Float64,
        ) => GetShiftDecimal;
        fmi3GetShiftFraction(
            _valueReferences: *const fmi3ValueReference,
            _nValueReferences: usize,
            _counters: *mut fmi3UInt64,
            _resolutions: *mut fmi3UInt64,
        ) => GetShiftFraction;
        fmi3SetIntervalDecimal(
            _valueReferences: *const fmi3ValueReference,
            _nValueReferences: usize,
            _intervals: *const fmi3Float64,
        ) => SetIntervalDecimal;
        fmi3SetIntervalFraction(
            _valueReferences: *const fmi3ValueReference,
            _nValueReferences: usize,
            _counters: *const fmi3UInt64,
            _resolutions: *const fmi3UInt64,
        ) => SetIntervalFraction;
        fmi3SetShiftDecimal(
            _valueReferences: *const fmi3ValueReference,
            _nValueReferences: usize,
            _shifts: *const fmi3Float64,
        ) => SetShiftDecimal;
        fmi3SetShiftFraction(
            _valueReferences: *const fmi3ValueReference,
            _nValueReferences: usize,
            _counters: *const fmi3UInt64,
            _resolutions: *const fmi3UInt64,
        ) => SetShiftFraction;
    "the dependencies are in the modelDescription's <ModelStructure> only (providesPerElementDependencies is not declared)":
        fmi3GetNumberOfVariableDependencies(
            _valueReference: fmi3ValueReference,
            _nDependencies: *mut usize,
        ) => GetNumberOfVariableDependencies;
        fmi3GetVariableDependencies(
            _dependent: fmi3ValueReference,
            _elementIndicesOfDependent: *mut usize,
            _independents: *mut fmi3ValueReference,
            _elementIndicesOfIndependents: *mut usize,
            _dependencyKinds: *mut fmi3DependencyKind,
            _nDependencies: usize,
        ) => GetVariableDependencies;
    "this FMU has no structural parameters, so no Configuration Mode":
        fmi3EnterConfigurationMode() => EnterConfigurationMode;
        fmi3ExitConfigurationMode() => ExitConfigurationMode;
    "this FMU has no discrete states (providesEvaluateDiscreteStates is not declared)":
        fmi3EvaluateDiscreteStates() => EvaluateDiscreteStates;
    "this FMU has no Event Mode (eventModeUsed is refused at instantiation); after fmi3ExitInitializationMode the FMU is in Step Mode already":
        fmi3EnterStepMode() => EnterStepMode;
    "Scheduled Execution is not supported: this FMU is Co-Simulation only":
        fmi3ActivateModelPartition(
            _clockReference: fmi3ValueReference,
            _activationTime: fmi3Float64,
        ) => ActivateModelPartition;
}

/// Not provided: the modelDescription's `maxOutputDerivativeOrder` is 0 (the default).
///
/// # Safety
/// Common contract; no other argument is read.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetOutputDerivatives(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _orders: *const fmi3Int32,
    _values: *mut fmi3Float64,
    _nValues: usize,
) -> fmi3Status {
    // SAFETY: common contract; no other argument is read.
    unsafe {
        guarded(instance, Call::GetOutputDerivatives, |_| {
            refuse::<Fmi3>(Capability::OutputDerivatives)
        })
    }
}

// ---- every export against its type of fmi3FunctionTypes.h ------------------------------------

const _: fmi3GetVersionTYPE = fmi3GetVersion;
const _: fmi3SetDebugLoggingTYPE = fmi3SetDebugLogging;
const _: fmi3InstantiateModelExchangeTYPE = fmi3InstantiateModelExchange;
const _: fmi3InstantiateCoSimulationTYPE = fmi3InstantiateCoSimulation;
const _: fmi3InstantiateScheduledExecutionTYPE = fmi3InstantiateScheduledExecution;
const _: fmi3FreeInstanceTYPE = fmi3FreeInstance;
const _: fmi3EnterInitializationModeTYPE = fmi3EnterInitializationMode;
const _: fmi3ExitInitializationModeTYPE = fmi3ExitInitializationMode;
const _: fmi3EnterEventModeTYPE = fmi3EnterEventMode;
const _: fmi3TerminateTYPE = fmi3Terminate;
const _: fmi3ResetTYPE = fmi3Reset;
const _: fmi3GetFloat32TYPE = fmi3GetFloat32;
const _: fmi3GetFloat64TYPE = fmi3GetFloat64;
const _: fmi3GetInt8TYPE = fmi3GetInt8;
const _: fmi3GetUInt8TYPE = fmi3GetUInt8;
const _: fmi3GetInt16TYPE = fmi3GetInt16;
const _: fmi3GetUInt16TYPE = fmi3GetUInt16;
const _: fmi3GetInt32TYPE = fmi3GetInt32;
const _: fmi3GetUInt32TYPE = fmi3GetUInt32;
const _: fmi3GetInt64TYPE = fmi3GetInt64;
const _: fmi3GetUInt64TYPE = fmi3GetUInt64;
const _: fmi3GetBooleanTYPE = fmi3GetBoolean;
const _: fmi3GetStringTYPE = fmi3GetString;
const _: fmi3GetBinaryTYPE = fmi3GetBinary;
const _: fmi3GetClockTYPE = fmi3GetClock;
const _: fmi3SetFloat32TYPE = fmi3SetFloat32;
const _: fmi3SetFloat64TYPE = fmi3SetFloat64;
const _: fmi3SetInt8TYPE = fmi3SetInt8;
const _: fmi3SetUInt8TYPE = fmi3SetUInt8;
const _: fmi3SetInt16TYPE = fmi3SetInt16;
const _: fmi3SetUInt16TYPE = fmi3SetUInt16;
const _: fmi3SetInt32TYPE = fmi3SetInt32;
const _: fmi3SetUInt32TYPE = fmi3SetUInt32;
const _: fmi3SetInt64TYPE = fmi3SetInt64;
const _: fmi3SetUInt64TYPE = fmi3SetUInt64;
const _: fmi3SetBooleanTYPE = fmi3SetBoolean;
const _: fmi3SetStringTYPE = fmi3SetString;
const _: fmi3SetBinaryTYPE = fmi3SetBinary;
const _: fmi3SetClockTYPE = fmi3SetClock;
const _: fmi3GetNumberOfVariableDependenciesTYPE = fmi3GetNumberOfVariableDependencies;
const _: fmi3GetVariableDependenciesTYPE = fmi3GetVariableDependencies;
const _: fmi3GetFMUStateTYPE = fmi3GetFMUState;
const _: fmi3SetFMUStateTYPE = fmi3SetFMUState;
const _: fmi3FreeFMUStateTYPE = fmi3FreeFMUState;
const _: fmi3SerializedFMUStateSizeTYPE = fmi3SerializedFMUStateSize;
const _: fmi3SerializeFMUStateTYPE = fmi3SerializeFMUState;
const _: fmi3DeserializeFMUStateTYPE = fmi3DeserializeFMUState;
const _: fmi3GetDirectionalDerivativeTYPE = fmi3GetDirectionalDerivative;
const _: fmi3GetAdjointDerivativeTYPE = fmi3GetAdjointDerivative;
const _: fmi3EnterConfigurationModeTYPE = fmi3EnterConfigurationMode;
const _: fmi3ExitConfigurationModeTYPE = fmi3ExitConfigurationMode;
const _: fmi3GetIntervalDecimalTYPE = fmi3GetIntervalDecimal;
const _: fmi3GetIntervalFractionTYPE = fmi3GetIntervalFraction;
const _: fmi3GetShiftDecimalTYPE = fmi3GetShiftDecimal;
const _: fmi3GetShiftFractionTYPE = fmi3GetShiftFraction;
const _: fmi3SetIntervalDecimalTYPE = fmi3SetIntervalDecimal;
const _: fmi3SetIntervalFractionTYPE = fmi3SetIntervalFraction;
const _: fmi3SetShiftDecimalTYPE = fmi3SetShiftDecimal;
const _: fmi3SetShiftFractionTYPE = fmi3SetShiftFraction;
const _: fmi3EvaluateDiscreteStatesTYPE = fmi3EvaluateDiscreteStates;
const _: fmi3UpdateDiscreteStatesTYPE = fmi3UpdateDiscreteStates;
const _: fmi3EnterContinuousTimeModeTYPE = fmi3EnterContinuousTimeMode;
const _: fmi3CompletedIntegratorStepTYPE = fmi3CompletedIntegratorStep;
const _: fmi3SetTimeTYPE = fmi3SetTime;
const _: fmi3SetContinuousStatesTYPE = fmi3SetContinuousStates;
const _: fmi3GetContinuousStateDerivativesTYPE = fmi3GetContinuousStateDerivatives;
const _: fmi3GetEventIndicatorsTYPE = fmi3GetEventIndicators;
const _: fmi3GetContinuousStatesTYPE = fmi3GetContinuousStates;
const _: fmi3GetNominalsOfContinuousStatesTYPE = fmi3GetNominalsOfContinuousStates;
const _: fmi3GetNumberOfEventIndicatorsTYPE = fmi3GetNumberOfEventIndicators;
const _: fmi3GetNumberOfContinuousStatesTYPE = fmi3GetNumberOfContinuousStates;
const _: fmi3EnterStepModeTYPE = fmi3EnterStepMode;
const _: fmi3GetOutputDerivativesTYPE = fmi3GetOutputDerivatives;
const _: fmi3DoStepTYPE = fmi3DoStep;
const _: fmi3ActivateModelPartitionTYPE = fmi3ActivateModelPartition;
