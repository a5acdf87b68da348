//! Replays the committed fuzz corpora (fuzz/corpus/<target>/*) through the same harness
//! functions the libFuzzer targets call (testkit/src/fuzz/), on stable Rust: every input that
//! was ever interesting to the fuzzer, and every regression found by it, stays a test.
//!
//! `write_seed_corpus` (ignored) wrote the hand-made seeds `seed_*`; the other files are
//! the fuzzer's minimized corpus (see docs/reliability.md for the commands).

use trilayer_testkit::fuzz as harness;

use std::fs;
use std::path::PathBuf;

fn corpus(target: &str) -> Vec<(String, Vec<u8>)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/corpus")
        .join(target);
    let mut files: Vec<(String, Vec<u8>)> = fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(Result::ok)
        .filter(|e| e.path().is_file())
        .map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            let bytes = fs::read(e.path()).unwrap_or_else(|err| panic!("{name}: {err}"));
            (name, bytes)
        })
        .collect();
    files.sort();
    files
}

fn replay(target: &str, run: fn(&[u8])) {
    let files = corpus(target);
    assert!(
        files.len() >= 5,
        "{target}: only {} corpus files",
        files.len()
    );
    for (name, bytes) in files {
        // A failing input names itself: a panic inside `run` carries this context.
        let result = std::panic::catch_unwind(|| run(&bytes));
        assert!(result.is_ok(), "{target}: corpus file {name} fails");
    }
}

#[test]
fn fmu_state_corpus_replays_clean() {
    replay("fmu_state", harness::fmu_state);
}

#[test]
fn call_sequence_corpus_replays_clean() {
    replay("call_sequence", harness::call_sequence);
}

// ---- the hand-made seeds ------------------------------------------------------------------

/// A call-sequence program, op by op: `[op | slot << 7, state slot, arguments...]`
/// (encoding in testkit/src/fuzz/mod.rs, `op_one`).
fn program(ops: &[&[u8]]) -> Vec<u8> {
    ops.concat()
}

const INSTANTIATE: &[u8] = &[0, 0, 0x14, 1];
const SETUP: &[u8] = &[2, 0, 0, 0, 0, 0, 0];
const ENTER: &[u8] = &[3, 0];
const EXIT: &[u8] = &[4, 0];
const U_ONE: &[u8] = &[7, 0, 1, 0, 0, 1];
const STEP_1MS: &[u8] = &[12, 0, 24];
const STEP_10MS: &[u8] = &[12, 0, 40];
const GET_OUTPUTS: &[u8] = &[11, 0, 4, 3, 0, 4, 0, 5, 0, 6, 0, 0];
const GET_STATE: &[u8] = &[16, 0];
const SERIALIZE: &[u8] = &[19, 0];
const DESERIALIZE_1: &[u8] = &[21, 1];
const SET_STATE_1: &[u8] = &[17, 1];
const TERMINATE: &[u8] = &[5, 0];
const RESET: &[u8] = &[6, 0];
const FREE: &[u8] = &[1, 0];

#[test]
#[ignore = "writes fuzz/corpus/*/seed_*: run by hand when the harness encoding changes"]
fn write_seed_corpus() {
    let vr = |name: &str| trilayer_fmu::variables::by_name(name).map(|v| v.vr);
    assert_eq!(
        (vr("U"), vr("i"), vr("n"), vr("b"), vr("h_P")),
        (Some(0), Some(3), Some(51), Some(53), Some(54))
    );
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus");
    let write = |target: &str, name: &str, bytes: &[u8]| {
        let dir = root.join(target);
        fs::create_dir_all(&dir).expect("corpus dir");
        fs::write(dir.join(format!("seed_{name}")), bytes).expect("write seed");
    };

    let lifecycle = program(&[
        INSTANTIATE,
        SETUP,
        ENTER,
        U_ONE,
        EXIT,
        STEP_1MS,
        GET_OUTPUTS,
        GET_STATE,
        SERIALIZE,
        DESERIALIZE_1,
        STEP_10MS,
        SET_STATE_1,
        STEP_10MS,
        TERMINATE,
        RESET,
        FREE,
    ]);
    write("call_sequence", "lifecycle", &lifecycle);
    let params = program(&[
        INSTANTIATE,
        &[9, 0, 1, 51, 0, 1],          // n (vr 51) := 1
        &[7, 0, 1, 53, 0, 0x6d],       // b (vr 53) := start * 10
        &[7, 0, 2, 54, 0, 0, 0, 9, 1], // h_P := NaN, U := 1
        SETUP,
        ENTER,
        EXIT,
        STEP_1MS,
        GET_OUTPUTS,
    ]);
    write("call_sequence", "parameters", &params);
    let misuse = program(&[
        STEP_1MS,
        INSTANTIATE,
        STEP_1MS,
        EXIT,
        ENTER,
        ENTER,
        EXIT,
        &[12, 0, 6 + 8 * 7], // current far off, h = 0
        &[26, 0, 2, 0],
        &[27, 0, 2, 4],
        &[23, 0, 3, 1],
        TERMINATE,
        STEP_1MS,
        &[25, 0, 1],
        FREE,
        FREE,
    ]);
    write("call_sequence", "misuse", &misuse);
    let bad_state = program(&[
        INSTANTIATE,
        SETUP,
        ENTER,
        EXIT,
        STEP_1MS,
        GET_STATE,
        SERIALIZE,
        &[20, 0, 0x60, 0, 2],
        DESERIALIZE_1,
        &[20, 0, 0, 0, 1],
        DESERIALIZE_1,
        SET_STATE_1,
        STEP_1MS,
        &[20, 0, 0x30, 0, 0],
        DESERIALIZE_1,
    ]);
    write("call_sequence", "bad_state", &bad_state);
    let two = program(&[
        INSTANTIATE,
        &[0x80, 0, 0x14, 1],
        SETUP,
        &[0x82, 0, 1, 7, 0, 1, 5],
        ENTER,
        &[0x83, 0],
        EXIT,
        &[0x84, 0],
        STEP_1MS,
        &[0x8c, 0, 24],
        &[0x90, 2],
        &[17, 2],
        &[24, 0, 1, 2, 0, 1],
        STEP_10MS,
    ]);
    write("call_sequence", "two_instances", &two);

    // fmu_state: raw, mutated (fixed frame), mutated (broken frame), framed payload.
    let good = {
        let f = harness::Fmu::new("fuzz");
        assert_eq!(f.try_init(), harness_ok());
        assert_eq!(f.do_step(0.0, 1e-3), harness_ok());
        let mut st = std::ptr::null_mut();
        assert_eq!(f.get_state_into(&mut st), harness_ok());
        let bytes = f.try_serialize(st).expect("serialize");
        assert_eq!(f.free_state(&mut st), harness_ok());
        bytes
    };
    let mut raw = vec![0u8];
    raw.extend_from_slice(&good);
    write("fmu_state", "raw_good", &raw);
    write("fmu_state", "raw_empty", &[0]);
    write(
        "fmu_state",
        "raw_magic",
        &[0, b'T', b'R', b'I', b'L', b'A', b'Y', b'S', b'T'],
    );
    write("fmu_state", "fixed_unchanged", &[1]);
    // Byte edits just after the header (machine state, times) and deep in the payload.
    write("fmu_state", "fixed_machine", &[1, 62, 0, 0x07]);
    write(
        "fmu_state",
        "fixed_deep",
        &[1, 0x00, 0x02, 0x40, 0x80, 0x03, 0x01],
    );
    write("fmu_state", "broken_frame", &[2, 70, 0, 0xff]);
    let mut framed = vec![3u8];
    let h = 8 + 4 + 4 + trilayer_fmu::variables::guid().len() + 8;
    framed.extend_from_slice(&good[h..good.len() - 8]);
    write("fmu_state", "framed_payload", &framed);
    write("fmu_state", "framed_short", &framed[..40]);
}

fn harness_ok() -> trilayer_testkit::abi2::fmi2Status {
    trilayer_testkit::abi2::fmi2Status::fmi2OK
}
