//! The FMU through its C ABI as an importer drives it: life cycle, every one of the
//! functions, the logger contract, parameters and inputs, fmi2DoStep's time handling —
//! and outputs bit-identical to the safe core's `Simulation` run of the same experiment.

use std::ffi::{c_char, CStr};
use std::ptr::{null, null_mut};

use trilayer_fmu::model::Params;
use trilayer_fmu::simulation::Simulation;
use trilayer_fmu::variables::{variables, InputVar, Slot};
use trilayer_testkit::abi2::*;
use trilayer_testkit::fmi::*;

/// The outputs of a `Simulation`, in the order of [`output_vrs`].
fn sim_outputs(sim: &Simulation) -> Vec<f64> {
    output_vrs()
        .iter()
        .map(|&vr| match variables()[vr as usize].slot {
            Slot::Output(id) => sim.outputs().get(id),
            _ => unreachable!(),
        })
        .collect()
}

fn square_wave(k: usize) -> f64 {
    if (k / 25).is_multiple_of(2) {
        1.0
    } else {
        -1.0
    }
}

#[test]
fn outputs_equal_the_safe_core_run_bit_for_bit() {
    let fmu = Fmu::new("run");
    let h = 0.01;
    let steps = 100;
    assert_eq!(fmu.setup(Some(1e-6), 0.0, Some(steps as f64 * h)), fmi2OK);
    assert_eq!(fmu.set_real(&[vr("U")], &[square_wave(0)]), fmi2OK);
    assert_eq!(fmu.enter_init(), fmi2OK);
    assert_eq!(fmu.exit_init(), fmi2OK);

    let mut sim = Simulation::new(Params::default(), 1e-6, 0.0).expect("default params");
    sim.set_input(InputVar::U, square_wave(0));
    assert_eq!(
        bits(&fmu.outputs()),
        bits(&sim_outputs(&sim)),
        "initial outputs"
    );

    // The importer's clock, built up by addition (FMPy's parameter_variation.py).
    let mut t = 0.0;
    for k in 0..steps {
        let u = square_wave(k);
        assert_eq!(fmu.set_real(&[vr("U")], &[u]), fmi2OK);
        sim.set_input(InputVar::U, u);
        let status = fmu.do_step(t, h);
        assert!(
            status == fmi2OK || status == fmi2Warning,
            "{:?}",
            fmu.messages()
        );
        sim.do_step(h).expect("reference step");
        t += h;
        assert_eq!(bits(&fmu.outputs()), bits(&sim_outputs(&sim)), "step {k}");
    }
    assert_eq!(fmu.last_successful_time(), (fmi2OK, sim.time()));
    assert_eq!(fmu.terminate(), fmi2OK);
    // Getters still answer after fmi2Terminate.
    assert_eq!(bits(&fmu.outputs()), bits(&sim_outputs(&sim)));
}

#[test]
fn every_one_of_the_34_functions_answers() {
    // SAFETY (whole test): every pointer passed is valid for the length passed, or NULL
    // with length 0; `fmu.c` is live until the explicit free at the end.
    unsafe {
        assert_eq!(
            CStr::from_ptr(fmi2GetTypesPlatform()).to_str(),
            Ok("default")
        );
        assert_eq!(CStr::from_ptr(fmi2GetVersion()).to_str(), Ok("2.0"));
        let mut fmu = Fmu::new("all34"); // fmi2Instantiate
        let cats = [c"logSolver".as_ptr()];
        assert_eq!(
            fmi2SetDebugLogging(fmu.c, fmi2True, 1, cats.as_ptr()),
            fmi2OK
        );
        assert_eq!(fmu.setup(None, 0.0, Some(1.0)), fmi2OK);
        assert_eq!(fmu.set_integer(&[vr("n")], &[5]), fmi2OK);
        assert_eq!(fmu.set_boolean(&[vr("massless")], &[fmi2False]), fmi2OK);
        assert_eq!(fmi2SetString(fmu.c, null(), 0, null()), fmi2OK);
        assert_eq!(fmu.enter_init(), fmi2OK);
        assert_eq!(fmu.set_real(&[vr("U")], &[0.5]), fmi2OK);
        assert_eq!(fmu.exit_init(), fmi2OK);
        assert_eq!(fmu.get_integer(&[vr("n")]), (fmi2OK, vec![5]));
        assert_eq!(
            fmu.get_boolean(&[vr("massless")]),
            (fmi2OK, vec![fmi2False])
        );
        assert_eq!(fmi2GetString(fmu.c, null(), 0, null_mut()), fmi2OK);
        assert_eq!(fmu.set_input_derivatives(&[vr("U")], &[1], &[1.0]), fmi2OK);
        assert_eq!(fmu.do_step(0.0, 0.1), fmi2OK);
        assert_eq!(fmu.get_real(&[vr("U")]).0, fmi2OK);

        let mut status = fmi2OK;
        assert_eq!(
            fmi2GetStatus(fmu.c, fmi2DoStepStatus, &mut status),
            fmi2Error
        );
        assert!(fmu
            .last_message()
            .contains("fmi2DoStepStatus does not apply"));
        assert_eq!(fmu.last_successful_time(), (fmi2OK, 0.1));
        let mut i = 0;
        assert_eq!(
            fmi2GetIntegerStatus(fmu.c, fmi2LastSuccessfulTime, &mut i),
            fmi2Error
        );
        let mut b = fmi2True;
        assert_eq!(fmi2GetBooleanStatus(fmu.c, fmi2Terminated, &mut b), fmi2OK);
        assert_eq!(b, fmi2False);
        let mut s: fmi2String = null();
        assert_eq!(
            fmi2GetStringStatus(fmu.c, fmi2PendingStatus, &mut s),
            fmi2Error
        );
        assert!(fmu
            .last_message()
            .starts_with("fmi2GetStringStatus: fmi2PendingStatus does not apply"));

        let (vu, vi) = (vr("U"), vr("i"));
        let (one, mut out) = (1.0, 0.0);
        let order = 1;
        assert_eq!(
            fmi2GetRealOutputDerivatives(fmu.c, &vi, 1, &order, &mut out),
            fmi2Error
        );
        assert!(fmu.last_message().contains("maxOutputDerivativeOrder"));
        // ∂i/∂U, exact (providesDirectionalDerivative="true"): positive, the line conducts.
        assert_eq!(
            fmi2GetDirectionalDerivative(fmu.c, &vi, 1, &vu, 1, &one, &mut out),
            fmi2OK
        );
        assert!(out > 0.0, "∂i/∂U = {out}");
        assert_eq!(fmi2CancelStep(fmu.c), fmi2Error);
        assert_eq!(
            fmu.last_message(),
            "fmi2CancelStep: does not apply: no step is in progress, this FMU never returns fmi2Pending"
        );

        let (s1, mut st) = fmu.get_state();
        assert_eq!(s1, fmi2OK);
        let (s2, bytes) = fmu.serialize(st);
        assert_eq!(s2, fmi2OK);
        assert_eq!(fmu.deserialize(&bytes, &mut st), fmi2OK);
        assert_eq!(fmu.set_state(st), fmi2OK);
        assert_eq!(fmu.free_state(&mut st), fmi2OK);
        assert!(st.is_null());
        assert_eq!(fmu.terminate(), fmi2OK);
        assert_eq!(fmu.reset(), fmi2OK);
        fmi2FreeInstance(fmu.c);
        fmu.c = null_mut(); // Drop's second free is then fmi2FreeInstance(NULL): a no-op.
    }
}

#[test]
fn logger_gets_environment_copied_name_and_percent_s() {
    let fmu = Fmu::new("my#instance");
    assert_eq!(fmu.do_step(0.0, 0.1), fmi2Error); // before initialization: logged
    let cats = [c"log#Nothing".as_ptr()];
    // SAFETY: one valid C string.
    let s = unsafe { fmi2SetDebugLogging(fmu.c, fmi2True, 1, cats.as_ptr()) };
    assert_eq!(s, fmi2Error);
    let records = fmu.records();
    assert_eq!(records.len(), 2);
    for r in &records {
        assert_eq!(
            r.env, &*fmu.log as *const Log as usize,
            "componentEnvironment"
        );
        assert_eq!(r.instance, "my#instance", "copied instance name");
        assert_eq!(r.format, "%s");
        assert_eq!(r.status, fmi2Error);
        assert_eq!(r.category, "logStatusError");
    }
    // '#' is doubled in the text (FMI 2.0 §2.1.5), never in the name argument.
    assert!(
        records[1]
            .message
            .starts_with("fmi2SetDebugLogging: unknown log category \"log##Nothing\""),
        "{}",
        records[1].message
    );
}

#[test]
fn solver_statistics_only_when_enabled() {
    let fmu = Fmu::new("quiet");
    fmu.init();
    assert_eq!(fmu.do_step(0.0, 0.1), fmi2OK);
    assert!(fmu.records().is_empty(), "{:?}", fmu.records());
    let cats = [c"logSolver".as_ptr()];
    // SAFETY: one valid C string.
    assert_eq!(
        unsafe { fmi2SetDebugLogging(fmu.c, fmi2True, 1, cats.as_ptr()) },
        fmi2OK
    );
    assert_eq!(fmu.do_step(0.1, 0.1), fmi2OK);
    let r = fmu.records();
    assert_eq!(r.len(), 1);
    assert_eq!((r[0].status, r[0].category.as_str()), (fmi2OK, "logSolver"));
    assert!(
        r[0].message.starts_with("fmi2DoStep: t = 0.1 -> 0.2: "),
        "{}",
        r[0].message
    );
    // Switching everything off silences it again (errors stay on).
    // SAFETY: NULL with length 0.
    assert_eq!(
        unsafe { fmi2SetDebugLogging(fmu.c, fmi2False, 0, null()) },
        fmi2OK
    );
    fmu.clear_log();
    assert_eq!(fmu.do_step(0.2, 0.1), fmi2OK);
    assert!(fmu.records().is_empty());
    assert_eq!(fmu.do_step(0.2, 0.1), fmi2Error);
    assert_eq!(fmu.records().len(), 1);
}

fn refused(name: &str, ty: fmi2Type, guid: &CStr) -> String {
    let (c, log) = Fmu::try_new(name, ty, guid, false);
    assert!(c.is_null());
    let r = log.records.lock().map(|r| r.clone()).unwrap_or_default();
    assert_eq!(r.len(), 1, "{r:?}");
    assert_eq!(r[0].status, fmi2Error);
    r[0].message.clone()
}

#[test]
fn instantiate_refuses_a_bad_fmu_type_wrong_guid_and_empty_name() {
    // Model Exchange is an interface of this FMU (tests/reliability/model_exchange.rs).
    assert_eq!(
        refused("a", fmi2Type(2), &guid()),
        "fmi2Instantiate: fmuType 2 is not a valid fmi2Type"
    );
    let m = refused(
        "a",
        fmi2CoSimulation,
        c"{00000000-0000-0000-0000-000000000000}",
    );
    assert!(
        m.starts_with(
            "fmi2Instantiate: GUID {00000000-0000-0000-0000-000000000000} does not match"
        ),
        "{m}"
    );
    assert_eq!(
        refused("", fmi2CoSimulation, &guid()),
        "fmi2Instantiate: instanceName is empty"
    );

    let log = Log::default();
    let cb = callbacks(&log);
    let g = guid();
    // SAFETY: NULL instanceName is what is being tested; the rest is valid.
    let c = unsafe { fmi2Instantiate(null(), fmi2CoSimulation, g.as_ptr(), null(), &cb, 0, 0) };
    assert!(c.is_null());
    assert_eq!(
        log.records.lock().map(|r| r[0].message.clone()).ok(),
        Some("fmi2Instantiate: argument instanceName is NULL".to_string())
    );
    // SAFETY: NULL callbacks: refused without a log (there is no logger).
    let c = unsafe {
        fmi2Instantiate(
            c"x".as_ptr(),
            fmi2CoSimulation,
            g.as_ptr(),
            null(),
            null(),
            0,
            0,
        )
    };
    assert!(c.is_null());
    // A NULL logger is allowed: the instance works, silently.
    let mut quiet = cb;
    quiet.logger = None;
    // SAFETY: valid arguments, logger NULL.
    let c = unsafe {
        fmi2Instantiate(
            c"x".as_ptr(),
            fmi2CoSimulation,
            g.as_ptr(),
            null(),
            &quiet,
            0,
            1,
        )
    };
    assert!(!c.is_null());
    // SAFETY: `c` is live; freed once.
    unsafe {
        assert_eq!(fmi2DoStep(c, 0.0, 1.0, 0), fmi2Error);
        fmi2FreeInstance(c);
        fmi2FreeInstance(null_mut());
    }
}

#[test]
fn parameters_before_initialization_and_calculated_parameters_in_init_mode() {
    let fmu = Fmu::new("params");
    let mut p = Params {
        n: 3,
        l: 4e-3,
        ..Params::default()
    };
    assert_eq!(fmu.set_integer(&[vr("n")], &[3]), fmi2OK);
    assert_eq!(fmu.set_real(&[vr("L")], &[4e-3]), fmi2OK);
    assert_eq!(fmu.enter_init(), fmi2OK);
    let sim = Simulation::new(p.clone(), p.rtol, 0.0).expect("valid");
    assert_eq!(fmu.real("f_1").to_bits(), sim.constants().f[0].to_bits());
    // Still settable in initialization mode; the calculated parameters follow.
    p.b = 2e-3;
    assert_eq!(fmu.set_real(&[vr("b")], &[2e-3]), fmi2OK);
    let sim = Simulation::new(p.clone(), p.rtol, 0.0).expect("valid");
    assert_eq!(fmu.real("EI").to_bits(), sim.constants().ei.to_bits());
    assert_eq!(fmu.exit_init(), fmi2OK);
    assert_eq!(fmu.real("L"), 4e-3);
    assert_eq!(fmu.set_real(&[vr("L")], &[5e-3]), fmi2Error);
    assert_eq!(
        fmu.last_message(),
        format!(
            "fmi2SetReal: fixed parameter L (value reference {}) cannot be set in state stepComplete; only before fmi2ExitInitializationMode",
            vr("L")
        )
    );
    assert_eq!(fmu.real("L"), 4e-3, "a refused set changes nothing");
}

#[test]
fn invalid_parameter_is_reported_at_exit_initialization_mode_and_can_be_fixed() {
    let fmu = Fmu::new("bad");
    assert_eq!(fmu.set_real(&[vr("L")], &[-1.0]), fmi2OK);
    assert_eq!(fmu.enter_init(), fmi2OK);
    assert_eq!(fmu.exit_init(), fmi2Error);
    let m = fmu.last_message();
    assert!(
        m.starts_with("fmi2ExitInitializationMode: parameter L: "),
        "{m}"
    );
    assert_eq!(fmu.set_real(&[vr("L")], &[5e-3]), fmi2OK);
    assert_eq!(fmu.exit_init(), fmi2OK);
}

#[test]
fn initial_outputs_before_initialization_follow_inputs() {
    let fmu = Fmu::new("init-out");
    assert_eq!(fmu.set_real(&[vr("U")], &[0.8]), fmi2OK);
    let mut sim = Simulation::new(Params::default(), 1e-6, 0.0).expect("valid");
    sim.set_input(InputVar::U, 0.8);
    assert_eq!(bits(&fmu.outputs()), bits(&sim_outputs(&sim)));
    // After initialization, a set input without doStep is visible at once (docs/importers.md, item 7).
    fmu.init();
    assert_eq!(fmu.set_real(&[vr("U")], &[-0.3]), fmi2OK);
    sim.set_input(InputVar::U, -0.3);
    assert_eq!(bits(&fmu.outputs()), bits(&sim_outputs(&sim)));
    assert_eq!(fmu.real("U"), -0.3);
}

#[test]
fn tolerance_of_setup_experiment_is_the_solver_rtol() {
    // With a defined tolerance: that is the rtol.
    let fmu = Fmu::new("tol");
    assert_eq!(fmu.setup(Some(1e-3), 0.0, None), fmi2OK);
    assert_eq!(fmu.enter_init(), fmi2OK);
    assert_eq!(fmu.exit_init(), fmi2OK);
    let mut sim = Simulation::new(Params::default(), 1e-3, 0.0).expect("valid");
    for fmu_u in [1.0, 0.2] {
        assert_eq!(fmu.set_real(&[vr("U")], &[fmu_u]), fmi2OK);
        sim.set_input(InputVar::U, fmu_u);
    }
    assert_eq!(fmu.do_step(0.0, 0.5), fmi2OK);
    sim.do_step(0.5).expect("step");
    let loose = fmu.outputs();
    assert_eq!(bits(&loose), bits(&sim_outputs(&sim)));
    // Without: the rtol parameter.
    let fmu = Fmu::new("rtol");
    assert_eq!(fmu.set_real(&[vr("rtol")], &[1e-8]), fmi2OK);
    fmu.init();
    let p = Params {
        rtol: 1e-8,
        ..Params::default()
    };
    let mut sim = Simulation::new(p, 1e-8, 0.0).expect("valid");
    assert_eq!(fmu.set_real(&[vr("U")], &[1.0]), fmi2OK);
    sim.set_input(InputVar::U, 1.0);
    assert_eq!(fmu.do_step(0.0, 0.5), fmi2OK);
    sim.do_step(0.5).expect("step");
    assert_eq!(bits(&fmu.outputs()), bits(&sim_outputs(&sim)));
    // The two tolerances do give different numbers (so the test can tell them apart).
    let fmu = Fmu::new("tol-default");
    fmu.init();
    assert_eq!(fmu.set_real(&[vr("U")], &[0.2]), fmi2OK);
    assert_eq!(fmu.do_step(0.0, 0.5), fmi2OK);
    assert_ne!(bits(&fmu.outputs()), bits(&loose));
}

#[test]
fn input_derivative_ramps_u_within_one_step_only() {
    let fmu = Fmu::new("ramp");
    fmu.init();
    let mut sim = Simulation::new(Params::default(), 1e-6, 0.0).expect("valid");
    assert_eq!(
        fmu.set_input_derivatives(&[vr("U"), vr("F_tip_y")], &[1, 1], &[2.0, 1e-6]),
        fmi2OK
    );
    sim.set_input_derivative(InputVar::U, 2.0);
    sim.set_input_derivative(InputVar::FTipY, 1e-6);
    assert_eq!(fmu.do_step(0.0, 0.25), fmi2OK);
    sim.do_step(0.25).expect("step");
    assert_eq!(bits(&fmu.outputs()), bits(&sim_outputs(&sim)));
    assert_eq!(fmu.real("U").to_bits(), sim.input(InputVar::U).to_bits());
    // The next step holds the input (the slope was for one step).
    assert_eq!(fmu.do_step(0.25, 0.25), fmi2OK);
    sim.do_step(0.25).expect("step");
    assert_eq!(bits(&fmu.outputs()), bits(&sim_outputs(&sim)));

    assert_eq!(
        fmu.set_input_derivatives(&[vr("U")], &[2], &[1.0]),
        fmi2Error
    );
    assert_eq!(
        fmu.last_message(),
        "fmi2SetRealInputDerivatives: derivative order 2 of U is not supported: inputs are interpolated linearly, order 1 only"
    );
    assert_eq!(
        fmu.set_input_derivatives(&[vr("i")], &[1], &[1.0]),
        fmi2Error
    );
    assert!(
        fmu.last_message()
            .ends_with("i (value reference 3) is not an input"),
        "{}",
        fmu.last_message()
    );
}

#[test]
fn do_step_time_handling() {
    let fmu = Fmu::new("time");
    assert_eq!(fmu.setup(None, 0.0, Some(0.3)), fmi2OK);
    assert_eq!(fmu.enter_init(), fmi2OK);
    assert_eq!(fmu.exit_init(), fmi2OK);
    for (h, text) in [
        (0.0, "0"),
        (-0.1, "-0.1"),
        (f64::NAN, "NaN"),
        (f64::INFINITY, "inf"),
    ] {
        assert_eq!(fmu.do_step(0.0, h), fmi2Error);
        assert_eq!(
            fmu.last_message(),
            format!("fmi2DoStep: communicationStepSize {text} must be positive and finite")
        );
    }
    assert_eq!(fmu.do_step(5.0, 0.1), fmi2Error);
    assert_eq!(
        fmu.last_message(),
        "fmi2DoStep: currentCommunicationPoint 5 is not the FMU's time 0"
    );
    // 0.1 + 0.1 + 0.1 = 0.30000000000000004 > stopTime 0.3: numerically equal, accepted.
    let mut t = 0.0;
    for _ in 0..3 {
        assert_eq!(fmu.do_step(t, 0.1), fmi2OK, "{:?}", fmu.messages());
        t += 0.1;
    }
    assert!(t > 0.3);
    assert_eq!(fmu.do_step(t, 0.1), fmi2Error);
    assert!(
        fmu.last_message().contains("past stopTime 0.3"),
        "{}",
        fmu.last_message()
    );
}

#[test]
fn drifting_communication_points_are_accepted_and_resynchronised() {
    // FMPy's scheme: next = start + (n+1)·dt, step = next − time, time = next.
    let fmu = Fmu::new("drift");
    fmu.init();
    let dt = 1.0 / 60.0;
    let mut time = 0.0;
    for n in 0..600 {
        let next = (n + 1) as f64 * dt;
        assert_eq!(
            fmu.do_step(time, next - time),
            fmi2OK,
            "step {n}: {:?}",
            fmu.messages()
        );
        time = next;
        let (s, lst) = fmu.last_successful_time();
        assert_eq!(s, fmi2OK);
        assert!(
            (lst - next).abs() <= 4.0 * f64::EPSILON * next,
            "{lst} vs {next}"
        );
    }
}

#[test]
fn empty_batches_accept_null_and_nonempty_null_is_named() {
    let fmu = Fmu::new("nulls");
    fmu.init();
    // SAFETY: NULL arrays with and without length; the FMU checks them.
    unsafe {
        assert_eq!(fmi2GetReal(fmu.c, null(), 0, null_mut()), fmi2OK);
        assert_eq!(fmi2SetReal(fmu.c, null(), 0, null()), fmi2OK);
        let vrs = [vr("i")];
        assert_eq!(fmi2GetReal(fmu.c, vrs.as_ptr(), 1, null_mut()), fmi2Error);
        assert_eq!(
            fmu.last_message(),
            "fmi2GetReal: argument value[] is NULL but its length is 1"
        );
        assert_eq!(fmi2SetInteger(fmu.c, null(), 2, null()), fmi2Error);
        assert_eq!(
            fmu.last_message(),
            "fmi2SetInteger: argument vr[] is NULL but its length is 2"
        );
        assert_eq!(fmi2DoStep(null_mut(), 0.0, 0.1, 0), fmi2Error);
        let vrs = [vr("U")];
        let mut s: [*const c_char; 1] = [null()];
        assert_eq!(
            fmi2GetString(fmu.c, vrs.as_ptr(), 1, s.as_mut_ptr()),
            fmi2Error
        );
        assert_eq!(
            fmu.last_message(),
            format!(
                "fmi2GetString: this FMU has no String variables (value reference {})",
                vr("U")
            )
        );
    }
}

#[test]
fn start_time_other_than_zero() {
    let fmu = Fmu::new("t0");
    assert_eq!(fmu.setup(None, 10.0, Some(10.5)), fmi2OK);
    assert_eq!(fmu.enter_init(), fmi2OK);
    assert_eq!(fmu.exit_init(), fmi2OK);
    let mut sim = Simulation::new(Params::default(), 1e-6, 10.0).expect("valid");
    assert_eq!(fmu.set_real(&[vr("U")], &[1.0]), fmi2OK);
    sim.set_input(InputVar::U, 1.0);
    for k in 0..2 {
        assert_eq!(fmu.do_step(10.0 + 0.25 * k as f64, 0.25), fmi2OK);
        sim.do_step(0.25).expect("step");
    }
    assert_eq!(bits(&fmu.outputs()), bits(&sim_outputs(&sim)));
    assert_eq!(fmu.last_successful_time(), (fmi2OK, 10.5));
    assert_eq!(fmu.do_step(0.0, 0.25), fmi2Error);
    assert_eq!(
        fmu.last_message(),
        "fmi2DoStep: currentCommunicationPoint 0 is not the FMU's time 10.5"
    );
    assert_eq!(fmu.setup(None, f64::NAN, None), fmi2Error);
    assert_eq!(fmu.reset(), fmi2OK);
    assert_eq!(fmu.setup(None, 1.0, Some(0.5)), fmi2Error);
    assert_eq!(
        fmu.last_message(),
        "fmi2SetupExperiment: stopTime 0.5 must be finite and not before startTime 1"
    );
    assert_eq!(fmu.setup(Some(-1e-6), 0.0, None), fmi2Error);
    assert_eq!(
        fmu.last_message(),
        "fmi2SetupExperiment: tolerance -0.000001 must be positive and finite"
    );
}

#[test]
fn clamp_warnings_are_logged_once_per_law_and_run_with_fmi2_warning() {
    let fmu = Fmu::new("clamp");
    for run in 0..2 {
        assert_eq!(fmu.set_real(&[vr("U")], &[2.5]), fmi2OK);
        assert_eq!(fmu.setup(None, 0.0, None), fmi2OK);
        assert_eq!(fmu.enter_init(), fmi2OK);
        let mut statuses = vec![fmu.exit_init()];
        let mut t = 0.0;
        for _ in 0..40 {
            statuses.push(fmu.do_step(t, 0.05));
            t += 0.05;
        }
        let warnings: Vec<Record> = fmu
            .records()
            .into_iter()
            .filter(|r| r.status == fmi2Warning)
            .collect();
        assert!(
            !warnings.is_empty(),
            "run {run}: U = 2.5 V is beyond the fitted laws"
        );
        let mut texts: Vec<&str> = warnings.iter().map(|r| r.message.as_str()).collect();
        for r in &warnings {
            assert_eq!(r.category, "logStatusWarning");
            assert!(
                r.message.contains("beyond its characterized range"),
                "{}",
                r.message
            );
        }
        let n = texts.len();
        texts.sort();
        texts.dedup();
        assert_eq!(texts.len(), n, "each law warned once per run: {texts:?}");
        // A call that logged a warning returned fmi2Warning, the others fmi2OK.
        let warned = statuses.iter().filter(|&&s| s == fmi2Warning).count();
        assert!((1..=4).contains(&warned), "{statuses:?}");
        assert!(n <= 4, "{texts:?}");
        assert!(statuses.iter().all(|&s| s == fmi2OK || s == fmi2Warning));
        assert_eq!(*statuses.last().expect("steps"), fmi2OK, "{statuses:?}");
        fmu.clear_log();
        assert_eq!(fmu.reset(), fmi2OK);
    }
    assert_eq!(fmu.setup(Some(0.5), 0.0, None), fmi2Warning);
    assert_eq!(
        fmu.last_message(),
        "fmi2SetupExperiment: tolerance 5e-1 is outside [1e-14, 1e-1]; using 1e-1"
    );
    assert_eq!(fmu.records().last().map(|r| r.status), Some(fmi2Warning));
}

/// What the FMU Compliance Checker does at every output point: read every variable with
/// the getter of its type. Must succeed in every state where getters are allowed.
#[test]
fn every_variable_reads_in_every_state_like_the_compliance_checker() {
    use trilayer_fmu::variables::VarType;
    let read_all = |fmu: &Fmu, when: &str| {
        for v in variables() {
            let s = match v.ty {
                VarType::Real => fmu.get_real(&[v.vr]).0,
                VarType::Integer => fmu.get_integer(&[v.vr]).0,
                VarType::Boolean => fmu.get_boolean(&[v.vr]).0,
            };
            assert_eq!(s, fmi2OK, "{} {when}: {:?}", v.name, fmu.messages());
        }
        let (s, values) = fmu.get_real(
            &variables()
                .iter()
                .filter(|v| v.ty == VarType::Real)
                .map(|v| v.vr)
                .collect::<Vec<_>>(),
        );
        assert_eq!(s, fmi2OK);
        assert!(values.iter().all(|x| x.is_finite()), "{when}");
    };
    let fmu = Fmu::new("checker");
    read_all(&fmu, "instantiated");
    assert_eq!(fmu.setup(None, 0.0, Some(0.1)), fmi2OK);
    assert_eq!(fmu.enter_init(), fmi2OK);
    read_all(&fmu, "initializationMode");
    assert_eq!(fmu.exit_init(), fmi2OK);
    read_all(&fmu, "stepComplete at t0");
    assert_eq!(fmu.set_real(&[vr("U")], &[1.0]), fmi2OK);
    assert_eq!(fmu.do_step(0.0, 0.1), fmi2OK);
    read_all(&fmu, "stepComplete");
    assert_eq!(fmu.terminate(), fmi2OK);
    read_all(&fmu, "terminated");
}

/// The state variables of the table (`Q_cell[k]`, `theta[k]`, `omega[k]`, `der(...)`) name the
/// default state vector (n = 5, with inertia). A Co-Simulation instance with other
/// parameters must still answer a read of every Real variable, as importers that observe
/// all variables do (libcosim): those entries are NaN, every other one is as before.
#[test]
fn reading_every_real_variable_works_under_any_state_layout() {
    let all: Vec<u32> = trilayer_fmu::variables::variables()
        .iter()
        .filter(|v| v.ty == trilayer_fmu::variables::VarType::Real)
        .map(|v| v.vr)
        .collect();
    let states: Vec<u32> = all
        .iter()
        .copied()
        .filter(|&r| {
            let name = &trilayer_fmu::variables::variables()[r as usize].name;
            ["Q_cell[", "theta[", "omega[", "der("]
                .iter()
                .any(|p| name.starts_with(p))
        })
        .collect();
    assert!(states.len() >= 22, "the default state vector's variables");
    for (n, massless) in [(5, false), (5, true), (10, false), (2, false)] {
        let fmu = Fmu::new("layout");
        assert_eq!(fmu.set_integer(&[vr("n")], &[n]), fmi2OK);
        assert_eq!(
            fmu.set_boolean(&[vr("massless")], &[massless as i32]),
            fmi2OK
        );
        assert_eq!(fmu.set_real(&[vr("U")], &[1.0]), fmi2OK);
        fmu.init();
        assert_eq!(fmu.do_step(0.0, 0.01), fmi2OK);
        let (st, values) = fmu.get_real(&all);
        assert_eq!(
            st,
            fmi2OK,
            "n = {n}, massless = {massless}: {}",
            fmu.last_message()
        );
        for (r, x) in all.iter().zip(&values) {
            let default_layout = n == 5 && !massless;
            if states.contains(r) && !default_layout {
                assert!(
                    x.is_nan(),
                    "vr {r} under n = {n}, massless = {massless}: {x}"
                );
            } else {
                assert!(
                    x.is_finite(),
                    "vr {r} under n = {n}, massless = {massless}: {x}"
                );
            }
        }
    }
}
