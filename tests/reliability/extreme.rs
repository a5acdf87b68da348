//! Extreme but legal use never hangs and never fails silently: each
//! run below either succeeds, or returns fmi2Discard with a message and
//! fmi2LastSuccessfulTime, from which a state saved before the step is restored and the
//! run continued in smaller steps ([`step_or_recover`]). Work per fmi2DoStep is bounded
//! by the solver's step-count limit, which `step_count_limit_ends_a_hopeless_step` hits.

use trilayer_testkit::abi2::fmi2GetBooleanStatus;
use trilayer_testkit::abi2::*;
use trilayer_testkit::fmi::*;

/// One communication step from `t` by `h`. On fmi2Discard: the reason is logged with
/// the last successful time, fmi2LastSuccessfulTime lies in [t, t + h], the FMU does not
/// ask to terminate; the state saved before the step is restored and the step redone as
/// 10 smaller ones (recursively, at most `depth` times). Returns the number of discards.
fn step_or_recover(fmu: &Fmu, t: f64, h: f64, depth: u32) -> u32 {
    let (s, mut saved) = fmu.get_state();
    assert_eq!(s, fmi2OK);
    fmu.clear_log();
    let status = fmu.do_step(t, h);
    let discards = match status {
        fmi2OK | fmi2Warning => 0,
        fmi2Discard => {
            let last = fmu.records().pop().expect("a discard is explained");
            assert_eq!(last.category, "logStatusDiscard");
            assert!(last.message.starts_with("fmi2DoStep: "), "{}", last.message);
            let (s, t_last) = fmu.last_successful_time();
            assert_eq!(s, fmi2OK);
            assert!(
                t_last >= t && t_last <= t + h,
                "{t_last} not in [{t}, {}]",
                t + h
            );
            assert!(last
                .message
                .contains(&format!("(last successful time {t_last} s)")));
            let mut terminated = fmi2True;
            // SAFETY: `terminated` is writable.
            let s = unsafe { fmi2GetBooleanStatus(fmu.c, fmi2Terminated, &mut terminated) };
            assert_eq!((s, terminated), (fmi2OK, fmi2False));
            assert!(depth > 0, "still discarding at h = {h}: {}", last.message);
            assert_eq!(fmu.set_state(saved), fmi2OK);
            let small = h / 10.0;
            1 + (0..10)
                .map(|k| step_or_recover(fmu, t + k as f64 * small, small, depth - 1))
                .sum::<u32>()
        }
        s => panic!("step from {t} by {h}: {s:?}: {:?}", fmu.messages()),
    };
    assert_eq!(fmu.free_state(&mut saved), fmi2OK);
    discards
}

fn all_finite(fmu: &Fmu) -> bool {
    fmu.outputs().iter().all(|x| x.is_finite())
}

const LAWS: [&str; 4] = ["law sigma_top", "law sigma_bot", "law C_V", "law E_P"];

#[test]
fn ten_volts_clamps_the_laws_and_warns_once_per_law_and_run() {
    let fmu = Fmu::new("10V");
    let mut all = Vec::new();
    for run in 0..2 {
        if run == 1 {
            assert_eq!(fmu.reset(), fmi2OK);
        }
        fmu.init();
        let mut warned = Vec::new();
        let mut t = 0.0;
        for (k, u) in [10.0, -10.0, 10.0, 0.0, -10.0].into_iter().enumerate() {
            assert_eq!(fmu.set_real(&[vr("U")], &[u]), fmi2OK);
            fmu.clear_log();
            let s = fmu.do_step(t, 0.2);
            let records = fmu.records();
            for r in &records {
                assert_eq!(
                    (r.status, r.category.as_str()),
                    (fmi2Warning, "logStatusWarning")
                );
                warned.push(r.message.clone());
            }
            // A step that logs a warning returns fmi2Warning, the others fmi2OK.
            let expected = if records.is_empty() {
                fmi2OK
            } else {
                fmi2Warning
            };
            assert_eq!(s, expected, "step {k}: {records:?}");
            assert!(all_finite(&fmu));
            t += 0.2;
        }
        for law in LAWS {
            let n = warned.iter().filter(|m| m.contains(law)).count();
            assert_eq!(n, 1, "run {run}: {law} warned {n} times: {warned:?}");
        }
        assert!(warned
            .iter()
            .all(|m| m.contains("beyond its characterized range")));
        assert_eq!(warned.len(), 4, "{warned:?}");
        all.push(warned);
    }
    // A reset run warns again, in the same order.
    assert_eq!(all[0], all[1]);
}

#[test]
fn communication_steps_from_a_nanosecond_to_100_seconds() {
    let fmu = Fmu::new("steps");
    fmu.init();
    assert_eq!(fmu.set_real(&[vr("U")], &[1.0]), fmi2OK);
    let mut t = 0.0;
    let mut discards = 0;
    for e in -9..=2 {
        let h = 10f64.powi(e);
        discards += step_or_recover(&fmu, t, h, 2);
        t += h;
        assert!(all_finite(&fmu), "after h = {h}");
    }
    // And back down: a nanosecond step at t ≈ 111 s.
    for h in [1e-9, 1e-6, 1e-3] {
        discards += step_or_recover(&fmu, t, h, 2);
        t += h;
    }
    let (_, t_fmu) = fmu.last_successful_time();
    assert!((t_fmu - t).abs() <= 1e-12 * t, "{t_fmu} vs {t}");
    println!("steps 1e-9..100 s: {discards} discards");
    // After 100 s at 1 V the beam is at rest: the charge has settled.
    assert!(fmu.real("E_kin") < 1e-15);
}

/// Runs 0.3 s at U = 1 V with the given parameters, in steps of 10 ms.
fn run_params(ints: &[(&str, i32)], reals: &[(&str, f64)], h: f64, steps: usize) -> Fmu {
    let fmu = Fmu::new("params");
    for &(name, x) in ints {
        assert_eq!(fmu.set_integer(&[vr(name)], &[x]), fmi2OK);
    }
    for &(name, x) in reals {
        assert_eq!(fmu.set_real(&[vr(name)], &[x]), fmi2OK);
    }
    fmu.init();
    assert_eq!(fmu.set_real(&[vr("U")], &[1.0]), fmi2OK);
    for k in 0..steps {
        step_or_recover(&fmu, k as f64 * h, h, 2);
        assert!(all_finite(&fmu));
    }
    fmu
}

#[test]
fn one_element_and_a_hundred() {
    let one = run_params(&[("n", 1)], &[], 0.01, 30);
    let hundred = run_params(&[("n", 100)], &[], 0.01, 5);
    assert!(one.real("theta_tip") != 0.0 && hundred.real("theta_tip") != 0.0);
    assert_eq!(hundred.get_integer(&[vr("n")]), (fmi2OK, vec![100]));
}

#[test]
fn no_damping_and_heavy_damping() {
    let undamped = run_params(&[], &[("zeta", 0.0)], 0.01, 30);
    let heavy = run_params(&[], &[("zeta", 100.0)], 0.01, 30);
    let default = run_params(&[], &[], 0.01, 30);
    assert_eq!(undamped.real("W_damp"), 0.0);
    assert!(heavy.real("W_damp") > 0.0);
    // Heavy damping (beta ≈ 3 s) holds the bending back against the default beam's.
    let (th, td) = (heavy.real("theta_tip"), default.real("theta_tip"));
    assert!(th.abs() < 0.5 * td.abs(), "{th} vs {td}");
}

#[test]
fn a_tip_force_curls_the_beam_past_a_full_turn() {
    // The importer turns the force with the tip (perpendicular to it, 10 µN) each step:
    // the beam curls up like a spiral, far past 2π.
    let fmu = Fmu::new("curl");
    assert_eq!(fmu.set_integer(&[vr("n")], &[10]), fmi2OK);
    fmu.init();
    let (f0, h) = (1e-5, 0.01);
    let mut max_turn = 0.0_f64;
    for k in 0..100 {
        let phi = fmu.real("theta_tip");
        let force = [-f0 * phi.sin(), f0 * phi.cos()];
        assert_eq!(
            fmu.set_real(&[vr("F_tip_x"), vr("F_tip_y")], &force),
            fmi2OK
        );
        step_or_recover(&fmu, k as f64 * h, h, 2);
        assert!(all_finite(&fmu));
        max_turn = max_turn.max(fmu.real("theta_tip").abs());
    }
    assert!(
        max_turn > 2.0 * std::f64::consts::PI,
        "tip angle only reached {max_turn} rad"
    );
    assert!(fmu.real("W_ext") > 0.0);
}

#[test]
fn step_count_limit_ends_a_hopeless_step() {
    // Undamped, one element (f_1 ≈ 15 Hz): a 10^4 s step needs ~10^5 oscillations
    // resolved, more than the solver's 100000 steps per doStep.
    let fmu = Fmu::new("limit");
    assert_eq!(fmu.set_real(&[vr("zeta")], &[0.0]), fmi2OK);
    assert_eq!(fmu.set_integer(&[vr("n")], &[1]), fmi2OK);
    fmu.init();
    assert_eq!(fmu.set_real(&[vr("U")], &[1.0]), fmi2OK);
    let (_, mut saved) = fmu.get_state();
    assert_eq!(fmu.do_step(0.0, 1e4), fmi2Discard);
    let msg = fmu.last_message();
    assert!(
        msg.starts_with("fmi2DoStep: more than 100000 solver steps in one communication step"),
        "{msg}"
    );
    let (_, t_last) = fmu.last_successful_time();
    assert!(t_last > 0.0 && t_last < 1e4);
    // The saved state runs on with ordinary steps,
    assert_eq!(fmu.set_state(saved), fmi2OK);
    for k in 0..10 {
        assert_eq!(fmu.do_step(k as f64 * 0.01, 0.01), fmi2OK);
    }
    assert_eq!(fmu.free_state(&mut saved), fmi2OK);
    // and a 1000 s step (~450k solver steps) is discarded, restored and redone as ten
    // 100 s steps.
    let discards = step_or_recover(&fmu, 0.1, 1000.0, 1);
    assert_eq!(discards, 1);
    assert_eq!(fmu.last_successful_time(), (fmi2OK, 0.1 + 1000.0));
}
