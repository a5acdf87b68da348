//! FMU states of the FMI 3.0 layer (fmi3GetFMUState ... fmi3DeserializeFMUState): the
//! in-memory state is the call-order state plus a copy of the core; the bytes are the
//! core's one format (src/simulation/state_codec.rs) — the same payload as FMI 2.0 — under
//! this layer's identity: magic "TRILAY3S" and the instantiation token, with the FMI 3.0
//! call-order state as the layer byte. So an FMI 2.0 state is refused by the FMI 3.0 FMU
//! (by its magic) and the other way round. Safe code.

use std::sync::LazyLock;

use crate::simulation::{SimError, Simulation, StateFormat};

use super::instance::instantiation_token;
use super::state_machine::MachineState;

/// The magic number of FMI 3.0 FMU states.
pub const MAGIC: [u8; 8] = *b"TRILAY3S";

static TOKEN: LazyLock<String> = LazyLock::new(instantiation_token);

fn format() -> StateFormat<'static> {
    StateFormat {
        magic: MAGIC,
        token_name: "instantiationToken",
        token: &TOKEN,
    }
}

/// An FMU state: all of the instance but its identity (name, logger).
#[derive(Clone, Debug)]
pub struct Saved {
    pub machine: MachineState,
    pub core: Simulation,
}

/// The complete serialized state.
pub fn serialize(s: &Saved) -> Vec<u8> {
    s.core.serialize_as(&format(), s.machine.to_byte())
}

/// Read serialized bytes back; `Err` says what was wrong with them.
pub fn deserialize(bytes: &[u8]) -> Result<Saved, String> {
    if bytes.starts_with(&crate::fmi2::fmu_state::MAGIC) {
        return Err("this is an FMU state of the FMI 2.0 FMU, not of this FMI 3.0 FMU".into());
    }
    let (core, byte) = Simulation::deserialize_as(bytes, &format()).map_err(|e| match e {
        SimError::State(m) => m,
        other => other.to_string(),
    })?;
    let machine = MachineState::from_byte(byte)
        .filter(|m| !matches!(m, MachineState::Start | MachineState::Fatal))
        .ok_or_else(|| {
            format!("payload: machine state byte {byte} is not a state an FMU state is taken in")
        })?;
    let stepping = matches!(
        machine,
        MachineState::StepMode | MachineState::StepDiscarded
    );
    let configuring = matches!(
        machine,
        MachineState::Instantiated | MachineState::InitializationMode
    );
    crate::fmi2::fmu_state::check_initialized(machine.name(), stepping, configuring, &core)?;
    Ok(Saved { machine, core })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn start() -> Saved {
        Saved {
            machine: MachineState::Instantiated,
            core: Simulation::with_start_values(),
        }
    }

    #[test]
    fn a_state_round_trips_and_every_truncation_is_refused() {
        let bytes = serialize(&start());
        let back = deserialize(&bytes).map(|s| serialize(&s));
        assert_eq!(back.as_deref(), Ok(bytes.as_slice()));
        for n in 0..bytes.len() {
            assert!(deserialize(&bytes[..n]).is_err(), "{n} bytes accepted");
        }
    }

    #[test]
    fn an_fmi2_state_is_refused_by_name_and_the_other_way_round() {
        let fmi2 = crate::fmi2::fmu_state::serialize(&crate::fmi2::fmu_state::Saved {
            machine: crate::fmi2::state_machine::MachineState::Instantiated,
            core: Simulation::with_start_values(),
        });
        let e = deserialize(&fmi2).err().unwrap_or_default();
        assert!(e.contains("FMI 2.0 FMU"), "{e}");
        let fmi3 = serialize(&start());
        // The same payload and token (the GUID is the instantiation token); only the magic
        // and the layer byte differ.
        assert_eq!(fmi3.len(), fmi2.len());
        assert_ne!(fmi3[..8], fmi2[..8]);
        assert!(crate::fmi2::fmu_state::deserialize(&fmi3).is_err());
    }
}
