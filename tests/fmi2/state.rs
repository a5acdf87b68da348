//! FMU state through the C ABI: save/restore and serialize/deserialize continue bit for
//! bit (in the same instance, another instance, another process); bad bytes are refused
//! with a message saying what was wrong; instances are independent (interleaved, on
//! threads).

use std::ptr::null_mut;

use trilayer_testkit::abi2::*;
use trilayer_testkit::fmi::*;

/// U before step `k`: a sine sampled per step, but held at one value over steps 3..12, which
/// spans every save point of these tests (after steps 3 and 5). A new input value makes the
/// integrator start afresh at the step, so with a varying input nothing of its history
/// crosses a communication point, and an FMU state that forgot part of it would still
/// replay bit for bit; over the constant stretch the history carries on and must be saved.
fn u_at(k: usize) -> f64 {
    if (3..12).contains(&k) {
        0.8
    } else {
        (k as f64 * 0.37).sin()
    }
}

/// `n` steps of 0.02 s from step index `k0`, with U(k) set before each step.
fn steps(fmu: &Fmu, k0: usize, n: usize) -> Vec<Vec<u64>> {
    let mut rows = Vec::new();
    for k in k0..k0 + n {
        assert_eq!(fmu.set_real(&[vr("U")], &[u_at(k)]), fmi2OK);
        assert_eq!(
            fmu.do_step(k as f64 * 0.02, 0.02),
            fmi2OK,
            "{:?}",
            fmu.messages()
        );
        rows.push(bits(&fmu.outputs()));
    }
    rows
}

fn started(name: &str) -> Fmu {
    let fmu = Fmu::new(name);
    fmu.init();
    steps(&fmu, 0, 5);
    fmu
}

#[test]
fn get_and_set_state_continue_bit_for_bit() {
    let fmu = started("save");
    let (s, mut st) = fmu.get_state();
    assert_eq!(s, fmi2OK);
    let ahead = steps(&fmu, 5, 5);
    assert_eq!(fmu.set_state(st), fmi2OK);
    assert_eq!(fmu.last_successful_time(), (fmi2OK, 5.0 * 0.02));
    assert_eq!(steps(&fmu, 5, 5), ahead);
    // Restoring is repeatable, and GetFMUstate with a non-NULL handle overwrites it.
    let old = st;
    let mut st2 = st;
    // SAFETY: `st2` holds a live state of this library.
    assert_eq!(unsafe { fmi2GetFMUstate_(fmu.c, &mut st2) }, fmi2OK);
    assert_eq!(st2, old, "overwritten in place");
    assert_eq!(fmu.free_state(&mut st), fmi2OK);
    assert!(st.is_null());
    assert_eq!(
        fmu.free_state(&mut st),
        fmi2OK,
        "freeing a NULL state is a no-op"
    );
}

// The export, under a name that does not clash with the helper method.
use trilayer_testkit::abi2::fmi2GetFMUstate as fmi2GetFMUstate_;

#[test]
fn serialized_state_continues_in_another_instance() {
    let a = started("a");
    let (_, mut st) = a.get_state();
    let (s, bytes) = a.serialize(st);
    assert_eq!(s, fmi2OK);
    let ahead = steps(&a, 5, 5);

    // A fresh instance, straight after fmi2Instantiate, takes the whole state.
    let b = Fmu::new("b");
    let mut restored: fmi2FMUstate = null_mut();
    assert_eq!(b.deserialize(&bytes, &mut restored), fmi2OK);
    assert!(
        !restored.is_null(),
        "DeSerialize allocates when *FMUstate is NULL"
    );
    assert_eq!(b.set_state(restored), fmi2OK);
    assert_eq!(steps(&b, 5, 5), ahead);
    // The same bytes come back out: no addresses or per-instance data inside.
    let (_, again) = b.serialize(restored);
    assert_eq!(again, bytes);
    // DeSerialize into an existing state overwrites it in place.
    let before = restored;
    assert_eq!(b.deserialize(&bytes, &mut restored), fmi2OK);
    assert_eq!(restored, before);
    assert_eq!(b.free_state(&mut restored), fmi2OK);
    assert_eq!(a.free_state(&mut st), fmi2OK);
}

#[test]
fn state_of_an_instance_with_other_parameters_is_taken_over_whole() {
    let a = Fmu::new("n3");
    assert_eq!(a.set_integer(&[vr("n")], &[3]), fmi2OK);
    a.init();
    steps(&a, 0, 3);
    let (_, mut st) = a.get_state();
    let ahead = steps(&a, 3, 4);
    let b = started("n5");
    assert_eq!(b.set_state(st), fmi2OK);
    assert_eq!(b.get_integer(&[vr("n")]), (fmi2OK, vec![3]));
    assert_eq!(steps(&b, 3, 4), ahead);
    assert_eq!(b.free_state(&mut st), fmi2OK, "any instance may free it");
}

const CHILD_ENV: &str = "TRILAYER_FMU_STATE_FILE";

/// Run by [`serialized_state_continues_in_another_process`] in a child process.
#[test]
#[ignore = "run as a child process by serialized_state_continues_in_another_process"]
fn child_continues_serialized_state() {
    let Ok(path) = std::env::var(CHILD_ENV) else {
        return;
    };
    let bytes = std::fs::read(&path).expect("state file");
    let fmu = Fmu::new("child");
    let mut st: fmi2FMUstate = null_mut();
    assert_eq!(
        fmu.deserialize(&bytes, &mut st),
        fmi2OK,
        "{:?}",
        fmu.messages()
    );
    assert_eq!(fmu.set_state(st), fmi2OK);
    let rows = steps(&fmu, 5, 5);
    let text: Vec<String> = rows.iter().flatten().map(|b| format!("{b:016x}")).collect();
    std::fs::write(format!("{path}.out"), text.join("\n")).expect("write result");
    assert_eq!(fmu.free_state(&mut st), fmi2OK);
}

#[test]
fn serialized_state_continues_in_another_process() {
    let a = started("parent");
    let (_, mut st) = a.get_state();
    let (_, bytes) = a.serialize(st);
    let expected: Vec<String> = steps(&a, 5, 5)
        .iter()
        .flatten()
        .map(|b| format!("{b:016x}"))
        .collect();
    let dir = std::env::temp_dir().join(format!("trilayer-fmu-state-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("state.bin");
    std::fs::write(&path, &bytes).expect("write state");
    let exe = std::env::current_exe().expect("test binary");
    // The test's name in this binary: its module path without the crate, then the fn.
    let module = module_path!().split_once("::").map_or("", |(_, m)| m);
    let child = format!("{module}::child_continues_serialized_state");
    let status = std::process::Command::new(exe)
        .args(["--exact", &child, "--ignored", "--quiet"])
        .env(CHILD_ENV, &path)
        .status()
        .expect("spawn child");
    assert!(status.success(), "child failed");
    let out = std::fs::read_to_string(dir.join("state.bin.out")).expect("child result");
    assert_eq!(out, expected.join("\n"));
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(a.free_state(&mut st), fmi2OK);
}

/// Recompute the trailing FNV-1a checksum after editing `bytes`.
fn reseal(bytes: &mut [u8]) {
    let n = bytes.len() - 8;
    let sum = trilayer_fmu::fnv::fnv1a64(&bytes[..n]);
    bytes[n..].copy_from_slice(&sum.to_le_bytes());
}

#[test]
fn bad_bytes_are_refused_with_what_was_wrong() {
    let a = started("bytes");
    let (_, mut st) = a.get_state();
    let (_, good) = a.serialize(st);
    let prefix = "fmi2DeSerializeFMUstate: serialized state refused: ";

    let mut bad_magic = good.clone();
    bad_magic[0] = b'X';
    let mut other_version = good.clone();
    other_version[8] = 9;
    reseal(&mut other_version);
    let mut other_guid = good.clone();
    other_guid[17] = if other_guid[17] == b'0' { b'1' } else { b'0' };
    reseal(&mut other_guid);
    let mut oversized = good.clone();
    oversized.push(0);
    let mut corrupted = good.clone();
    let mid = good.len() - 20;
    corrupted[mid] ^= 0x40;
    let truncated = good[..good.len() - 1].to_vec();
    let header_only = good[..10].to_vec();

    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("empty", Vec::new(), "empty: 0 bytes"),
        ("bad magic", bad_magic, "bad magic number"),
        (
            "other version",
            other_version,
            "format version 9, this FMU reads version 2",
        ),
        ("other GUID", other_guid, "GUID {"),
        ("oversized", oversized, "length mismatch"),
        ("truncated", truncated, "length mismatch"),
        ("header only", header_only, "truncated: 10 bytes"),
        ("corrupted", corrupted, "checksum mismatch"),
    ];
    for (what, bytes, reason) in cases {
        let mut target: fmi2FMUstate = null_mut();
        a.clear_log();
        assert_eq!(a.deserialize(&bytes, &mut target), fmi2Error, "{what}");
        assert!(target.is_null(), "{what}: nothing allocated");
        let m = a.last_message();
        assert!(m.starts_with(&format!("{prefix}{reason}")), "{what}: {m}");
        // An existing state is left as it was.
        assert_eq!(a.deserialize(&bytes, &mut st), fmi2Error);
    }
    let (_, still) = a.serialize(st);
    assert_eq!(still, good);
    assert_eq!(a.free_state(&mut st), fmi2OK);
}

#[test]
fn null_and_foreign_state_handles_are_refused() {
    let a = started("handles");
    assert_eq!(a.set_state(null_mut()), fmi2Error);
    assert_eq!(
        a.last_message(),
        "fmi2SetFMUstate: argument FMUstate is NULL"
    );
    let mut not_a_state = [0u64; 64];
    assert_eq!(
        a.set_state(not_a_state.as_mut_ptr() as fmi2FMUstate),
        fmi2Error
    );
    assert_eq!(
        a.last_message(),
        "fmi2SetFMUstate: argument FMUstate is not an FMU state of this FMI 2.0 FMU (or was freed)"
    );
    // SAFETY: NULL pointer-to-handle is what is tested.
    let s = unsafe { trilayer_testkit::abi2::fmi2FreeFMUstate(a.c, null_mut()) };
    assert_eq!(s, fmi2Error);
    assert_eq!(
        a.last_message(),
        "fmi2FreeFMUstate: argument FMUstate is NULL"
    );
}

#[test]
fn interleaved_instances_equal_separate_runs() {
    let alone_a = steps(&started("alone-a"), 5, 20);
    let b0 = Fmu::new("alone-b");
    assert_eq!(b0.set_real(&[vr("zeta")], &[0.8]), fmi2OK);
    b0.init();
    let alone_b = steps(&b0, 0, 25);

    let a = Fmu::new("a");
    let b = Fmu::new("b");
    assert_eq!(b.set_real(&[vr("zeta")], &[0.8]), fmi2OK);
    a.init();
    b.init();
    let mut rows_a = Vec::new();
    let mut rows_b = Vec::new();
    for k in 0..25 {
        let ra = steps(&a, k, 1);
        if k >= 5 {
            rows_a.extend(ra);
        }
        rows_b.extend(steps(&b, k, 1));
    }
    assert_eq!(rows_a, alone_a);
    assert_eq!(rows_b, alone_b);
}

#[test]
fn instances_on_threads_equal_sequential_runs() {
    let run = |zeta: f64| {
        let fmu = Fmu::new("thread");
        assert_eq!(fmu.set_real(&[vr("zeta")], &[zeta]), fmi2OK);
        fmu.init();
        steps(&fmu, 0, 30)
    };
    let zetas = [0.1, 0.39, 1.0, 3.0];
    let sequential: Vec<_> = zetas.iter().map(|&z| run(z)).collect();
    let handles: Vec<_> = zetas
        .iter()
        .map(|&z| std::thread::spawn(move || run(z)))
        .collect();
    let parallel: Vec<_> = handles
        .into_iter()
        .map(|h| h.join().expect("thread"))
        .collect();
    assert_eq!(parallel, sequential);
}
