//! The FMI 2.0 and the FMI 3.0 FMU are one computation: the same library, driven through
//! each C ABI with the same experiment, gives bit-identical outputs at every communication
//! point — for the default experiment (the ±1.1 V, 0.1 Hz square wave for 20 s at 0.01 s,
//! tolerance 1e-6), a tip-force scenario and a pre-curved beam (κ₀).

use trilayer_testkit::abi2::fmi2Status::{fmi2OK, fmi2Warning};
use trilayer_testkit::fmi::{bits, output_vrs, vr, Fmu};
use trilayer_testkit::fmi3::*;

struct Scenario {
    name: &'static str,
    stop: f64,
    /// Parameters set before initialization (name, value).
    params: &'static [(&'static str, f64)],
    /// The inputs (U, F_tip_x, F_tip_y) at communication point t.
    inputs: fn(f64) -> [f64; 3],
}

/// The default experiment's square wave (build/src/experiment.rs).
fn square(t: f64) -> f64 {
    if ((t / 5.0 + 1e-9).floor() as i64).rem_euclid(2) == 0 {
        1.1
    } else {
        -1.1
    }
}

fn run_both(s: &Scenario) -> usize {
    let h = 0.01;
    let (inputs, outputs) = ([vr("U"), vr("F_tip_x"), vr("F_tip_y")], output_vrs());
    let f2 = Fmu::new(s.name);
    let f3 = Fmu3::new(s.name);
    assert_eq!(f2.setup(Some(1e-6), 0.0, Some(s.stop)), fmi2OK);
    assert_eq!(f3.enter_init(Some(1e-6), 0.0, Some(s.stop)), fmi3OK);
    for (name, x) in s.params {
        assert_eq!(f2.set_real(&[vr(name)], &[*x]), fmi2OK);
        assert_eq!(f3.set_f64(&[vr(name)], &[*x]), fmi3OK);
    }
    assert_eq!(f2.enter_init(), fmi2OK);
    let u0 = (s.inputs)(0.0);
    assert_eq!(f2.set_real(&inputs, &u0), fmi2OK);
    assert_eq!(f3.set_f64(&inputs, &u0), fmi3OK);
    let st2 = f2.exit_init();
    let st3 = f3.exit_init();
    assert_eq!(st2 as i32, st3 as i32, "{}: exit", s.name);
    let n = (s.stop / h).round() as usize;
    let mut t = 0.0;
    for k in 0..n {
        let u = (s.inputs)(t);
        assert_eq!(f2.set_real(&inputs, &u), fmi2OK);
        assert_eq!(f3.set_f64(&inputs, &u), fmi3OK);
        let a = f2.do_step(t, h);
        let (b, last) = f3.do_step(t, h);
        assert!(
            a == fmi2OK || a == fmi2Warning,
            "{}: {:?}",
            s.name,
            f2.messages()
        );
        assert_eq!(a as i32, b as i32, "{} step {k}", s.name);
        t += h;
        assert_eq!(last.to_bits(), t.to_bits(), "lastSuccessfulTime = t + h");
        let (_, o2) = f2.get_real(&outputs);
        let (st, o3) = f3.get_f64(&outputs);
        assert_eq!(st, fmi3OK);
        assert_eq!(bits(&o2), bits(&o3), "{} step {k} (t = {t})", s.name);
    }
    n
}

#[test]
fn the_default_experiment_is_bit_identical_through_both_abis() {
    let steps = run_both(&Scenario {
        name: "default",
        stop: 20.0,
        params: &[],
        inputs: |t| [square(t), 0.0, 0.0],
    });
    assert_eq!(steps, 2000);
}

#[test]
fn a_tip_force_is_bit_identical_through_both_abis() {
    run_both(&Scenario {
        name: "tip force",
        stop: 2.0,
        params: &[],
        inputs: |t| [0.5, 0.0, if t < 1.0 { 2e-6 } else { -1e-6 }],
    });
}

#[test]
fn a_precurved_beam_is_bit_identical_through_both_abis() {
    run_both(&Scenario {
        name: "kappa0",
        stop: 2.0,
        params: &[("kappa0", 100.0)],
        inputs: |t| [square(t * 5.0), 1e-7, 0.0],
    });
}
