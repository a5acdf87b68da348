//! The FMI 2.0 Model Exchange exports (fmi2FunctionTypes.h, "Types for Functions for
//! FMI2 for Model Exchange"): each unpacks its arguments and hands off to the neutral
//! Model Exchange calls (`src/fmi/model_exchange.rs`) inside the guard; the call-order
//! rows are in `state_machine.rs`. Common safety contract as in `exports.rs`.
#![allow(non_snake_case)]

use crate::fmi::args::{out_ref, slice, slice_mut};
use crate::fmi::model_exchange::EventInfo;
use crate::fmi::status::Status;

use super::boundary::guarded;
use super::state_machine::{Call, MachineState};
use super::types::*;

fn boolean(b: bool) -> fmi2Boolean {
    if b {
        fmi2True
    } else {
        fmi2False
    }
}

/// # Safety
/// Common contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
    // SAFETY: common contract.
    unsafe {
        guarded(c, Call::EnterEventMode, |i| {
            i.enter_mode(MachineState::EventMode)
        })
    }
}

/// The event iteration ends at once: no discrete states, no events.
///
/// # Safety
/// Common contract; `eventInfo` points to an `fmi2EventInfo`.
#[no_mangle]
pub unsafe extern "C" fn fmi2NewDiscreteStates(
    c: fmi2Component,
    eventInfo: *mut fmi2EventInfo,
) -> fmi2Status {
    // SAFETY: common contract; the pointer is checked by the helper.
    unsafe {
        guarded(c, Call::NewDiscreteStates, |i| {
            let out = out_ref(eventInfo, "eventInfo")?;
            let info: EventInfo = i.new_discrete_states()?;
            *out = fmi2EventInfo {
                newDiscreteStatesNeeded: boolean(info.new_discrete_states_needed),
                terminateSimulation: boolean(info.terminate_simulation),
                nominalsOfContinuousStatesChanged: boolean(info.nominals_changed),
                valuesOfContinuousStatesChanged: boolean(info.values_changed),
                nextEventTimeDefined: boolean(info.next_event_time.is_some()),
                nextEventTime: info.next_event_time.unwrap_or(0.0),
            };
            Ok(Status::Ok)
        })
    }
}

/// # Safety
/// Common contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
    // SAFETY: common contract.
    unsafe {
        guarded(c, Call::EnterContinuousTimeMode, |i| {
            i.enter_mode(MachineState::ContinuousTimeMode)
        })
    }
}

/// Never asks for an event or the end of the simulation.
///
/// # Safety
/// Common contract; the two flags point to `fmi2Boolean`s.
#[no_mangle]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: fmi2Component,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    enterEventMode: *mut fmi2Boolean,
    terminateSimulation: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: common contract; the pointers are checked by the helpers.
    unsafe {
        guarded(c, Call::CompletedIntegratorStep, |i| {
            let enter = out_ref(enterEventMode, "enterEventMode")?;
            let terminate = out_ref(terminateSimulation, "terminateSimulation")?;
            let status = i.completed_integrator_step()?;
            *enter = fmi2False;
            *terminate = fmi2False;
            Ok(status)
        })
    }
}

/// # Safety
/// Common contract.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    // SAFETY: common contract.
    unsafe { guarded(c, Call::SetTime, |i| i.set_time(time)) }
}

/// # Safety
/// Common contract; `x` holds `nx` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetContinuousStates(
    c: fmi2Component,
    x: *const fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: common contract; the pointer is checked by the helper.
    unsafe {
        guarded(c, Call::SetContinuousStates, |i| {
            i.set_continuous_states(slice(x, nx, "x[]")?)
        })
    }
}

/// # Safety
/// Common contract; `derivatives` holds `nx` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDerivatives(
    c: fmi2Component,
    derivatives: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: common contract; the pointer is checked by the helper.
    unsafe {
        guarded(c, Call::GetDerivatives, |i| {
            i.get_derivatives(slice_mut(derivatives, nx, "derivatives[]")?)
        })
    }
}

/// The FMU has no event indicators: `ni` must be 0.
///
/// # Safety
/// Common contract; `eventIndicators` holds `ni` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetEventIndicators(
    c: fmi2Component,
    eventIndicators: *mut fmi2Real,
    ni: usize,
) -> fmi2Status {
    // SAFETY: common contract; the pointer is checked by the helper.
    unsafe {
        guarded(c, Call::GetEventIndicators, |i| {
            slice_mut(eventIndicators, ni, "eventIndicators[]")?;
            i.get_event_indicators(ni)
        })
    }
}

/// # Safety
/// Common contract; `x` holds `nx` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetContinuousStates(
    c: fmi2Component,
    x: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: common contract; the pointer is checked by the helper.
    unsafe {
        guarded(c, Call::GetContinuousStates, |i| {
            i.get_continuous_states(slice_mut(x, nx, "x[]")?)
        })
    }
}

/// # Safety
/// Common contract; `x_nominal` holds `nx` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
    c: fmi2Component,
    x_nominal: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: common contract; the pointer is checked by the helper.
    unsafe {
        guarded(c, Call::GetNominalsOfContinuousStates, |i| {
            i.get_nominals(slice_mut(x_nominal, nx, "x_nominal[]")?)
        })
    }
}

// Every export against its type of fmi2FunctionTypes.h.
const _: fmi2EnterEventModeTYPE = fmi2EnterEventMode;
const _: fmi2NewDiscreteStatesTYPE = fmi2NewDiscreteStates;
const _: fmi2EnterContinuousTimeModeTYPE = fmi2EnterContinuousTimeMode;
const _: fmi2CompletedIntegratorStepTYPE = fmi2CompletedIntegratorStep;
const _: fmi2SetTimeTYPE = fmi2SetTime;
const _: fmi2SetContinuousStatesTYPE = fmi2SetContinuousStates;
const _: fmi2GetRealVectorTYPE = fmi2GetDerivatives;
const _: fmi2GetRealVectorTYPE = fmi2GetEventIndicators;
const _: fmi2GetRealVectorTYPE = fmi2GetContinuousStates;
const _: fmi2GetRealVectorTYPE = fmi2GetNominalsOfContinuousStates;
