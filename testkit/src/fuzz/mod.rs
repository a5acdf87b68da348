//! The fuzz harnesses, shared by the libFuzzer targets (`fuzz/fuzz_targets/*.rs`, run by
//! hand with `cargo +nightly fuzz run <target>`) and the stable replay of the committed
//! corpora (`tests/reliability/fuzz_corpus.rs`). Both call the same functions here, and
//! these call the FMU only through its C ABI, as an importer would.
//!
//! A finding is a panic of the harness (an assertion below) or of the FMU (libFuzzer's
//! panic hook aborts on any panic, even one the FMU's boundary would catch), a sanitizer
//! report (ASan: invalid access, leak), or a timeout.
//!
//! - [`fmu_state`]: fmi2DeSerializeFMUstate of arbitrary bytes — raw, a mutated real state
//!   with its length and checksum fixed up (so the payload parser is reached), or an
//!   arbitrary payload in a valid frame. It must answer OK or Error (with a log line);
//!   an accepted state must not crash anything; afterwards the instance must continue
//!   bit for bit from a state saved before.
//! - [`call_sequence`]: the input is a program of FMI calls with arguments (opcodes
//!   in `op_one`); every call must return a status below fmi2Fatal, every fmi2Error on a live
//!   instance with a logger must be explained by a log line, every logger call must keep
//!   the logger contract, and nothing may leak.
use std::ffi::CStr;
use std::ptr::null_mut;

use crate::abi2::fmi2Status::{self, *};
use crate::abi2::*;
pub use crate::fmi::{bits, guid, output_vrs, Fmu};
use trilayer_fmu::fnv::fnv1a64;
use trilayer_fmu::variables::{variables, Start};

// ---- target (a): DeSerializeFMUstate of arbitrary bytes -------------------------------------

/// Length of the frame before the payload: magic, version, GUID length, GUID, payload length.
fn header_len() -> usize {
    8 + 4 + 4 + trilayer_fmu::variables::guid().len() + 8
}

/// Rewrite the payload length and the checksum of `bytes` so that only the payload's own
/// checks can refuse it. Too short a buffer is left as it is.
pub fn fix_frame(bytes: &mut [u8]) {
    let h = header_len();
    if bytes.len() < h + 8 {
        return;
    }
    let payload = (bytes.len() - h - 8) as u64;
    bytes[h - 8..h].copy_from_slice(&payload.to_le_bytes());
    let end = bytes.len() - 8;
    let sum = fnv1a64(&bytes[..end]);
    bytes[end..].copy_from_slice(&sum.to_le_bytes());
}

/// A valid frame (magic, version, GUID, length, checksum) around `payload`.
pub fn frame(good: &[u8], payload: &[u8]) -> Vec<u8> {
    let h = header_len();
    let mut out = good[..h.min(good.len())].to_vec();
    out.extend_from_slice(payload);
    out.extend_from_slice(&[0; 8]);
    fix_frame(&mut out);
    out
}

/// The bytes to deserialize, chosen by `data[0]`.
fn candidate(good: &[u8], data: &[u8]) -> Vec<u8> {
    let Some((&mode, rest)) = data.split_first() else {
        return Vec::new();
    };
    match mode % 4 {
        // Raw bytes: the frame checks must refuse them.
        0 => rest.to_vec(),
        // A real state with byte edits (offset u16, xor u8)* and a length change, then
        // the frame fixed up so the payload parser sees the edits.
        1 | 2 => {
            let mut bytes = good.to_vec();
            let mut edits = rest.chunks_exact(3);
            for e in edits.by_ref() {
                let at = usize::from(u16::from_le_bytes([e[0], e[1]]));
                if at < bytes.len() {
                    bytes[at] ^= e[2];
                } else if at % 2 == 0 {
                    bytes.truncate(at % (bytes.len() + 1));
                } else {
                    bytes.extend(std::iter::repeat_n(e[2], at % 64));
                }
            }
            if mode % 4 == 1 {
                fix_frame(&mut bytes);
            }
            bytes
        }
        // An arbitrary payload in a valid frame.
        _ => frame(good, rest),
    }
}

/// A real state (after one 1 ms step from rest) as bytes, and the outputs one more 1 ms
/// step from it gives: computed once, then every input starts from them.
fn good_state() -> &'static (Vec<u8>, Vec<u64>) {
    static GOOD: std::sync::OnceLock<(Vec<u8>, Vec<u64>)> = std::sync::OnceLock::new();
    GOOD.get_or_init(|| {
        let f = Fmu::new("fuzz");
        assert!(!f.c.is_null(), "instantiate");
        assert_eq!(f.try_init(), fmi2OK);
        assert_eq!(f.do_step(0.0, 1e-3), fmi2OK);
        let mut saved = null_mut();
        assert_eq!(f.get_state_into(&mut saved), fmi2OK);
        let good = f.try_serialize(saved).expect("serialize a real state");
        assert_eq!(f.free_state(&mut saved), fmi2OK);
        assert_eq!(f.do_step(1e-3, 1e-3), fmi2OK);
        (good, bits(&f.get_real(&output_vrs()).1))
    })
}

/// Target (a). See the module documentation.
pub fn fmu_state(data: &[u8]) {
    let (good, reference) = good_state();
    let f = Fmu::new("fuzz");
    assert!(!f.c.is_null(), "instantiate");
    let mut saved = null_mut();
    assert_eq!(f.deserialize(good, &mut saved), fmi2OK);
    assert_eq!(f.set_state(saved), fmi2OK);

    let bytes = candidate(good, data);
    // Into a fresh handle (NULL) or over an existing one, by the low bit of the length.
    let mut st = if bytes.len().is_multiple_of(2) {
        null_mut()
    } else {
        let mut s = null_mut();
        assert_eq!(f.get_state_into(&mut s), fmi2OK);
        s
    };
    let before = f.log.count();
    let status = f.deserialize(&bytes, &mut st);
    match status {
        fmi2OK => {
            assert!(!st.is_null());
            // Whatever was accepted must be safe to use: restore it and drive it.
            assert_eq!(f.set_state(st), fmi2OK);
            let t = f.time().unwrap_or(0.0);
            for s in [
                f.do_step(t, 1e-3),
                f.get_real(&output_vrs()).0,
                f.try_serialize(st).map_or(fmi2Error, |_| fmi2OK),
            ] {
                assert!(s < fmi2Fatal, "an accepted state led to {s:?}");
            }
        }
        fmi2Error => {
            assert!(f.log.count() > before, "fmi2Error without a log line");
            let last = f.last_message();
            assert!(
                last.starts_with("fmi2DeSerializeFMUstate: serialized state refused: "),
                "{last}"
            );
        }
        s => panic!("fmi2DeSerializeFMUstate returned {s:?}"),
    }
    f.check_log("fmu_state");
    // The instance works on: the saved state continues bit for bit.
    assert_eq!(f.set_state(saved), fmi2OK);
    assert_eq!(f.do_step(1e-3, 1e-3), fmi2OK);
    assert_eq!(&bits(&f.get_real(&output_vrs()).1), reference);
    assert_eq!(f.free_state(&mut st), fmi2OK);
    assert_eq!(f.free_state(&mut saved), fmi2OK);
}

// ---- target (b): a program of FMI calls ----------------------------------------------------

/// The input, read front to back; reads past the end give zeros (and end the program).
struct Bytes<'a> {
    data: &'a [u8],
    pos: usize,
}

impl Bytes<'_> {
    fn done(&self) -> bool {
        self.pos >= self.data.len()
    }
    fn u8(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        b
    }
    fn u16(&mut self) -> u16 {
        u16::from_le_bytes([self.u8(), self.u8()])
    }
    fn u64(&mut self) -> u64 {
        let mut w = [0u8; 8];
        for b in &mut w {
            *b = self.u8();
        }
        u64::from_le_bytes(w)
    }
    fn f64_raw(&mut self) -> f64 {
        f64::from_bits(self.u64())
    }
}

const INTERESTING: [f64; 12] = [
    0.0,
    1.0,
    -1.0,
    0.5,
    1.5,
    10.0,
    -10.0,
    1e-12,
    1e12,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
];
const FACTORS: [f64; 8] = [0.0, -1.0, 0.5, 0.9, 1.1, 2.0, 10.0, 1e-3];
const INTEGERS: [i32; 10] = [0, 1, 2, 3, 5, 10, -1, 101, i32::MAX, i32::MIN];
/// Communication step sizes: small enough that a step's work stays small, plus the
/// invalid ones. Work per step is bounded anyway by the FMU's step-count limit.
const STEPS: [f64; 12] = [
    1e-9,
    1e-6,
    1e-4,
    1e-3,
    1e-3,
    1e-2,
    0.05,
    0.0,
    -1e-3,
    f64::NAN,
    f64::INFINITY,
    -0.0,
];

/// A value reference: mostly a table entry, sometimes just past it or far out.
fn value_ref(b: &mut Bytes) -> u32 {
    let r = b.u16();
    let n = variables().len() as u32;
    if r & 0x8000 != 0 {
        0xffff_0000 | u32::from(r)
    } else {
        u32::from(r) % (n + 3)
    }
}

fn start_of(vr: u32) -> f64 {
    match variables().get(vr as usize).and_then(|v| v.start) {
        Some(Start::Real(x)) => x,
        _ => 1.0,
    }
}

fn real_value(b: &mut Bytes, vr: u32) -> f64 {
    let tag = b.u8();
    match tag % 16 {
        k @ 0..=11 => INTERESTING[usize::from(k)],
        12 => b.f64_raw(),
        _ => start_of(vr) * FACTORS[usize::from(tag / 16) % FACTORS.len()],
    }
}

/// Up to 4 state handles; freed at the end through a live instance.
const STATES: usize = 4;

struct Machine {
    fmus: [Fmu; 2],
    states: [fmi2FMUstate; STATES],
    buffer: Vec<u8>,
    steps: u32,
}

/// Every call's checks: below fatal, and an error on a live, logging instance is logged.
fn checked(f: &Fmu, what: &str, call: impl FnOnce() -> fmi2Status) -> fmi2Status {
    let before = f.log.count();
    let s = call();
    assert!(s < fmi2Fatal, "{what} returned {s:?}");
    if s == fmi2Error && !f.c.is_null() && f.logs {
        assert!(
            f.log.count() > before,
            "{what}: fmi2Error without a log line"
        );
    }
    f.check_log(what);
    s
}

/// At most this many FMI calls per input, and this many fmi2DoStep.
const MAX_OPS: usize = 200;
const MAX_STEPS: u32 = 12;

/// Target (b). See the module documentation and the opcode list in the body.
pub fn call_sequence(data: &[u8]) {
    let mut m = Machine {
        fmus: [Fmu::null(), Fmu::null()],
        states: [null_mut(); STATES],
        buffer: Vec::new(),
        steps: 0,
    };
    let mut b = Bytes { data, pos: 0 };
    let mut ops = 0;
    while !b.done() && ops < MAX_OPS {
        ops += 1;
        let op = b.u8();
        let slot = usize::from(op >> 7);
        op_one(&mut m, &mut b, op & 0x7f, slot);
    }
    // Clean up through any live instance (a fresh one if none is), so nothing leaks.
    let keeper = m.fmus.iter().position(|f| !f.c.is_null());
    let fresh;
    let f = match keeper {
        Some(k) => &m.fmus[k],
        None => {
            fresh = Fmu::new("fuzz");
            &fresh
        }
    };
    for st in &mut m.states {
        let s = f.free_state(st);
        assert_eq!(s, fmi2OK, "free state at the end");
    }
}

fn op_one(m: &mut Machine, b: &mut Bytes, op: u8, slot: usize) {
    let c = m.fmus[slot].c;
    let k = usize::from(b.u8()) % STATES;
    match op % 32 {
        // fmi2Instantiate with good or bad arguments (replaces the slot's instance).
        0 => {
            let v = b.u8();
            let name: &CStr = match v % 4 {
                0 | 1 => c"fuzz",
                2 => c"",
                _ => c"name with # and %s",
            };
            let ty = match (v >> 2) % 4 {
                0 => fmi2ModelExchange,
                3 => fmi2Type(i32::from(b.u8()) - 128),
                _ => fmi2CoSimulation,
            };
            let g = if (v >> 4).is_multiple_of(8) {
                c"{00000000-0000-0000-0000-000000000000}".to_owned()
            } else {
                guid()
            };
            let with_cb = (v >> 7) == 0 || b.u8().is_multiple_of(2);
            let with_logger = !b.u8().is_multiple_of(4);
            // The old instance is freed first (Drop), as an importer frees before reuse.
            m.fmus[slot] = Fmu::null();
            m.fmus[slot] = Fmu::with(name, ty, &g, with_cb, with_logger);
        }
        1 => m.fmus[slot] = Fmu::null(),
        2 => {
            let tol_on = b.u8();
            let tol = real_value(b, 0);
            let start = real_value(b, 0);
            let stop_on = b.u8();
            let stop = real_value(b, 0);
            checked(&m.fmus[slot], "fmi2SetupExperiment", || {
                // SAFETY: `c` is a live instance or NULL.
                unsafe {
                    fmi2SetupExperiment(
                        c,
                        i32::from(tol_on % 2),
                        tol,
                        start,
                        i32::from(stop_on % 2),
                        stop,
                    )
                }
            });
        }
        // SAFETY (3..=6): `c` is a live instance or NULL.
        3 => {
            checked(&m.fmus[slot], "enter", || unsafe {
                fmi2EnterInitializationMode(c)
            });
        }
        4 => {
            checked(&m.fmus[slot], "exit", || unsafe {
                fmi2ExitInitializationMode(c)
            });
        }
        5 => {
            checked(&m.fmus[slot], "terminate", || unsafe { fmi2Terminate(c) });
        }
        6 => {
            checked(&m.fmus[slot], "reset", || unsafe { fmi2Reset(c) });
        }
        7 | 8 => {
            let n = usize::from(b.u8() % 4);
            let vrs: Vec<u32> = (0..n).map(|_| value_ref(b)).collect();
            let vals: Vec<f64> = vrs.iter().map(|&vr| real_value(b, vr)).collect();
            checked(&m.fmus[slot], "fmi2SetReal", || {
                // SAFETY: both arrays hold n elements.
                unsafe { fmi2SetReal(c, vrs.as_ptr(), n, vals.as_ptr()) }
            });
        }
        9 => {
            let n = usize::from(b.u8() % 3);
            let vrs: Vec<u32> = (0..n).map(|_| value_ref(b)).collect();
            let vals: Vec<i32> = (0..n).map(|_| INTEGERS[usize::from(b.u8()) % 10]).collect();
            checked(&m.fmus[slot], "fmi2SetInteger", || {
                // SAFETY: both arrays hold n elements.
                unsafe { fmi2SetInteger(c, vrs.as_ptr(), n, vals.as_ptr()) }
            });
        }
        10 => {
            let n = usize::from(b.u8() % 3);
            let vrs: Vec<u32> = (0..n).map(|_| value_ref(b)).collect();
            let vals: Vec<i32> = (0..n).map(|_| i32::from(b.u8() as i8)).collect();
            checked(&m.fmus[slot], "fmi2SetBoolean", || {
                // SAFETY: both arrays hold n elements.
                unsafe { fmi2SetBoolean(c, vrs.as_ptr(), n, vals.as_ptr()) }
            });
        }
        11 => {
            let n = usize::from(b.u8() % 8);
            let vrs: Vec<u32> = (0..n).map(|_| value_ref(b)).collect();
            let mut out = vec![0.0; n];
            let mut ints = vec![0; n];
            let kind = b.u8() % 4;
            checked(&m.fmus[slot], "fmi2Get*", || {
                // SAFETY: every array holds n elements (strings: n pointers).
                unsafe {
                    match kind {
                        0 => fmi2GetReal(c, vrs.as_ptr(), n, out.as_mut_ptr()),
                        1 => fmi2GetInteger(c, vrs.as_ptr(), n, ints.as_mut_ptr()),
                        2 => fmi2GetBoolean(c, vrs.as_ptr(), n, ints.as_mut_ptr()),
                        _ => {
                            let mut strs = vec![std::ptr::null(); n];
                            fmi2GetString(c, vrs.as_ptr(), n, strs.as_mut_ptr())
                        }
                    }
                }
            });
        }
        12..=15 => {
            if m.steps >= MAX_STEPS {
                return;
            }
            m.steps += 1;
            let f = &m.fmus[slot];
            let t = f.time().unwrap_or(0.0);
            let tag = b.u8();
            let current = match tag % 8 {
                0..=4 => t,
                5 => t * (1.0 + 1e-15) + 1e-17,
                6 => t + 0.5,
                _ => b.f64_raw(),
            };
            let h = STEPS[usize::from(tag / 8) % STEPS.len()];
            checked(f, "fmi2DoStep", || f.do_step(current, h));
        }
        16 => {
            let f = &m.fmus[slot];
            let st = &mut m.states[k];
            checked(f, "fmi2GetFMUstate", || f.get_state_into(st));
        }
        17 => {
            let f = &m.fmus[slot];
            let st = m.states[k];
            checked(f, "fmi2SetFMUstate", || f.set_state(st));
        }
        18 => {
            let f = &m.fmus[slot];
            let st = &mut m.states[k];
            checked(f, "fmi2FreeFMUstate", || f.free_state(st));
        }
        19 => {
            let f = &m.fmus[slot];
            let st = m.states[k];
            if let Some(bytes) = f.try_serialize(st) {
                m.buffer = bytes;
            }
            f.check_log("serialize");
        }
        20 => {
            // Mutate the buffer: xor a byte, truncate, or fix the frame up.
            let at = usize::from(b.u16());
            let x = b.u8();
            match x % 4 {
                0 => m.buffer.truncate(at % (m.buffer.len() + 1)),
                1 => fix_frame(&mut m.buffer),
                _ => {
                    if let Some(byte) = m.buffer.get_mut(at) {
                        *byte ^= x;
                    }
                }
            }
        }
        21 => {
            let f = &m.fmus[slot];
            let st = &mut m.states[k];
            let bytes = &m.buffer;
            checked(f, "fmi2DeSerializeFMUstate", || f.deserialize(bytes, st));
        }
        22 => {
            let vr = value_ref(b);
            let order = INTEGERS[usize::from(b.u8()) % 10];
            let x = real_value(b, 0);
            checked(&m.fmus[slot], "fmi2SetRealInputDerivatives", || {
                // SAFETY: the three arrays hold one element each.
                unsafe { fmi2SetRealInputDerivatives(c, &vr, 1, &order, &x) }
            });
        }
        23 => {
            let kind = fmi2StatusKind(i32::from(b.u8() % 6) - 1);
            let which = b.u8() % 5;
            checked(&m.fmus[slot], "fmi2Get*Status", || {
                let (mut s, mut r, mut i, mut p) = (fmi2OK, 0.0, 0, std::ptr::null());
                // SAFETY: every output is a writable local.
                unsafe {
                    match which {
                        0 => fmi2GetStatus(c, kind, &mut s),
                        1 => fmi2GetRealStatus(c, kind, &mut r),
                        2 => fmi2GetIntegerStatus(c, kind, &mut i),
                        3 => fmi2GetBooleanStatus(c, kind, &mut i),
                        _ => fmi2GetStringStatus(c, kind, &mut p),
                    }
                }
            });
        }
        24 => {
            let on = i32::from(b.u8() % 2);
            let n = usize::from(b.u8() % 3);
            let names = [c"logSolver", c"logStatusWarning", c"logNothing"];
            let cats: Vec<fmi2String> = (0..n)
                .map(|_| names[usize::from(b.u8()) % 3].as_ptr())
                .collect();
            checked(&m.fmus[slot], "fmi2SetDebugLogging", || {
                // SAFETY: `cats` holds n NUL-terminated strings.
                unsafe { fmi2SetDebugLogging(c, on, n, cats.as_ptr()) }
            });
        }
        25 => {
            let which = b.u8() % 3;
            checked(&m.fmus[slot], "not provided", || {
                let mut out = 0.0;
                // SAFETY: arrays of one element; these functions read none of them.
                unsafe {
                    match which {
                        0 => fmi2CancelStep(c),
                        1 => fmi2GetDirectionalDerivative(c, &0, 1, &0, 1, &1.0, &mut out),
                        _ => fmi2GetRealOutputDerivatives(c, &0, 1, &1, &mut out),
                    }
                }
            });
        }
        // NULL where a pointer is needed (nvr > 0), and NULL with nvr = 0.
        26..=31 => {
            let n = usize::from(b.u8() % 3);
            let which = b.u8() % 10;
            let f = &m.fmus[slot];
            checked(f, "NULL arguments", || {
                // SAFETY: NULL pointers only (the FMU must refuse them for n > 0 and read
                // nothing for n = 0), or writable locals.
                unsafe {
                    match which {
                        0 => fmi2GetReal(c, std::ptr::null(), n, null_mut()),
                        1 => fmi2SetReal(c, std::ptr::null(), n, std::ptr::null()),
                        2 => fmi2GetInteger(c, &0, 1, null_mut()),
                        3 => fmi2SetBoolean(c, std::ptr::null(), n, std::ptr::null()),
                        4 => fmi2GetFMUstate(c, null_mut()),
                        5 => fmi2FreeFMUstate(c, null_mut()),
                        6 => fmi2SerializedFMUstateSize(c, m.states[k], null_mut()),
                        7 => fmi2DeSerializeFMUstate(c, std::ptr::null(), n, &mut m.states[k]),
                        8 => fmi2GetRealStatus(c, fmi2LastSuccessfulTime, null_mut()),
                        _ => fmi2SetDebugLogging(c, fmi2True, n, std::ptr::null()),
                    }
                }
            });
        }
        _ => {}
    }
}
