//! Illegal call sequences through the C ABI: each returns fmi2Error with the exact log
//! line "fmi2X: illegal call sequence (state Y)" and leaves the instance as it was;
//! fmi2Reset from every state that allows it gives back the first run exactly; refused
//! variable accesses name the variable.

use std::ptr::null_mut;

use trilayer_testkit::abi2::*;
use trilayer_testkit::fmi::*;

#[derive(Clone, Copy, Debug)]
enum At {
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
}

fn fmu_at(at: At) -> Fmu {
    let fmu = Fmu::new("order");
    match at {
        At::Instantiated => {}
        At::InitializationMode => assert_eq!(fmu.enter_init(), fmi2OK),
        At::StepComplete => fmu.init(),
        At::Terminated => {
            fmu.init();
            assert_eq!(fmu.do_step(0.0, 0.1), fmi2OK);
            assert_eq!(fmu.terminate(), fmi2OK);
        }
    }
    fmu.clear_log();
    fmu
}

fn state_name(at: At) -> &'static str {
    match at {
        At::Instantiated => "instantiated",
        At::InitializationMode => "initializationMode",
        At::StepComplete => "stepComplete",
        At::Terminated => "terminated",
    }
}

/// `call` on an instance in state `at` must be refused with the exact line.
fn assert_illegal(at: At, function: &str, call: impl Fn(&Fmu) -> fmi2Status) {
    let fmu = fmu_at(at);
    assert_eq!(call(&fmu), fmi2Error, "{function} in {at:?}");
    let records = fmu.records();
    assert_eq!(records.len(), 1, "{records:?}");
    assert_eq!(records[0].status, fmi2Error);
    assert_eq!(records[0].category, "logStatusError");
    assert_eq!(
        records[0].message,
        format!(
            "{function}: illegal call sequence (state {})",
            state_name(at)
        )
    );
}

#[test]
fn do_step_outside_step_complete() {
    for at in [At::Instantiated, At::InitializationMode, At::Terminated] {
        assert_illegal(at, "fmi2DoStep", |f| f.do_step(0.0, 0.1));
    }
}

#[test]
fn initialization_calls_out_of_order() {
    for at in [At::InitializationMode, At::StepComplete, At::Terminated] {
        assert_illegal(at, "fmi2EnterInitializationMode", Fmu::enter_init);
        assert_illegal(at, "fmi2SetupExperiment", |f| f.setup(None, 0.0, None));
    }
    for at in [At::Instantiated, At::StepComplete, At::Terminated] {
        assert_illegal(at, "fmi2ExitInitializationMode", Fmu::exit_init);
    }
    for at in [At::Instantiated, At::InitializationMode, At::Terminated] {
        assert_illegal(at, "fmi2Terminate", Fmu::terminate);
    }
}

#[test]
fn setters_and_status_queries_out_of_order() {
    assert_illegal(At::Terminated, "fmi2SetReal", |f| {
        f.set_real(&[vr("U")], &[1.0])
    });
    assert_illegal(At::Terminated, "fmi2SetInteger", |f| {
        f.set_integer(&[vr("n")], &[2])
    });
    assert_illegal(At::Terminated, "fmi2SetBoolean", |f| {
        f.set_boolean(&[vr("massless")], &[1])
    });
    assert_illegal(At::Terminated, "fmi2SetRealInputDerivatives", |f| {
        f.set_input_derivatives(&[vr("U")], &[1], &[1.0])
    });
    for at in [At::Instantiated, At::InitializationMode] {
        assert_illegal(at, "fmi2GetRealStatus", |f| f.last_successful_time().0);
        assert_illegal(at, "fmi2GetBooleanStatus", |f| {
            let mut b = 0;
            // SAFETY: `b` is writable.
            unsafe { fmi2GetBooleanStatus(f.c, fmi2Terminated, &mut b) }
        });
    }
    assert_illegal(At::Instantiated, "fmi2GetDirectionalDerivative", |f| {
        // SAFETY: NULL arrays of length 0.
        unsafe {
            fmi2GetDirectionalDerivative(
                f.c,
                std::ptr::null(),
                0,
                std::ptr::null(),
                0,
                std::ptr::null(),
                null_mut(),
            )
        }
    });
    assert_illegal(At::Instantiated, "fmi2GetRealOutputDerivatives", |f| {
        // SAFETY: NULL arrays of length 0.
        unsafe {
            fmi2GetRealOutputDerivatives(f.c, std::ptr::null(), 0, std::ptr::null(), null_mut())
        }
    });
}

#[test]
fn a_refused_call_leaves_the_instance_usable() {
    let fmu = fmu_at(At::InitializationMode);
    assert_eq!(fmu.enter_init(), fmi2Error);
    assert_eq!(fmu.do_step(0.0, 0.1), fmi2Error);
    assert_eq!(fmu.exit_init(), fmi2OK);
    assert_eq!(fmu.do_step(0.0, 0.1), fmi2OK);
    assert_eq!(fmu.last_successful_time(), (fmi2OK, 0.1));
}

/// One fixed experiment: U = 1 V for 0.3 s then −0.5 V, 10 steps of 0.05 s.
fn run(fmu: &Fmu) -> Vec<Vec<f64>> {
    assert_eq!(fmu.setup(Some(1e-6), 0.0, Some(0.5)), fmi2OK);
    assert_eq!(fmu.set_real(&[vr("U")], &[1.0]), fmi2OK);
    assert_eq!(fmu.enter_init(), fmi2OK);
    assert_eq!(fmu.exit_init(), fmi2OK);
    let mut rows = vec![fmu.outputs()];
    let mut t = 0.0;
    for k in 0..10 {
        if k == 6 {
            assert_eq!(fmu.set_real(&[vr("U")], &[-0.5]), fmi2OK);
        }
        assert_eq!(fmu.do_step(t, 0.05), fmi2OK);
        t += 0.05;
        rows.push(fmu.outputs());
    }
    rows
}

fn bits2(rows: &[Vec<f64>]) -> Vec<Vec<u64>> {
    rows.iter().map(|r| bits(r)).collect()
}

#[test]
fn reset_from_every_state_reproduces_the_first_run() {
    let first = bits2(&run(&Fmu::new("first")));
    for at in [
        At::Instantiated,
        At::InitializationMode,
        At::StepComplete,
        At::Terminated,
    ] {
        let fmu = fmu_at(at);
        // Leave something behind that reset must undo: a parameter where still allowed,
        // an input everywhere it may be set.
        if matches!(at, At::Instantiated | At::InitializationMode) {
            assert_eq!(fmu.set_real(&[vr("zeta")], &[0.9]), fmi2OK);
        }
        if !matches!(at, At::Terminated) {
            assert_eq!(fmu.set_real(&[vr("U")], &[0.7]), fmi2OK);
        }
        assert_eq!(fmu.reset(), fmi2OK, "reset in {at:?}");
        assert_eq!(fmu.real("zeta"), 0.39);
        assert_eq!(fmu.real("U"), 0.0);
        assert_eq!(bits2(&run(&fmu)), first, "rerun after reset in {at:?}");
        // And once more, from the end of that rerun.
        assert_eq!(fmu.reset(), fmi2OK);
        assert_eq!(bits2(&run(&fmu)), first);
    }
}

#[test]
fn refused_variable_accesses_name_the_variable() {
    let fmu = fmu_at(At::StepComplete);
    let cases: Vec<(fmi2Status, String)> = vec![
        (fmu.set_real(&[9999], &[1.0]), "fmi2SetReal: unknown value reference 9999".into()),
        (fmu.get_real(&[9999]).0, "fmi2GetReal: unknown value reference 9999".into()),
        (
            fmu.get_real(&[vr("n")]).0,
            format!("fmi2GetReal: variable n (value reference {}) is Integer, not Real", vr("n")),
        ),
        (
            fmu.set_boolean(&[vr("U")], &[1]),
            format!("fmi2SetBoolean: variable U (value reference {}) is Real, not Boolean", vr("U")),
        ),
        (
            fmu.set_real(&[vr("i")], &[1.0]),
            format!("fmi2SetReal: output i (value reference {}) cannot be set", vr("i")),
        ),
        (
            fmu.set_real(&[vr("f_1")], &[1.0]),
            format!("fmi2SetReal: calculated parameter f_1 (value reference {}) cannot be set", vr("f_1")),
        ),
        (
            fmu.set_real(&[vr("U")], &[f64::NAN]),
            format!("fmi2SetReal: value NaN for U (value reference {}) is not finite", vr("U")),
        ),
        (
            fmu.set_integer(&[vr("n")], &[3]),
            format!(
                "fmi2SetInteger: fixed parameter n (value reference {}) cannot be set in state stepComplete; only before fmi2ExitInitializationMode",
                vr("n")
            ),
        ),
    ];
    for (status, expected) in cases {
        assert_eq!(status, fmi2Error, "{expected}");
        assert!(
            fmu.messages().contains(&expected),
            "{expected} not in {:?}",
            fmu.messages()
        );
    }
    // A batch with one bad entry writes nothing and sets nothing.
    assert_eq!(fmu.set_real(&[vr("U"), vr("i")], &[0.9, 1.0]), fmi2Error);
    assert_eq!(fmu.real("U"), 0.0);
    let (s, out) = fmu.get_real(&[vr("U"), 9999]);
    assert_eq!(s, fmi2Error);
    assert!(out.iter().all(|x| x.is_nan()), "outputs untouched on error");
}
