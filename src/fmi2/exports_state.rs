//! The six FMU-state exports of FMI 2.0 (get/set/free, serialize/deserialize), split
//! from `exports.rs` for length; same conventions and the same common safety contract
//! (see there). The FMI 2 identity of the byte format
//! is in `fmu_state.rs`, the format itself in src/simulation/state_codec.rs.
#![allow(non_snake_case)]

use super::boundary::{
    fmu_state, free_fmu_state, guarded, into_fmu_state, out_ref, slice, slice_mut,
};
use super::capabilities;
use super::fmu_state::{deserialize, serialize};
use super::instance::Failure;
use super::state_machine::Call;
use super::types::fmi2Status::{self, *};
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
    unsafe {
        guarded(c, Call::GetFMUstate, |i| {
            capabilities::fmu_state()?;
            let out = out_ref(FMUstate, "FMUstate")?;
            if out.is_null() {
                *out = into_fmu_state(i.fmu_state());
            } else {
                fmu_state(*out, "*FMUstate")?.value = i.fmu_state();
            }
            Ok(fmi2OK)
        })
    }
}

/// Restores a state saved by any instance of this FMU (it carries its parameters).
///
/// # Safety
/// Common contract; `FMUstate` is an FMU state of this library.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    // SAFETY: common contract; the helpers check every pointer.
    unsafe {
        guarded(c, Call::SetFMUstate, |i| {
            capabilities::fmu_state()?;
            let h = fmu_state(FMUstate, "FMUstate")?;
            i.set_fmu_state(&h.value)
        })
    }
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
    unsafe {
        guarded(c, Call::FreeFMUstate, |_| {
            capabilities::fmu_state()?;
            free_fmu_state(out_ref(FMUstate, "FMUstate")?)?;
            Ok(fmi2OK)
        })
    }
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
        guarded(c, Call::SerializedFMUstateSize, |_| {
            capabilities::serialization()?;
            let h = fmu_state(FMUstate, "FMUstate")?;
            let out = out_ref(size, "size")?;
            *out = serialize(&h.value).len();
            Ok(fmi2OK)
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
        guarded(c, Call::SerializeFMUstate, |_| {
            capabilities::serialization()?;
            let h = fmu_state(FMUstate, "FMUstate")?;
            let bytes = serialize(&h.value);
            if size < bytes.len() {
                return Err(Failure::error(format!(
                    "size {size} is smaller than the serialized state ({} bytes, see fmi2SerializedFMUstateSize)",
                    bytes.len()
                )));
            }
            let out = slice_mut(serializedState as *mut u8, size, "serializedState[]")?;
            out[..bytes.len()].copy_from_slice(&bytes);
            Ok(fmi2OK)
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
        guarded(c, Call::DeSerializeFMUstate, |_| {
            capabilities::serialization()?;
            let bytes = slice(serializedState as *const u8, size, "serializedState[]")?;
            let out = out_ref(FMUstate, "FMUstate")?;
            let state = deserialize(bytes)
                .map_err(|e| Failure::error(format!("serialized state refused: {e}")))?;
            if out.is_null() {
                *out = into_fmu_state(state);
            } else {
                fmu_state(*out, "*FMUstate")?.value = state;
            }
            Ok(fmi2OK)
        })
    }
}
