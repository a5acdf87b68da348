//! Inputs far outside the physical scale: named at once, and a doStep that can only crawl
//! ends within its work budget.

use trilayer_fmu::model::Params;
use trilayer_fmu::model::FORCE_FAR;
use trilayer_fmu::simulation::{step_budget, Simulation, DEFAULT_MAX_STEPS};
use trilayer_fmu::variables::InputVar;
use trilayer_testkit::fmi::*;

/// The warnings (status fmi2Warning, category logStatusWarning) logged by `fmu` so far.
fn warnings(fmu: &Fmu) -> Vec<String> {
    fmu.records()
        .into_iter()
        .filter(|r| r.status == fmi2Warning && r.category == "logStatusWarning")
        .map(|r| match r.message.split_once(": ") {
            Some((_, m)) => m.to_string(),
            None => r.message,
        })
        .collect()
}

/// The ratio printed after "is " in a warning.
fn ratio_in(message: &str) -> f64 {
    let after = message.split(" is ").nth(1).expect("a ratio");
    after.split(' ').next().unwrap().parse().expect("a number")
}

#[test]
fn an_input_far_outside_the_scale_is_named_once_per_input_and_instance_with_its_ratio() {
    let fmu = Fmu::new("scale");
    fmu.init();
    let force_scale = fmu.real("EI") / fmu.real("L").powi(2);
    // 1 N (mN entered as N): named at once by fmi2SetReal, with F / (EI/L²).
    assert_eq!(fmu.set_real(&[vr("F_tip_y")], &[1.0]), fmi2Warning);
    let w = warnings(&fmu);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].starts_with("input F_tip_y = 1 N is "), "{}", w[0]);
    assert!(w[0].contains("times EI/L²"), "{}", w[0]);
    let ratio = ratio_in(&w[0]);
    assert!(
        (ratio / (1.0 / force_scale) - 1.0).abs() < 1e-2,
        "{ratio} vs {}",
        1.0 / force_scale
    );
    // The same input again, at another far value: not repeated.
    assert_eq!(fmu.set_real(&[vr("F_tip_y")], &[2.0]), fmi2OK);
    // The other component and the voltage are named on their own, once each.
    assert_eq!(
        fmu.set_real(&[vr("F_tip_x"), vr("U")], &[-1.5, 30.0]),
        fmi2Warning
    );
    assert_eq!(
        fmu.set_real(&[vr("F_tip_x"), vr("U")], &[1.0, -40.0]),
        fmi2OK
    );
    let w = warnings(&fmu);
    assert_eq!(w.len(), 3, "{w:?}");
    assert!(w[1].starts_with("input F_tip_x = -1.5 N is "), "{}", w[1]);
    assert!(w[2].starts_with("input U = 30 V is 20 times"), "{}", w[2]);
    assert!(w[2].contains("[-1.5 V, 1.5 V]"), "{}", w[2]);
    // Back inside the scale and a step: nothing new.
    assert_eq!(
        fmu.set_real(&[vr("F_tip_x"), vr("F_tip_y"), vr("U")], &[0.0, 0.0, 1.0]),
        fmi2OK
    );
    assert_eq!(fmu.do_step(0.0, 0.01), fmi2OK);
    assert_eq!(warnings(&fmu).len(), 3);
    // Another instance warns for itself.
    let other = Fmu::new("other");
    other.init();
    assert_eq!(other.set_real(&[vr("F_tip_y")], &[1.0]), fmi2Warning);
    assert_eq!(warnings(&other).len(), 1);
    assert_eq!(warnings(&fmu).len(), 3);
}

#[test]
fn a_far_input_set_before_initialization_is_named_by_exit_initialization_mode() {
    let fmu = Fmu::new("early");
    assert_eq!(fmu.set_real(&[vr("F_tip_x")], &[2.0]), fmi2OK);
    assert_eq!(fmu.setup(None, 0.0, None), fmi2OK);
    assert_eq!(fmu.enter_init(), fmi2OK);
    assert_eq!(fmu.exit_init(), fmi2Warning);
    let w = warnings(&fmu);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].starts_with("input F_tip_x = 2 N is "), "{}", w[0]);
}

#[test]
fn inputs_near_their_scale_are_not_named() {
    // 90× EI/L² (the beam curls up) and U = 10 V (6.7× the fitted window: the laws warn
    // when they clamp, the input itself is not named).
    let fmu = Fmu::new("near");
    fmu.init();
    let force_scale = fmu.real("EI") / fmu.real("L").powi(2);
    let f = 0.9 * FORCE_FAR * force_scale;
    assert_eq!(fmu.set_real(&[vr("F_tip_y"), vr("U")], &[f, 10.0]), fmi2OK);
    assert_eq!(
        fmu.set_real(&[vr("F_tip_y")], &[1.2 * FORCE_FAR * force_scale]),
        fmi2Warning
    );
}

#[test]
fn the_law_warnings_name_the_fitted_window_of_the_parameters() {
    let fmu = Fmu::new("window");
    assert_eq!(
        fmu.set_real(&[vr("u_fit_min"), vr("u_fit_max")], &[-1.2, 1.2]),
        fmi2OK
    );
    fmu.init();
    assert_eq!(fmu.set_real(&[vr("U")], &[1.4]), fmi2OK);
    assert_eq!(fmu.do_step(0.0, 0.5), fmi2Warning);
    let w = warnings(&fmu);
    assert!(
        w.iter()
            .any(|m| m.starts_with("law sigma_top") && m.contains("[-1.2 V, 1.2 V]")),
        "{w:?}"
    );
    assert!(w.iter().all(|m| !m.contains("1.5 V")), "{w:?}");
}

#[test]
fn a_crawling_step_ends_with_discard_and_the_reason_and_the_run_continues_from_a_saved_state() {
    for n in [5, 20] {
        let fmu = Fmu::new("crawl");
        assert_eq!(fmu.set_integer(&[vr("n")], &[n]), fmi2OK);
        fmu.init();
        assert_eq!(fmu.do_step(0.0, 0.01), fmi2OK);
        let (_, mut saved) = fmu.get_state();
        let before = fmu.outputs();
        assert_eq!(fmu.set_real(&[vr("F_tip_y")], &[1.0]), fmi2Warning);
        fmu.clear_log();
        assert_eq!(fmu.do_step(0.01, 0.01), fmi2Discard);
        let budget = step_budget(0.01, 1e-6, DEFAULT_MAX_STEPS);
        let msg = fmu.last_message();
        assert!(
            msg.starts_with(&format!(
                "fmi2DoStep: more than {budget} solver steps in one communication step"
            )),
            "{msg}"
        );
        assert!(msg.contains("work budget"), "{msg}");
        assert!(msg.contains("far outside the physical scale"), "{msg}");
        let (s, t_last) = fmu.last_successful_time();
        assert_eq!(s, fmi2OK);
        assert!((0.01..0.02).contains(&t_last), "{t_last}");
        // Discarded: no further step until a state is restored.
        assert_eq!(fmu.do_step(t_last, 0.01), fmi2Error);
        assert_eq!(fmu.set_state(saved), fmi2OK);
        assert_eq!(bits(&fmu.outputs()), bits(&before));
        // The restored state holds F_tip_y = 0: the run continues normally.
        assert_eq!(fmu.real("F_tip_y"), 0.0);
        for k in 1..6 {
            assert_eq!(fmu.do_step(k as f64 * 0.01, 0.01), fmi2OK);
        }
        assert_eq!(fmu.free_state(&mut saved), fmi2OK);
    }
}

/// Most step attempts any single doStep of `h` takes, over `steps` steps of a square wave.
fn worst_attempts(n: usize, amplitude: f64, period: f64, h: f64, steps: usize) -> u64 {
    let p = Params {
        n,
        ..Params::default()
    };
    let mut sim = Simulation::new(p, 1e-6, 0.0).expect("valid parameters");
    let mut worst = 0;
    for k in 0..steps {
        sim.set_input(InputVar::U, square(k as f64 * h, amplitude, period));
        let before = sim.stats();
        let r = sim.do_step(h);
        assert!(
            r.is_ok(),
            "n = {n}, ±{amplitude} V, h = {h}, step {k}: {r:?}"
        );
        let after = sim.stats();
        worst = worst.max(after.steps + after.rejected - before.steps - before.rejected);
    }
    worst
}

#[test]
fn normal_runs_stay_far_below_the_work_budget() {
    // The default experiment (n = 5, ±1.1 V at 0.1 Hz, 20 s of 10 ms steps) and with
    // 5 s steps, the ±6 V clamp run, and n = 100 (2 s of a 1 Hz square wave). Each
    // doStep stays below a tenth of its budget (measured: at most 75 and 461 attempts,
    // `cargo bench --profile opt --bench do_step_work -- work`).
    for (n, amplitude, period, h, steps) in [
        (5, 1.1, 10.0, 0.01, 2000),
        (5, 1.1, 10.0, 5.0, 4),
        (5, 6.0, 10.0, 0.01, 2000),
        (100, 1.1, 1.0, 0.01, 200),
    ] {
        let worst = worst_attempts(n, amplitude, period, h, steps);
        assert!(
            worst * 10 < step_budget(h, 1e-6, DEFAULT_MAX_STEPS),
            "n = {n}, ±{amplitude} V, h = {h}: {worst} attempts in one doStep"
        );
    }
}

/// The drive of the default experiment: ±1.1 V square wave at 0.1 Hz, from +1.1 V.
fn square(t: f64, amplitude: f64, period: f64) -> f64 {
    if (t / (0.5 * period) + 1e-9).floor() as i64 % 2 == 0 {
        amplitude
    } else {
        -amplitude
    }
}
