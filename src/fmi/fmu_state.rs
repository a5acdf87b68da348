//! The FMU-state envelope of both versions: the in-memory state (the call-order state plus
//! a copy of the core), its handle, and the six operations on it (get, set, free, size,
//! serialize, deserialize), written once. The bytes are the core's one format
//! (src/simulation/state_codec.rs) under the version's identity: its magic
//! ([`crate::interface::FMU_STATE_MAGICS`]) and its token (the GUID), with the call-order
//! state as the layer byte. A state of the other version is refused by name. Every
//! operation first checks the capability the modelDescription declares for it.
//!
//! Reading checks the core's format first (length, magic, version, token, checksum, every
//! field), then that the call-order state is one a state can be taken in and fits the
//! core's phase. Each refusal says what was wrong.

use std::ffi::c_void;

use crate::interface::FMU_STATE_MAGICS;
use crate::simulation::{SimError, Simulation, StateFormat};

use super::args::{out_ref, slice, slice_mut};
use super::capabilities::{require, Capability};
use super::handle::{Tag, Tagged};
use super::instance::Instance;
use super::status::{Failure, FmiResult, Status};
use super::version::{Machine, Version};

/// An FMU state: all of the instance but its identity (name, logger).
pub struct Saved<V: Version> {
    pub machine: V::State,
    pub core: Simulation,
}

impl<V: Version> Clone for Saved<V> {
    fn clone(&self) -> Self {
        Saved {
            machine: self.machine,
            core: self.core.clone(),
        }
    }
}

impl<V: Version> Tag for Saved<V> {
    const MAGIC: u64 = V::STATE_MAGIC;
}

/// The first eight bytes of a serialized state of version `V`.
fn magic<V: Version>() -> [u8; 8] {
    FMU_STATE_MAGICS
        .iter()
        .find(|(standard, _)| *standard == V::STANDARD)
        .map(|(_, m)| *m)
        .unwrap_or(*b"UNKNOWN!")
}

fn format<V: Version>() -> StateFormat<'static> {
    StateFormat {
        magic: magic::<V>(),
        token_name: V::TOKEN_NAME,
        token: crate::variables::guid(),
    }
}

/// The complete serialized state.
pub fn serialize<V: Version>(s: &Saved<V>) -> Vec<u8> {
    s.core.serialize_as(&format::<V>(), s.machine.to_byte())
}

/// Read serialized bytes back; `Err` says what was wrong with them.
pub fn deserialize<V: Version>(bytes: &[u8]) -> Result<Saved<V>, String> {
    if let Some((other, _)) = FMU_STATE_MAGICS
        .iter()
        .find(|(standard, m)| *standard != V::STANDARD && bytes.starts_with(m))
    {
        return Err(format!(
            "this is an FMU state of the {other} FMU, not of this {} FMU",
            V::STANDARD
        ));
    }
    let (core, byte) = Simulation::deserialize_as(bytes, &format::<V>()).map_err(|e| match e {
        SimError::State(m) => m,
        other => other.to_string(),
    })?;
    let not_taken =
        || format!("payload: machine state byte {byte} is not a state an FMU state is taken in");
    let machine = V::State::from_byte(byte).ok_or_else(not_taken)?;
    let initialized = machine.saved_initialization().ok_or_else(not_taken)?;
    match initialized {
        Some(true) if !core.is_initialized() => Err(format!(
            "payload: state {} without an initialized simulation",
            machine.name()
        )),
        Some(false) if core.is_initialized() => Err(format!(
            "payload: state {} with an initialized simulation",
            machine.name()
        )),
        _ => Ok(Saved { machine, core }),
    }
}

/// The FMU state behind `s`.
///
/// # Safety
/// As [`Tagged::get`] for a state of version `V`.
unsafe fn handle<'a, V: Version>(
    s: *mut c_void,
    arg: &str,
) -> Result<&'a mut Tagged<Saved<V>>, Failure> {
    if s.is_null() {
        return Err(Failure::error(format!("argument {arg} is NULL")));
    }
    // SAFETY: forwarded contract of this function.
    unsafe { Tagged::<Saved<V>>::get(s) }.ok_or_else(|| {
        Failure::error(format!(
            "argument {arg} is not an FMU state of this {} FMU (or was freed)",
            V::STANDARD
        ))
    })
}

/// `*out = state`: a new handle when `*out` is NULL, else the state behind it overwritten.
///
/// # Safety
/// `*out` is NULL or as [`handle`] requires.
unsafe fn store<V: Version>(out: &mut *mut c_void, state: Saved<V>) -> Result<(), Failure> {
    if out.is_null() {
        *out = Tagged::into_raw(state);
    } else {
        // SAFETY: forwarded contract of this function.
        unsafe { handle::<V>(*out, V::STATE_ARG.1) }?.value = state;
    }
    Ok(())
}

/// The six FMU-state functions, on the instance of the running call (the guard's `f`).
/// Common contract: every pointer argument is NULL or valid as the standard says (the
/// handles are checked by their magic number).
impl<V: Version> Instance<V> {
    /// GetFMUState: `*out == NULL` allocates; otherwise it must be a state from an
    /// earlier call, which is overwritten in place.
    ///
    /// # Safety
    /// Common contract.
    pub unsafe fn get_fmu_state(&self, out: *mut *mut c_void) -> FmiResult {
        require::<V>(Capability::FmuState)?;
        // SAFETY: common contract; the helpers check every pointer.
        let out = unsafe { out_ref(out, V::STATE_ARG.0) }?;
        let state = Saved::<V> {
            machine: self.machine,
            core: self.core.clone(),
        };
        // SAFETY: as above.
        unsafe { store(out, state) }?;
        Ok(Status::Ok)
    }

    /// SetFMUState: the instance takes over the whole saved state, parameters and machine
    /// state included, so a state of any instance of this FMU fits (whatever its `n`).
    ///
    /// # Safety
    /// Common contract.
    pub unsafe fn set_fmu_state(&mut self, s: *mut c_void) -> FmiResult {
        require::<V>(Capability::FmuState)?;
        // SAFETY: common contract.
        let saved = unsafe { handle::<V>(s, V::STATE_ARG.0) }?;
        if let Some(me) = saved.value.machine.model_exchange() {
            if me != self.model_exchange {
                let kind = |me: bool| {
                    if me {
                        "Model Exchange"
                    } else {
                        "Co-Simulation"
                    }
                };
                return Err(Failure::error(format!(
                    "the FMU state was taken in {} state {}; this instance is {}",
                    kind(me),
                    saved.value.machine.name(),
                    kind(self.model_exchange)
                )));
            }
        }
        self.machine = saved.value.machine;
        self.core = saved.value.core.clone();
        Ok(Status::Ok)
    }

    /// FreeFMUState of `*s`: NULL is a no-op; `*s` is set to NULL.
    ///
    /// # Safety
    /// Common contract.
    pub unsafe fn free_fmu_state(&self, s: *mut *mut c_void) -> FmiResult {
        require::<V>(Capability::FmuState)?;
        // SAFETY: common contract.
        let s = unsafe { out_ref(s, V::STATE_ARG.0) }?;
        if !s.is_null() {
            // SAFETY: common contract; `handle` refuses what is not ours before `free`.
            unsafe { handle::<V>(*s, V::STATE_ARG.1) }?;
            // SAFETY: as above; checked just now.
            unsafe { Tagged::<Saved<V>>::free(*s) };
            *s = std::ptr::null_mut();
        }
        Ok(Status::Ok)
    }

    /// SerializedFMUStateSize.
    ///
    /// # Safety
    /// Common contract.
    pub unsafe fn serialized_fmu_state_size(&self, s: *mut c_void, size: *mut usize) -> FmiResult {
        require::<V>(Capability::Serialization)?;
        // SAFETY: common contract.
        let h = unsafe { handle::<V>(s, V::STATE_ARG.0) }?;
        // SAFETY: common contract.
        let out = unsafe { out_ref(size, "size") }?;
        *out = serialize(&h.value).len();
        Ok(Status::Ok)
    }

    /// SerializeFMUState into `bytes[0..n]`, `n` as SerializedFMUStateSize reports; a
    /// smaller `size` is refused.
    ///
    /// # Safety
    /// Common contract.
    pub unsafe fn serialize_fmu_state(
        &self,
        s: *mut c_void,
        bytes: *mut u8,
        size: usize,
    ) -> FmiResult {
        require::<V>(Capability::Serialization)?;
        // SAFETY: common contract.
        let h = unsafe { handle::<V>(s, V::STATE_ARG.0) }?;
        let serialized = serialize(&h.value);
        if size < serialized.len() {
            return Err(Failure::error(format!(
                "size {size} is smaller than the serialized state ({} bytes, see {})",
                serialized.len(),
                V::name(V::SERIALIZED_STATE_SIZE)
            )));
        }
        // SAFETY: common contract.
        let out = unsafe { slice_mut(bytes, size, "serializedState[]") }?;
        out[..serialized.len()].copy_from_slice(&serialized);
        Ok(Status::Ok)
    }

    /// DeserializeFMUState of bytes from any process or instance of this FMU (a state of
    /// the other version is refused). `*out == NULL` allocates a new state; otherwise that
    /// state is overwritten. Bad bytes are refused with a message saying what was wrong,
    /// and `*out` is left as it was.
    ///
    /// # Safety
    /// Common contract.
    pub unsafe fn deserialize_fmu_state(
        &self,
        bytes: *const u8,
        size: usize,
        out: *mut *mut c_void,
    ) -> FmiResult {
        require::<V>(Capability::Serialization)?;
        // SAFETY: common contract.
        let bytes = unsafe { slice(bytes, size, "serializedState[]") }?;
        // SAFETY: common contract.
        let out = unsafe { out_ref(out, V::STATE_ARG.0) }?;
        let state = deserialize::<V>(bytes)
            .map_err(|e| Failure::error(format!("serialized state refused: {e}")))?;
        // SAFETY: common contract.
        unsafe { store(out, state) }?;
        Ok(Status::Ok)
    }
}
