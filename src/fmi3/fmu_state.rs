//! The byte format of a serialized FMI 3.0 FMU state. Safe code.
//!
//! The payload is the FMI 2.0 FMU's serialized state (`fmi2/fmu_state.rs`: parameters,
//! experiment, inputs, the simulation), wrapped with its own magic and token, so that an
//! FMI 2.0 state is refused by the FMI 3.0 FMU and the other way round, and with the
//! FMI 3.0 machine state. Little-endian throughout:
//!
//! ```text
//! magic            8 bytes  "TRILAY3S"
//! format version   u32      FORMAT_VERSION
//! token            u32 length + UTF-8 bytes   (must be STATE_TOKEN_PREFIX + the token)
//! machine state    u8       (state_machine.rs)
//! payload length   u64
//! payload          the FMI 2.0 serialized state
//! checksum         u64      FNV-1a 64 of every byte before it
//! ```

use crate::fmi2::fmu_state::{deserialize as read_payload, fnv1a64, serialize as payload};

use super::instance::{instantiation_token, Snapshot};
use super::state_machine::MachineState;

pub const MAGIC: [u8; 8] = *b"TRILAY3S";
pub const FORMAT_VERSION: u32 = 1;
/// Prefixed to the instantiation token: the state's token differs from the FMI 2.0 one.
pub const STATE_TOKEN_PREFIX: &str = "fmi3:";

fn token() -> String {
    format!("{STATE_TOKEN_PREFIX}{}", instantiation_token())
}

pub fn serialize(s: &Snapshot) -> Vec<u8> {
    let token = token();
    let payload = payload(&s.d);
    let mut out = Vec::with_capacity(payload.len() + 80);
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(token.len() as u32).to_le_bytes());
    out.extend_from_slice(token.as_bytes());
    out.push(s.machine.to_byte());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&payload);
    let sum = fnv1a64(&out);
    out.extend_from_slice(&sum.to_le_bytes());
    out
}

fn take<'a>(bytes: &'a [u8], pos: &mut usize, n: usize, what: &str) -> Result<&'a [u8], String> {
    let end = pos
        .checked_add(n)
        .filter(|&e| e <= bytes.len())
        .ok_or_else(|| format!("truncated: {} bytes end inside {what}", bytes.len()))?;
    let s = &bytes[*pos..end];
    *pos = end;
    Ok(s)
}

fn word<const N: usize>(bytes: &[u8], pos: &mut usize, what: &str) -> Result<[u8; N], String> {
    let s = take(bytes, pos, N, what)?;
    let mut a = [0; N];
    a.copy_from_slice(s);
    Ok(a)
}

/// Read serialized bytes back; each refusal says what was wrong.
pub fn deserialize(bytes: &[u8]) -> Result<Snapshot, String> {
    if bytes.is_empty() {
        return Err("empty: 0 bytes".into());
    }
    let mut pos = 0;
    let magic = word::<8>(bytes, &mut pos, "the magic number")?;
    if magic == crate::fmi2::fmu_state::MAGIC {
        return Err("this is an FMU state of the FMI 2.0 FMU, not of this FMI 3.0 FMU".into());
    }
    if magic != MAGIC {
        return Err(format!(
            "bad magic number {magic:02x?}: not a serialized state of this FMU"
        ));
    }
    let version = u32::from_le_bytes(word(bytes, &mut pos, "the format version")?);
    if version != FORMAT_VERSION {
        return Err(format!(
            "format version {version}, this FMU reads version {FORMAT_VERSION}"
        ));
    }
    let n = u32::from_le_bytes(word(bytes, &mut pos, "the token length")?) as usize;
    let got = take(bytes, &mut pos, n, "the token")?;
    let expected = token();
    if got != expected.as_bytes() {
        return Err(format!(
            "token {} is not this FMU's {expected}",
            String::from_utf8_lossy(got)
        ));
    }
    let [m] = word::<1>(bytes, &mut pos, "the machine state")?;
    let machine = MachineState::from_byte(m)
        .filter(|s| !matches!(s, MachineState::Start | MachineState::Fatal))
        .ok_or_else(|| format!("machine state {m} is not a state an FMU state can hold"))?;
    let len = u64::from_le_bytes(word(bytes, &mut pos, "the payload length")?);
    let total = (pos as u64).checked_add(len).and_then(|t| t.checked_add(8));
    if total != Some(bytes.len() as u64) {
        return Err(format!(
            "length mismatch: the header announces {len} payload bytes, so {} bytes in all, but {} were given",
            total.map_or_else(|| "too many".to_string(), |t| t.to_string()),
            bytes.len()
        ));
    }
    let body_end = bytes.len() - 8;
    let mut sum = [0; 8];
    sum.copy_from_slice(&bytes[body_end..]);
    if u64::from_le_bytes(sum) != fnv1a64(&bytes[..body_end]) {
        return Err("checksum mismatch: the bytes were changed or truncated".into());
    }
    let d = read_payload(&bytes[pos..body_end]).map_err(|e| format!("payload: {e}"))?;
    Ok(Snapshot { machine, d })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi2::instance::Dynamic;

    fn start() -> Snapshot {
        Snapshot {
            machine: MachineState::Instantiated,
            d: Dynamic::start(),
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
    fn an_fmi2_state_is_refused_by_name() {
        let fmi2 = crate::fmi2::fmu_state::serialize(&Dynamic::start());
        let e = deserialize(&fmi2).err().unwrap_or_default();
        assert!(e.contains("FMI 2.0 FMU"), "{e}");
        let fmi3 = serialize(&start());
        assert!(crate::fmi2::fmu_state::deserialize(&fmi3).is_err());
    }
}
