//! The byte format of a serialized FMU state (fmi2SerializeFMUstate /
//! fmi2DeSerializeFMUstate). Safe code. All numbers little-endian, floats as IEEE bits,
//! so bytes move between processes, instances and machines of this FMU unchanged.
//!
//! ```text
//! magic            8 bytes  "TRILAYST"
//! format version   u32      FORMAT_VERSION
//! GUID             u32 length + UTF-8 bytes   (must be this FMU's GUID)
//! payload length   u64
//! payload          machine state u8, start time f64, stop time (u8 flag, f64),
//!                  tolerance (u8 flag, f64), last successful time f64,
//!                  inputs 3 × f64, input slopes 3 × f64,
//!                  parameters: u32 count, then per parameter of the variable table a
//!                  type tag u8 (0 Real, 1 Integer, 2 Boolean) and 8 bytes,
//!                  simulation: u8 flag, then u64 length + Simulation::serialize bytes
//! checksum         u64      FNV-1a 64 of every byte before it
//! ```
//! Reading checks, in this order: length of the header, magic, version, GUID, payload
//! length against the byte count, checksum, then the payload field by field. Each
//! refusal says what was wrong.

use crate::model::Params;
use crate::simulation::Simulation;
use crate::variables::{variables, Slot};

use super::instance::Dynamic;
use super::state_machine::MachineState;

pub const MAGIC: [u8; 8] = *b"TRILAYST";
pub const FORMAT_VERSION: u32 = 1;

/// FNV-1a, 64 bit: written out here because it is five lines and needs no dependency.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

fn put_f64(out: &mut Vec<u8>, x: f64) {
    out.extend_from_slice(&x.to_bits().to_le_bytes());
}

fn put_opt(out: &mut Vec<u8>, x: Option<f64>) {
    out.push(u8::from(x.is_some()));
    put_f64(out, x.unwrap_or(0.0));
}

fn payload(d: &Dynamic) -> Vec<u8> {
    let mut p = Vec::with_capacity(1024);
    p.push(d.machine.to_byte());
    put_f64(&mut p, d.start_time);
    put_opt(&mut p, d.stop_time);
    put_opt(&mut p, d.tolerance);
    put_f64(&mut p, d.last_successful_time);
    for x in d.inputs.iter().chain(&d.slopes) {
        put_f64(&mut p, *x);
    }
    let params: Vec<&Slot> = variables()
        .iter()
        .map(|v| &v.slot)
        .filter(|s| {
            matches!(
                s,
                Slot::RealParam { .. } | Slot::IntParam { .. } | Slot::BoolParam { .. }
            )
        })
        .collect();
    p.extend_from_slice(&(params.len() as u32).to_le_bytes());
    for slot in params {
        match slot {
            Slot::RealParam { get, .. } => {
                p.push(0);
                put_f64(&mut p, get(&d.params));
            }
            Slot::IntParam { get, .. } => {
                p.push(1);
                p.extend_from_slice(&i64::from(get(&d.params)).to_le_bytes());
            }
            Slot::BoolParam { get, .. } => {
                p.push(2);
                p.extend_from_slice(&u64::from(get(&d.params)).to_le_bytes());
            }
            _ => {}
        }
    }
    match &d.sim {
        None => p.push(0),
        Some(sim) => {
            p.push(1);
            let mut bytes = Vec::new();
            sim.serialize(&mut bytes);
            p.extend_from_slice(&(bytes.len() as u64).to_le_bytes());
            p.extend_from_slice(&bytes);
        }
    }
    p
}

/// The complete serialized state.
pub fn serialize(d: &Dynamic) -> Vec<u8> {
    let guid = crate::variables::guid();
    let payload = payload(d);
    let mut out = Vec::with_capacity(payload.len() + 72);
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&payload);
    let sum = fnv1a64(&out);
    out.extend_from_slice(&sum.to_le_bytes());
    out
}

/// A cursor that refuses to read past the end, naming what it was reading.
struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        let end = self
            .pos
            .checked_add(n)
            .filter(|&e| e <= self.bytes.len())
            .ok_or_else(|| {
                format!(
                    "truncated: {} bytes, ended while reading {what} at byte {}",
                    self.bytes.len(),
                    self.pos
                )
            })?;
        let s = &self.bytes[self.pos..end];
        self.pos = end;
        Ok(s)
    }
    fn array<const N: usize>(&mut self, what: &str) -> Result<[u8; N], String> {
        let s = self.take(N, what)?;
        let mut a = [0u8; N];
        a.copy_from_slice(s);
        Ok(a)
    }
    fn u8(&mut self, what: &str) -> Result<u8, String> {
        Ok(self.array::<1>(what)?[0])
    }
    fn u32(&mut self, what: &str) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.array(what)?))
    }
    fn u64(&mut self, what: &str) -> Result<u64, String> {
        Ok(u64::from_le_bytes(self.array(what)?))
    }
    fn f64(&mut self, what: &str) -> Result<f64, String> {
        Ok(f64::from_bits(self.u64(what)?))
    }
    fn flag(&mut self, what: &str) -> Result<bool, String> {
        match self.u8(what)? {
            0 => Ok(false),
            1 => Ok(true),
            b => Err(format!("{what}: flag byte {b} is neither 0 nor 1")),
        }
    }
    fn opt(&mut self, what: &str) -> Result<Option<f64>, String> {
        let present = self.flag(what)?;
        let x = self.f64(what)?;
        Ok(present.then_some(x))
    }
}

/// Read serialized bytes back; `Err` says what was wrong with them.
pub fn deserialize(bytes: &[u8]) -> Result<Dynamic, String> {
    let mut r = Reader { bytes, pos: 0 };
    if bytes.is_empty() {
        return Err("empty: 0 bytes".into());
    }
    let magic = r.array::<8>("the magic number")?;
    if magic != MAGIC {
        return Err(format!(
            "bad magic number {:02x?}: not a serialized state of this FMU",
            magic
        ));
    }
    let version = r.u32("the format version")?;
    if version != FORMAT_VERSION {
        return Err(format!(
            "format version {version}, this FMU reads version {FORMAT_VERSION}"
        ));
    }
    let guid_len = r.u32("the GUID length")? as usize;
    let guid = r.take(guid_len, "the GUID")?;
    let expected = crate::variables::guid();
    if guid != expected.as_bytes() {
        return Err(format!(
            "GUID {} is not this FMU's GUID {expected}",
            String::from_utf8_lossy(guid)
        ));
    }
    let payload_len = r.u64("the payload length")?;
    let header_len = r.pos;
    let expected_total = (header_len as u64)
        .checked_add(payload_len)
        .and_then(|n| n.checked_add(8));
    if expected_total != Some(bytes.len() as u64) {
        return Err(format!(
            "length mismatch: the header announces {payload_len} payload bytes, so {} bytes in all, but {} were given",
            expected_total.map_or_else(|| "too many".to_string(), |n| n.to_string()),
            bytes.len()
        ));
    }
    let body_end = bytes.len() - 8;
    let stored = u64::from_le_bytes(
        bytes[body_end..]
            .try_into()
            .map_err(|_| "internal: checksum slice".to_string())?,
    );
    let computed = fnv1a64(&bytes[..body_end]);
    if stored != computed {
        return Err(format!(
            "checksum mismatch: stored {stored:016x}, computed {computed:016x} (the bytes were changed)"
        ));
    }
    let mut r = Reader {
        bytes: &bytes[header_len..body_end],
        pos: 0,
    };
    let d = read_payload(&mut r).map_err(|e| format!("payload: {e}"))?;
    if r.pos != r.bytes.len() {
        return Err(format!(
            "payload: {} bytes left over after the last field",
            r.bytes.len() - r.pos
        ));
    }
    Ok(d)
}

fn read_payload(r: &mut Reader) -> Result<Dynamic, String> {
    let b = r.u8("the machine state")?;
    let machine = MachineState::from_byte(b)
        .filter(|m| {
            !matches!(
                m,
                MachineState::Start | MachineState::StepInProgress | MachineState::Fatal
            )
        })
        .ok_or_else(|| format!("machine state byte {b} is not a state an FMU state is taken in"))?;
    let start_time = r.f64("the start time")?;
    let stop_time = r.opt("the stop time")?;
    let tolerance = r.opt("the tolerance")?;
    let last_successful_time = r.f64("the last successful time")?;
    let mut inputs = [0.0; 3];
    for x in &mut inputs {
        *x = r.f64("the inputs")?;
    }
    let mut slopes = [0.0; 3];
    for x in &mut slopes {
        *x = r.f64("the input slopes")?;
    }
    let mut params = Params::default();
    let count = r.u32("the parameter count")? as usize;
    let slots: Vec<(&str, &Slot)> = variables()
        .iter()
        .map(|v| (v.name.as_str(), &v.slot))
        .filter(|(_, s)| {
            matches!(
                s,
                Slot::RealParam { .. } | Slot::IntParam { .. } | Slot::BoolParam { .. }
            )
        })
        .collect();
    if count != slots.len() {
        return Err(format!("{count} parameters, this FMU has {}", slots.len()));
    }
    for (name, slot) in slots {
        let tag = r.u8(name)?;
        let raw = r.u64(name)?;
        match (slot, tag) {
            (Slot::RealParam { set, .. }, 0) => set(&mut params, f64::from_bits(raw)),
            (Slot::IntParam { set, .. }, 1) => {
                let v = i32::try_from(raw as i64)
                    .map_err(|_| format!("parameter {name}: {} is no fmi2Integer", raw as i64))?;
                set(&mut params, v);
            }
            (Slot::BoolParam { set, .. }, 2) => set(&mut params, raw != 0),
            _ => return Err(format!("parameter {name}: type tag {tag} does not fit")),
        }
    }
    let sim = if r.flag("the simulation flag")? {
        let len = r.u64("the simulation length")?;
        let len = usize::try_from(len).map_err(|_| format!("simulation length {len}"))?;
        let bytes = r.take(len, "the simulation")?;
        Some(Simulation::deserialize(bytes).map_err(|e| e.to_string())?)
    } else {
        None
    };
    if let Some(sim) = &sim {
        if *sim.params() != params {
            return Err("the parameters disagree with the simulation's".into());
        }
    }
    if sim.is_none()
        && matches!(
            machine,
            MachineState::StepComplete
                | MachineState::StepFailed
                | MachineState::StepCanceled
                | MachineState::Terminated
        )
    {
        return Err(format!("state {} without a simulation", machine.name()));
    }
    Ok(Dynamic {
        machine,
        params,
        tolerance,
        start_time,
        stop_time,
        inputs,
        slopes,
        sim,
        last_successful_time,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a64_known_values() {
        // Reference values of the FNV-1a 64-bit test suite.
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn start_state_round_trips() {
        let d = Dynamic::start();
        let bytes = serialize(&d);
        let back = deserialize(&bytes).expect("round trip");
        assert_eq!(serialize(&back), bytes);
        assert_eq!(back.params, d.params);
    }

    #[test]
    fn every_truncation_is_refused() {
        let bytes = serialize(&Dynamic::start());
        for n in 0..bytes.len() {
            assert!(deserialize(&bytes[..n]).is_err(), "prefix of {n} bytes");
        }
    }
}
