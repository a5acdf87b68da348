//! FMI 3.0 FMU states: the same payload as FMI 2.0 under its own token (an FMI 2.0 state
//! is refused by the FMI 3.0 FMU and the other way round), round trips that continue bit
//! for bit, and a state deserialized into a fresh, never initialized instance that
//! restores and steps (what fmusim's --initial-fmu-state-file does).

use trilayer_testkit::abi2::fmi2Status::{fmi2Error, fmi2OK};
use trilayer_testkit::fmi::{bits, output_vrs, vr, Fmu};
use trilayer_testkit::fmi3::*;

fn run(f: &Fmu3, from: f64, steps: usize) -> Vec<u64> {
    let mut t = from;
    let mut out = Vec::new();
    for _ in 0..steps {
        let (st, _) = f.do_step(t, 0.01);
        assert!(st == fmi3OK || st == fmi3Warning, "{:?}", f.messages());
        t += 0.01;
        out.extend(bits(&f.get_f64(&output_vrs()).1));
    }
    out
}

#[test]
fn a_serialized_state_restores_into_a_fresh_instance_and_continues_bit_for_bit() {
    let a = Fmu3::new("a");
    assert_eq!(a.set_f64(&[vr("U")], &[1.0]), fmi3OK);
    a.init();
    run(&a, 0.0, 20);
    let (st, mut saved) = a.get_state();
    assert_eq!(st, fmi3OK);
    let (st, bytes) = a.serialize(saved);
    assert_eq!(st, fmi3OK);
    let expected = run(&a, 0.2, 30);

    // Never initialized: instantiate, deserialize, set, step.
    let b = Fmu3::new("b");
    let mut s = std::ptr::null_mut();
    assert_eq!(b.deserialize(&bytes, &mut s), fmi3OK);
    assert_eq!(b.set_state(s), fmi3OK);
    assert_eq!(run(&b, 0.2, 30), expected);
    // The same instance, restored in place.
    assert_eq!(a.set_state(saved), fmi3OK);
    assert_eq!(run(&a, 0.2, 30), expected);
    assert_eq!(b.free_state(&mut s), fmi3OK);
    assert_eq!(a.free_state(&mut saved), fmi3OK);
    assert!(saved.is_null());
}

#[test]
fn fmi2_and_fmi3_states_are_refused_by_the_other_fmu_by_name() {
    let f3 = Fmu3::new("fmi3");
    let f2 = Fmu::new("fmi2");
    let (_, s2) = f2.get_state();
    let (_, b2) = f2.serialize(s2);
    let (_, s3) = f3.get_state();
    let (_, b3) = f3.serialize(s3);
    // The core's one format, the same payload and token (the GUID is the instantiation
    // token): only the magic and the layer's machine-state byte differ.
    assert_eq!(b2.len(), b3.len(), "the same payload");
    assert_ne!(b2[..8], b3[..8], "each layer's own magic");

    let mut s = std::ptr::null_mut();
    assert_eq!(f3.deserialize(&b2, &mut s), fmi3Error);
    assert_eq!(
        f3.last_message(),
        "fmi3DeserializeFMUState: serialized state refused: this is an FMU state of the FMI 2.0 FMU, not of this FMI 3.0 FMU"
    );
    assert!(s.is_null());
    assert_eq!(f3.reset(), fmi3OK);
    // An FMI 2.0 state handle is not an FMI 3.0 one either.
    assert_eq!(f3.set_state(s2), fmi3Error);
    assert!(f3
        .last_message()
        .contains("is not an FMU state of this FMI 3.0 FMU"));

    let mut t = std::ptr::null_mut();
    assert_eq!(f2.deserialize(&b3, &mut t), fmi2Error);
    assert_eq!(
        f2.last_message(),
        "fmi2DeSerializeFMUstate: serialized state refused: this is an FMU state of the FMI 3.0 FMU, not of this FMI 2.0 FMU"
    );
    let (mut s2, mut s3) = (s2, s3);
    assert_eq!(f2.free_state(&mut s2), fmi2OK);
    assert_eq!(f3.reset(), fmi3OK);
    assert_eq!(f3.free_state(&mut s3), fmi3OK);
}

#[test]
fn a_corrupted_state_is_refused_with_the_reason() {
    let f = Fmu3::new("corrupt");
    let (_, s) = f.get_state();
    let (_, mut bytes) = f.serialize(s);
    let k = bytes.len() / 2;
    bytes[k] ^= 1;
    let mut out = std::ptr::null_mut();
    assert_eq!(f.deserialize(&bytes, &mut out), fmi3Error);
    let m = f.last_message();
    assert!(
        m.starts_with("fmi3DeserializeFMUState: serialized state refused: checksum mismatch"),
        "{m}"
    );
    let mut s = s;
    assert_eq!(f.free_state(&mut s), fmi3OK);
}
