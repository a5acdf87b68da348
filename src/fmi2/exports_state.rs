//! The six FMU-state exports of FMI 2.0 (get/set/free, serialize/deserialize), split
//! from `exports.rs` for length; same conventions and the same common safety contract
//! (see there). Each body hands its pointers to the neutral FMU-state envelope
//! (`src/fmi/fmu_state.rs`), which checks the capability, the handles and the bytes.
#![allow(non_snake_case)]

use super::boundary::guarded;
use super::state_machine::Call;
use super::types::*;

// ---- FMU state ----------------------------------------------------------------------------

/// Saves the whole instance state. `*FMUstate == NULL` allocates; otherwise it must be a
/// state from an earlier call, which is overwritten in place.
///
/// # Safety
/// Common contract; `FMUstate` points to NULL or to an FMU state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: common contract; the helpers check every pointer.
    unsafe { guarded(c, Call::GetFMUstate, |i| i.get_fmu_state(FMUstate)) }
}

/// Restores a state saved by any instance of this FMU (it carries its parameters).
///
/// # Safety
/// Common contract; `FMUstate` is an FMU state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    // SAFETY: common contract; the helpers check every pointer.
    unsafe { guarded(c, Call::SetFMUstate, |i| i.set_fmu_state(FMUstate)) }
}

/// Frees `*FMUstate` and sets it to NULL; `*FMUstate == NULL` is a no-op.
///
/// # Safety
/// Common contract; `FMUstate` points to NULL or to an FMU state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: common contract; the helpers check every pointer.
    unsafe { guarded(c, Call::FreeFMUstate, |i| i.free_fmu_state(FMUstate)) }
}

/// # Safety
/// Common contract; `FMUstate` is an FMU state of this library, `size` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: common contract; the helpers check every pointer.
    unsafe {
        guarded(c, Call::SerializedFMUstateSize, |i| {
            i.serialized_fmu_state_size(FMUstate, size)
        })
    }
}

/// Writes the serialized state into `serializedState[0..n]`, `n` as reported by
/// fmi2SerializedFMUstateSize; a smaller `size` is refused.
///
/// # Safety
/// Common contract; `serializedState` holds `size` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: common contract; the helpers check every pointer.
    unsafe {
        guarded(c, Call::SerializeFMUstate, |i| {
            i.serialize_fmu_state(FMUstate, serializedState.cast(), size)
        })
    }
}

/// Reads serialized bytes (from any process or instance of this FMU). `*FMUstate == NULL`
/// allocates a new state; otherwise that state is overwritten. Bad bytes are refused
/// with a message saying what was wrong, and `*FMUstate` is left as it was.
///
/// # Safety
/// Common contract; `serializedState` holds `size` bytes; `FMUstate` points to NULL or to
/// an FMU state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: common contract; the helpers check every pointer.
    unsafe {
        guarded(c, Call::DeSerializeFMUstate, |i| {
            i.deserialize_fmu_state(serializedState.cast(), size, FMUstate)
        })
    }
}
