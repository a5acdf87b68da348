//! The FMI 3.0 functions this Co-Simulation FMU provides: life cycle, get/set, FMU state
//! and fmi3DoStep. Each body converts the C arguments with the neutral helpers
//! (`src/fmi/args.rs`) and hands off to safe code (the neutral instance, get/set rules and
//! FMU-state envelope; `instance.rs`, `dispatch.rs`) inside the guard of `boundary.rs`. The
//! functions that do not apply to this FMU are in `exports_other.rs`; every export is
//! checked against its `fmi3XxxTYPE` at compile time (`exports_other.rs`, bottom).
//!
//! Common safety contract of every function taking `instance: fmi3Instance`: it is NULL or
//! a value returned by fmi3InstantiateCoSimulation of this library and not yet freed, and
//! is not used by two threads at once; arrays point to as many elements as their length
//! argument says (or are NULL with length 0); strings are NULL or NUL-terminated. NULL
//! where a value is needed is refused with fmi3Error and a log line.
#![allow(non_snake_case)]

use std::ffi::c_char;
use std::ptr::null_mut;

use crate::fmi::args::{category_names, out_ref, slice, slice_mut, text};
use crate::fmi::guard::{free_instance, guarded_instantiate, into_handle};
use crate::fmi::logging::{Category, Log};
use crate::fmi::status::Status;

use super::boundary::guarded;
use super::dispatch::{check_n_values, no_variables_of};
use super::instance::{Instance, Instantiation};
use super::logger::Logger;
use super::state_machine::{Call, MachineState};
use super::types::*;
use super::Fmi3;

// ---- no instance ---------------------------------------------------------------------------

/// Returns "3.0".
///
/// # Safety
/// Always safe to call; the returned string is static.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetVersion() -> *const c_char {
    fmi3Version.as_ptr()
}

/// Creates a Co-Simulation instance, or returns NULL after logging why (NULL or empty
/// instanceName, wrong instantiationToken, eventModeUsed, intermediate variables).
/// `resourcePath` may be NULL (the FMU needs no resources); `visible` and
/// `intermediateUpdate` are unused.
///
/// # Safety
/// Strings are NULL or NUL-terminated; `requiredIntermediateVariables` holds
/// `nRequiredIntermediateVariables` elements; a non-NULL `logMessage` stays valid for the
/// life of the instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    earlyReturnAllowed: fmi3Boolean,
    _requiredIntermediateVariables: *const fmi3ValueReference,
    nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: Option<fmi3LogMessageCallback>,
    _intermediateUpdate: Option<fmi3IntermediateUpdateCallback>,
) -> fmi3Instance {
    let logger = || Logger::new(logMessage, instanceEnvironment, loggingOn);
    guarded_instantiate(logger, "fmi3InstantiateCoSimulation", || {
        let fail = |logger: Logger, text: &str| {
            logger.log(
                Status::Error,
                Category::StatusError,
                &format!("fmi3InstantiateCoSimulation: {text}"),
            );
            null_mut()
        };
        // SAFETY: NULL or NUL-terminated per the contract; `text` checks NULL.
        let name = match unsafe { text(instanceName, "instanceName") } {
            Ok(n) => n,
            Err(e) => return fail(logger(), &e.message),
        };
        // SAFETY: as above.
        let token = match unsafe { text(instantiationToken, "instantiationToken") } {
            Ok(t) => t,
            Err(e) => return fail(logger(), &e.message),
        };
        let a = Instantiation {
            instance_name: name,
            token,
            event_mode_used: eventModeUsed,
            early_return_allowed: earlyReturnAllowed,
            n_required_intermediate: nRequiredIntermediateVariables,
            logging_on: loggingOn,
            env: instanceEnvironment,
            log_message: logMessage,
        };
        match Instance::instantiate(&a) {
            Ok(instance) => into_handle(instance),
            Err((logger, message)) => fail(logger, &message),
        }
    })
}

/// Frees the instance, in any state. NULL is a no-op.
///
/// # Safety
/// Common contract; `instance` is not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    // SAFETY: common contract.
    unsafe { free_instance::<Fmi3>(instance) }
}

// ---- life cycle ------------------------------------------------------------------------------

/// # Safety
/// Common contract; `categories` holds `nCategories` strings.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    loggingOn: fmi3Boolean,
    nCategories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    // SAFETY: common contract; pointers are checked by the helpers.
    unsafe {
        guarded(instance, Call::SetDebugLogging, |i| {
            let names = category_names(categories, nCategories)?;
            i.set_debug_logging(loggingOn, &names)
        })
    }
}

/// The experiment and the step into Initialization Mode in one call.
///
/// # Safety
/// Common contract.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    toleranceDefined: fmi3Boolean,
    tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status {
    let tolerance = toleranceDefined.then_some(tolerance);
    let stop = stopTimeDefined.then_some(stopTime);
    // SAFETY: common contract.
    unsafe {
        guarded(instance, Call::EnterInitializationMode, |i| {
            let status = i.setup_experiment(tolerance, startTime, stop)?;
            i.enter_initialization_mode()?;
            Ok(status)
        })
    }
}

/// # Safety
/// Common contract.
#[no_mangle]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: common contract.
    unsafe {
        guarded(instance, Call::ExitInitializationMode, |i| {
            if i.model_exchange {
                i.exit_initialization_mode_me(MachineState::EventMode)
            } else {
                i.exit_initialization_mode()
            }
        })
    }
}

/// # Safety
/// Common contract.
#[no_mangle]
pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: common contract.
    unsafe { guarded(instance, Call::Terminate, Instance::terminate) }
}

/// Back to Instantiated with the start values, from any live state (also Terminated
/// after an fmi3Error).
///
/// # Safety
/// Common contract.
#[no_mangle]
pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: common contract.
    unsafe { guarded(instance, Call::Reset, Instance::reset) }
}

/// Advances to exactly `currentCommunicationPoint + communicationStepSize`; never an
/// event, never an early return, never a request to terminate. `lastSuccessfulTime` is
/// the end of the step, or after fmi3Discard the last time the solver reached.
///
/// # Safety
/// Common contract; the four output pointers are writable.
#[no_mangle]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status {
    // SAFETY: common contract; `out_ref` checks every pointer.
    unsafe {
        guarded(instance, Call::DoStep, |i| {
            let event = out_ref(eventHandlingNeeded, "eventHandlingNeeded")?;
            let terminate = out_ref(terminateSimulation, "terminateSimulation")?;
            let early = out_ref(earlyReturn, "earlyReturn")?;
            let last = out_ref(lastSuccessfulTime, "lastSuccessfulTime")?;
            let result = i.do_step(currentCommunicationPoint, communicationStepSize);
            // Written on success and on Discard (then with the last good time); an
            // fmi3Error leaves the outputs undefined, as the standard says.
            if result
                .as_ref()
                .map_or_else(|f| f.status == Status::Discard, |_| true)
            {
                *event = false;
                *terminate = false;
                *early = false;
                *last = i.core.last_successful_time();
            }
            result
        })
    }
}

// ---- getters and setters ----------------------------------------------------------------------

macro_rules! get_set {
    ($name:ident, $call:ident, $method:ident, $pt:ty, $as:ty, $mk:ident) => {
        /// Batched access through the variable table; `nValues` must equal
        /// `nValueReferences` (every variable is a scalar).
        ///
        /// # Safety
        /// Common contract; `valueReferences` holds `nValueReferences` and `values`
        /// `nValues` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            values: $pt,
            nValues: usize,
        ) -> fmi3Status {
            // SAFETY: common contract; the helpers check NULL against the lengths. A C
            // `bool` array is read and written as the bytes it is (no invalid `bool`).
            unsafe {
                guarded(instance, Call::$call, |i| {
                    let vr = slice(valueReferences, nValueReferences, "valueReferences[]")?;
                    let values = $mk(values as $as, nValues, "values[]")?;
                    i.$method(vr, values)
                })
            }
        }
    };
}

get_set!(
    fmi3GetFloat64,
    GetFloat64,
    get_real,
    *mut fmi3Float64,
    *mut f64,
    slice_mut
);
get_set!(
    fmi3SetFloat64,
    SetFloat64,
    set_real,
    *const fmi3Float64,
    *const f64,
    slice
);
get_set!(
    fmi3GetInt32,
    GetInt32,
    get_integer,
    *mut fmi3Int32,
    *mut i32,
    slice_mut
);
get_set!(
    fmi3SetInt32,
    SetInt32,
    set_integer,
    *const fmi3Int32,
    *const i32,
    slice
);
get_set!(
    fmi3GetBoolean,
    GetBoolean,
    get_boolean,
    *mut fmi3Boolean,
    *mut u8,
    slice_mut
);
get_set!(
    fmi3SetBoolean,
    SetBoolean,
    set_boolean,
    *const fmi3Boolean,
    *const u8,
    slice
);

/// The types this FMU has no variables of: `nValueReferences = 0` is OK, a value
/// reference is refused naming its variable's real type (or as unknown).
macro_rules! no_variables {
    ($name:ident, $call:ident, $ty:literal, $pt:ty) => {
        /// No variables of this type: refused for any value reference.
        ///
        /// # Safety
        /// Common contract; `valueReferences` holds `nValueReferences` and `values`
        /// `nValues` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            values: $pt,
            nValues: usize,
        ) -> fmi3Status {
            // SAFETY: common contract; the helpers check NULL against the lengths.
            unsafe {
                guarded(instance, Call::$call, |_| {
                    let vr = slice(valueReferences, nValueReferences, "valueReferences[]")?;
                    slice(values as *const _, nValues, "values[]").map(|_: &[_]| ())?;
                    check_n_values(vr.len(), nValues)?;
                    no_variables_of($ty, vr)
                })
            }
        }
    };
}

no_variables!(fmi3GetFloat32, GetFloat32, "Float32", *mut fmi3Float32);
no_variables!(fmi3GetInt8, GetInt8, "Int8", *mut fmi3Int8);
no_variables!(fmi3GetUInt8, GetUInt8, "UInt8", *mut fmi3UInt8);
no_variables!(fmi3GetInt16, GetInt16, "Int16", *mut fmi3Int16);
no_variables!(fmi3GetUInt16, GetUInt16, "UInt16", *mut fmi3UInt16);
no_variables!(fmi3GetUInt32, GetUInt32, "UInt32", *mut fmi3UInt32);
no_variables!(fmi3GetInt64, GetInt64, "Int64", *mut fmi3Int64);
no_variables!(fmi3GetUInt64, GetUInt64, "UInt64", *mut fmi3UInt64);
no_variables!(fmi3GetString, GetString, "String", *mut fmi3String);
no_variables!(fmi3SetFloat32, SetFloat32, "Float32", *const fmi3Float32);
no_variables!(fmi3SetInt8, SetInt8, "Int8", *const fmi3Int8);
no_variables!(fmi3SetUInt8, SetUInt8, "UInt8", *const fmi3UInt8);
no_variables!(fmi3SetInt16, SetInt16, "Int16", *const fmi3Int16);
no_variables!(fmi3SetUInt16, SetUInt16, "UInt16", *const fmi3UInt16);
no_variables!(fmi3SetUInt32, SetUInt32, "UInt32", *const fmi3UInt32);
no_variables!(fmi3SetInt64, SetInt64, "Int64", *const fmi3Int64);
no_variables!(fmi3SetUInt64, SetUInt64, "UInt64", *const fmi3UInt64);
no_variables!(fmi3SetString, SetString, "String", *const fmi3String);

/// No Binary variables: refused for any value reference.
///
/// # Safety
/// Common contract; the arrays hold as many elements as their lengths say.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    valueSizes: *mut usize,
    values: *mut fmi3Binary,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: common contract; the helpers check NULL against the lengths.
    unsafe {
        guarded(instance, Call::GetBinary, |_| {
            let vr = slice(valueReferences, nValueReferences, "valueReferences[]")?;
            slice(valueSizes.cast_const(), nValues, "valueSizes[]")?;
            slice(values as *const _, nValues, "values[]").map(|_: &[_]| ())?;
            check_n_values(vr.len(), nValues)?;
            no_variables_of("Binary", vr)
        })
    }
}

/// No Binary variables: refused for any value reference.
///
/// # Safety
/// Common contract; the arrays hold as many elements as their lengths say.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    valueSizes: *const usize,
    values: *const fmi3Binary,
    nValues: usize,
) -> fmi3Status {
    // SAFETY: common contract; the helpers check NULL against the lengths.
    unsafe {
        guarded(instance, Call::SetBinary, |_| {
            let vr = slice(valueReferences, nValueReferences, "valueReferences[]")?;
            slice(valueSizes, nValues, "valueSizes[]")?;
            slice(values, nValues, "values[]")?;
            check_n_values(vr.len(), nValues)?;
            no_variables_of("Binary", vr)
        })
    }
}

// ---- FMU state -------------------------------------------------------------------------------

/// Saves the whole instance state. `*FMUState == NULL` allocates; otherwise it must be a
/// state from an earlier call, which is overwritten in place.
///
/// # Safety
/// Common contract; `FMUState` points to NULL or to an FMU state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: common contract; the helpers check every pointer.
    unsafe { guarded(instance, Call::GetFMUState, |i| i.get_fmu_state(FMUState)) }
}

/// Restores a state saved by any instance of this FMU (with its parameters and its
/// machine state: a state saved before initialization stays before initialization).
///
/// # Safety
/// Common contract; `FMUState` is an FMU state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
) -> fmi3Status {
    // SAFETY: common contract; the helpers check every pointer.
    unsafe { guarded(instance, Call::SetFMUState, |i| i.set_fmu_state(FMUState)) }
}

/// Frees `*FMUState` and sets it to NULL; `*FMUState == NULL` is a no-op.
///
/// # Safety
/// Common contract; `FMUState` points to NULL or to an FMU state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi3FreeFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: common contract; the helpers check every pointer.
    unsafe { guarded(instance, Call::FreeFMUState, |i| i.free_fmu_state(FMUState)) }
}

/// # Safety
/// Common contract; `FMUState` is an FMU state of this library, `size` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    // SAFETY: common contract; the helpers check every pointer.
    unsafe {
        guarded(instance, Call::SerializedFMUStateSize, |i| {
            i.serialized_fmu_state_size(FMUState, size)
        })
    }
}

/// Writes the serialized state into `serializedState[0..n]`, `n` as reported by
/// fmi3SerializedFMUStateSize; a smaller `size` is refused.
///
/// # Safety
/// Common contract; `serializedState` holds `size` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    // SAFETY: common contract; the helpers check every pointer.
    unsafe {
        guarded(instance, Call::SerializeFMUState, |i| {
            i.serialize_fmu_state(FMUState, serializedState, size)
        })
    }
}

/// Reads serialized bytes (from any process or instance of this FMI 3.0 FMU; a state of
/// the library's other FMU is refused by name). `*FMUState == NULL` allocates; otherwise that state is overwritten.
/// Bad bytes are refused with a message saying what was wrong.
///
/// # Safety
/// Common contract; `serializedState` holds `size` bytes; `FMUState` points to NULL or to
/// an FMU state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: usize,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: common contract; the helpers check every pointer.
    unsafe {
        guarded(instance, Call::DeserializeFMUState, |i| {
            i.deserialize_fmu_state(serializedState, size, FMUState)
        })
    }
}
