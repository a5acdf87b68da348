//! The FMI 3.0 Model Exchange exports (fmi3Functions.h, "Functions for Model Exchange"),
//! the event iteration of Event Mode (fmi3EnterEventMode, fmi3UpdateDiscreteStates) and
//! the partial derivatives (fmi3GetDirectionalDerivative, fmi3GetAdjointDerivative, in
//! both interfaces): each unpacks its arguments and hands off to the neutral Model
//! Exchange calls (`src/fmi/model_exchange.rs`) inside the guard; the call-order rows are
//! in `state_machine.rs`. Common safety contract as in `exports.rs`.
#![allow(non_snake_case)]

use crate::fmi::args::{out_ref, slice, slice_mut, text};
use crate::fmi::guard::{guarded_instantiate, into_handle};
use crate::fmi::logging::{Category, Log};
use crate::fmi::status::Status;

use super::boundary::guarded;
use super::instance::{Instance, Instantiation};
use super::logger::Logger;
use super::state_machine::{Call, MachineState};
use super::types::*;

/// A Model Exchange instance, or NULL after logging why (as fmi3InstantiateCoSimulation).
///
/// # Safety
/// Strings are NULL or NUL-terminated; a non-NULL `logMessage` is callable with
/// `instanceEnvironment` for the life of the instance.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: Option<fmi3LogMessageCallback>,
) -> fmi3Instance {
    let logger = || Logger::new(logMessage, instanceEnvironment, loggingOn);
    guarded_instantiate(logger, "fmi3InstantiateModelExchange", || {
        let fail = |logger: Logger, text: &str| {
            logger.log(
                Status::Error,
                Category::StatusError,
                &format!("fmi3InstantiateModelExchange: {text}"),
            );
            std::ptr::null_mut()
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
            event_mode_used: false,
            early_return_allowed: false,
            n_required_intermediate: 0,
            logging_on: loggingOn,
            env: instanceEnvironment,
            log_message: logMessage,
        };
        match Instance::instantiate(&a) {
            Ok(mut instance) => {
                instance.model_exchange = true;
                into_handle(instance)
            }
            Err((logger, message)) => fail(logger, &message),
        }
    })
}

/// # Safety
/// Common contract.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: common contract.
    unsafe {
        guarded(instance, Call::EnterEventMode, |i| {
            i.enter_mode(MachineState::EventMode)
        })
    }
}

/// The event iteration ends at once: no discrete states, no events.
///
/// # Safety
/// Common contract; every flag points to writable memory.
#[no_mangle]
pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
    instance: fmi3Instance,
    discreteStatesNeedUpdate: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
    valuesOfContinuousStatesChanged: *mut fmi3Boolean,
    nextEventTimeDefined: *mut fmi3Boolean,
    nextEventTime: *mut fmi3Float64,
) -> fmi3Status {
    // SAFETY: common contract; the pointers are checked by the helpers.
    unsafe {
        guarded(instance, Call::UpdateDiscreteStates, |i| {
            let update = out_ref(discreteStatesNeedUpdate, "discreteStatesNeedUpdate")?;
            let terminate = out_ref(terminateSimulation, "terminateSimulation")?;
            let nominals = out_ref(
                nominalsOfContinuousStatesChanged,
                "nominalsOfContinuousStatesChanged",
            )?;
            let values = out_ref(
                valuesOfContinuousStatesChanged,
                "valuesOfContinuousStatesChanged",
            )?;
            let defined = out_ref(nextEventTimeDefined, "nextEventTimeDefined")?;
            let next = out_ref(nextEventTime, "nextEventTime")?;
            let info = i.new_discrete_states()?;
            *update = info.new_discrete_states_needed;
            *terminate = info.terminate_simulation;
            *nominals = info.nominals_changed;
            *values = info.values_changed;
            *defined = info.next_event_time.is_some();
            *next = info.next_event_time.unwrap_or(0.0);
            Ok(Status::Ok)
        })
    }
}

/// # Safety
/// Common contract.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: common contract.
    unsafe {
        guarded(instance, Call::EnterContinuousTimeMode, |i| {
            i.enter_mode(MachineState::ContinuousTimeMode)
        })
    }
}

/// Never asks for an event or the end of the simulation.
///
/// # Safety
/// Common contract; the two flags point to writable memory.
#[no_mangle]
pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
    instance: fmi3Instance,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    enterEventMode: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
) -> fmi3Status {
    // SAFETY: common contract; the pointers are checked by the helpers.
    unsafe {
        guarded(instance, Call::CompletedIntegratorStep, |i| {
            let enter = out_ref(enterEventMode, "enterEventMode")?;
            let terminate = out_ref(terminateSimulation, "terminateSimulation")?;
            let status = i.completed_integrator_step()?;
            *enter = false;
            *terminate = false;
            Ok(status)
        })
    }
}

/// # Safety
/// Common contract.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetTime(instance: fmi3Instance, time: fmi3Float64) -> fmi3Status {
    // SAFETY: common contract.
    unsafe { guarded(instance, Call::SetTime, |i| i.set_time(time)) }
}

/// # Safety
/// Common contract; `continuousStates` holds `nContinuousStates` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetContinuousStates(
    instance: fmi3Instance,
    continuousStates: *const fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    // SAFETY: common contract; the pointer is checked by the helper.
    unsafe {
        guarded(instance, Call::SetContinuousStates, |i| {
            i.set_continuous_states(slice(
                continuousStates,
                nContinuousStates,
                "continuousStates[]",
            )?)
        })
    }
}

/// Generates a getter of a state-sized vector.
macro_rules! vector_getter {
    ($($name:ident, $arg:literal, $call:ident, $method:ident;)+) => {$(
        /// # Safety
        /// Common contract; the array holds `nContinuousStates` elements.
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            instance: fmi3Instance,
            values: *mut fmi3Float64,
            nContinuousStates: usize,
        ) -> fmi3Status {
            // SAFETY: common contract; the pointer is checked by the helper.
            unsafe {
                guarded(instance, Call::$call, |i| {
                    i.$method(slice_mut(values, nContinuousStates, $arg)?)
                })
            }
        }
    )+};
}

vector_getter! {
    fmi3GetContinuousStateDerivatives, "derivatives[]", GetContinuousStateDerivatives, get_derivatives;
    fmi3GetContinuousStates, "continuousStates[]", GetContinuousStates, get_continuous_states;
    fmi3GetNominalsOfContinuousStates, "nominals[]", GetNominalsOfContinuousStates, get_nominals;
}

/// The FMU has no event indicators: `nEventIndicators` must be 0.
///
/// # Safety
/// Common contract; `eventIndicators` holds `nEventIndicators` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetEventIndicators(
    instance: fmi3Instance,
    eventIndicators: *mut fmi3Float64,
    nEventIndicators: usize,
) -> fmi3Status {
    // SAFETY: common contract; the pointer is checked by the helper.
    unsafe {
        guarded(instance, Call::GetEventIndicators, |i| {
            slice_mut(eventIndicators, nEventIndicators, "eventIndicators[]")?;
            i.get_event_indicators(nEventIndicators)
        })
    }
}

/// 0: the FMU has no event indicators.
///
/// # Safety
/// Common contract; `nEventIndicators` points to writable memory.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
    instance: fmi3Instance,
    nEventIndicators: *mut usize,
) -> fmi3Status {
    // SAFETY: common contract; the pointer is checked by the helper.
    unsafe {
        guarded(instance, Call::GetNumberOfEventIndicators, |_| {
            *out_ref(nEventIndicators, "nEventIndicators")? = 0;
            Ok(Status::Ok)
        })
    }
}

/// The number of continuous states of the current parameters.
///
/// # Safety
/// Common contract; `nContinuousStates` points to writable memory.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
    instance: fmi3Instance,
    nContinuousStates: *mut usize,
) -> fmi3Status {
    // SAFETY: common contract; the pointer is checked by the helper.
    unsafe {
        guarded(instance, Call::GetNumberOfContinuousStates, |i| {
            let out = out_ref(nContinuousStates, "nContinuousStates")?;
            i.core.prepare().map_err(crate::fmi::status::sim_failure)?;
            *out = i.core.state_vector().len();
            Ok(Status::Ok)
        })
    }
}

/// The exact directional derivative (see `src/fmi/model_exchange.rs`); scalar variables
/// only, so `nSeed = nKnowns` and `nSensitivity = nUnknowns`.
///
/// # Safety
/// Common contract; every array holds as many elements as its length says.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
    instance: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    nUnknowns: usize,
    knowns: *const fmi3ValueReference,
    nKnowns: usize,
    seed: *const fmi3Float64,
    nSeed: usize,
    sensitivity: *mut fmi3Float64,
    nSensitivity: usize,
) -> fmi3Status {
    // SAFETY: common contract; pointers are checked by the helpers.
    unsafe {
        guarded(instance, Call::GetDirectionalDerivative, |i| {
            let u = slice(unknowns, nUnknowns, "unknowns[]")?;
            let k = slice(knowns, nKnowns, "knowns[]")?;
            let s = slice(seed, nSeed, "seed[]")?;
            let out = slice_mut(sensitivity, nSensitivity, "sensitivity[]")?;
            i.directional_derivative(u, k, s, out)
        })
    }
}

/// The exact adjoint derivative `seedᵀ ∂unknowns/∂knowns`; `nSeed = nUnknowns`,
/// `nSensitivity = nKnowns`.
///
/// # Safety
/// Common contract; every array holds as many elements as its length says.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetAdjointDerivative(
    instance: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    nUnknowns: usize,
    knowns: *const fmi3ValueReference,
    nKnowns: usize,
    seed: *const fmi3Float64,
    nSeed: usize,
    sensitivity: *mut fmi3Float64,
    nSensitivity: usize,
) -> fmi3Status {
    // SAFETY: common contract; pointers are checked by the helpers.
    unsafe {
        guarded(instance, Call::GetAdjointDerivative, |i| {
            let u = slice(unknowns, nUnknowns, "unknowns[]")?;
            let k = slice(knowns, nKnowns, "knowns[]")?;
            let s = slice(seed, nSeed, "seed[]")?;
            let out = slice_mut(sensitivity, nSensitivity, "sensitivity[]")?;
            i.adjoint_derivative(u, k, s, out)
        })
    }
}
