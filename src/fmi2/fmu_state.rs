//! FMU states of the FMI 2 layer (fmi2GetFMUstate ... fmi2DeSerializeFMUstate): the
//! in-memory state is the call-order state plus a copy of the core; the bytes are the
//! core's one format (src/simulation/state_codec.rs) under this layer's identity — magic
//! "TRILAYST" and the GUID — with the call-order state as the layer byte. Safe code.
//!
//! Reading checks the core's format first (length, magic, version, GUID, checksum,
//! every field), then that the call-order state is one a state can be taken in and fits
//! the core's phase. Each refusal says what was wrong.

use crate::simulation::{SimError, Simulation, StateFormat};

use super::state_machine::MachineState;

/// The magic number of FMI 2 FMU states.
pub const MAGIC: [u8; 8] = *b"TRILAYST";

fn format() -> StateFormat<'static> {
    StateFormat::with_guid(MAGIC, "GUID")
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
    let (core, byte) = Simulation::deserialize_as(bytes, &format()).map_err(|e| match e {
        SimError::State(m) => m,
        other => other.to_string(),
    })?;
    let machine = MachineState::from_byte(byte)
        .filter(|m| {
            !matches!(
                m,
                MachineState::Start | MachineState::StepInProgress | MachineState::Fatal
            )
        })
        .ok_or_else(|| {
            format!("payload: machine state byte {byte} is not a state an FMU state is taken in")
        })?;
    let stepping = matches!(
        machine,
        MachineState::StepComplete
            | MachineState::StepFailed
            | MachineState::StepCanceled
            | MachineState::Terminated
    );
    let configuring = matches!(
        machine,
        MachineState::Instantiated | MachineState::InitializationMode
    );
    check_initialized(machine.name(), stepping, configuring, &core)?;
    Ok(Saved { machine, core })
}

/// The saved machine state must agree with the saved simulation: a stepping state (one
/// after initialization) needs an initialized simulation, a configuring one (before it)
/// must not have one. Shared by the FMI 2.0 and 3.0 FMU states.
pub(crate) fn check_initialized(
    state: &str,
    stepping: bool,
    configuring: bool,
    core: &Simulation,
) -> Result<(), String> {
    if stepping && !core.is_initialized() {
        return Err(format!(
            "payload: state {state} without an initialized simulation"
        ));
    }
    if configuring && core.is_initialized() {
        return Err(format!(
            "payload: state {state} with an initialized simulation"
        ));
    }
    Ok(())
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
    fn start_state_round_trips() {
        let d = start();
        let bytes = serialize(&d);
        let back = deserialize(&bytes).expect("round trip");
        assert_eq!(serialize(&back), bytes);
        assert_eq!(back.core.params(), d.core.params());
    }

    #[test]
    fn every_truncation_is_refused() {
        let bytes = serialize(&start());
        for n in 0..bytes.len() {
            assert!(deserialize(&bytes[..n]).is_err(), "prefix of {n} bytes");
        }
    }
}
