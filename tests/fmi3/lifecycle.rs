//! The FMI 3.0 life cycle where it differs from FMI 2.0: fmi3Error ends in Terminated and
//! fmi3Reset recovers; the tolerance of fmi3EnterInitializationMode overrides rtol;
//! fmi3DoStep's outputs; the unsupported interface types; logging with loggingOn.

use std::ptr::{null, null_mut};

use trilayer_fmu::variables::time_value_reference;
use trilayer_testkit::abi3::*;
use trilayer_testkit::fmi::vr;
use trilayer_testkit::fmi3::*;

#[test]
fn an_invalid_parameter_ends_in_terminated_and_reset_recovers() {
    let f = Fmu3::new("param");
    assert_eq!(f.enter_init(None, 0.0, None), fmi3OK);
    assert_eq!(f.set_f64(&[vr("L")], &[-1.0]), fmi3OK);
    assert_eq!(f.exit_init(), fmi3Error);
    assert!(f.last_message().starts_with("fmi3ExitInitializationMode: "));
    // Terminated: no correcting the parameter in place (FMI 2.0 would allow it).
    assert_eq!(f.set_f64(&[vr("L")], &[0.01]), fmi3Error);
    assert_eq!(
        f.last_message(),
        "fmi3SetFloat64: illegal call sequence (state Terminated)"
    );
    let (st, l) = f.get_f64(&[vr("L")]);
    assert_eq!(
        (st, l),
        (fmi3OK, vec![-1.0]),
        "values stay readable in Terminated"
    );
    assert_eq!(f.reset(), fmi3OK);
    let (_, l) = f.get_f64(&[vr("L")]);
    let start = trilayer_fmu::variables::by_name("L").and_then(|v| v.start);
    assert_eq!(start, Some(trilayer_fmu::variables::Start::Real(l[0])));
    f.init();
    assert_eq!(f.do_step(0.0, 0.1), (fmi3OK, 0.1));
}

#[test]
fn time_is_the_independent_variable_and_do_step_reports_t_plus_h() {
    let f = Fmu3::new("time");
    let t = time_value_reference();
    assert_eq!(f.enter_init(None, 2.5, Some(3.0)), fmi3OK);
    assert_eq!(f.get_f64(&[t]), (fmi3OK, vec![2.5]));
    assert_eq!(f.exit_init(), fmi3OK);
    assert_eq!(f.do_step(2.5, 0.25), (fmi3OK, 2.75));
    assert_eq!(f.get_f64(&[t]), (fmi3OK, vec![2.75]));
    // Past stopTime: refused, and the error rule applies.
    assert_eq!(f.do_step(2.75, 0.5).0, fmi3Error);
    assert!(
        f.last_message().contains("past stopTime 3"),
        "{}",
        f.last_message()
    );
    assert_eq!(f.do_step(2.75, 0.25).0, fmi3Error);
}

#[test]
fn the_tolerance_of_enter_initialization_mode_overrides_rtol() {
    let coarse = Fmu3::new("coarse");
    let fine = Fmu3::new("fine");
    assert_eq!(coarse.enter_init(Some(1e-3), 0.0, None), fmi3OK);
    assert_eq!(fine.enter_init(Some(1e-9), 0.0, None), fmi3OK);
    for f in [&coarse, &fine] {
        assert_eq!(f.set_f64(&[vr("U")], &[1.0]), fmi3OK);
        assert_eq!(f.exit_init(), fmi3OK);
        assert_eq!(f.do_step(0.0, 1.0).0, fmi3OK);
    }
    let a = coarse.get_f64(&[vr("theta_tip")]).1[0];
    let b = fine.get_f64(&[vr("theta_tip")]).1[0];
    assert_ne!(
        a.to_bits(),
        b.to_bits(),
        "the tolerance reached the integrator"
    );
    assert!((a - b).abs() < 1e-2 * b.abs(), "{a} vs {b}");
    let clamped = Fmu3::new("clamped");
    assert_eq!(clamped.enter_init(Some(0.5), 0.0, None), fmi3Warning);
    assert!(clamped.last_message().contains("tolerance 5e-1 is outside"));
}

#[test]
fn other_interface_types_are_refused_with_the_reason() {
    let log = Box::new(Log::default());
    let env = &*log as *const Log as *mut std::ffi::c_void;
    let token = token();
    // SAFETY: strings NUL-terminated; `log` outlives the calls.
    let me = unsafe {
        fmi3InstantiateModelExchange(
            c"me".as_ptr(),
            token.as_ptr(),
            null(),
            false,
            true,
            env,
            Some(record),
        )
    };
    // Model Exchange is an interface of this FMU (tests/fmi3/model_exchange.rs).
    assert!(!me.is_null());
    // SAFETY: `me` is the live instance just made, freed once.
    unsafe { fmi3FreeInstance(me) };
    // SAFETY: as above.
    let se = unsafe {
        fmi3InstantiateScheduledExecution(
            c"se".as_ptr(),
            token.as_ptr(),
            null(),
            false,
            true,
            env,
            Some(record),
            None,
            None,
            None,
        )
    };
    assert!(se.is_null());
    let r = log.records.lock().map(|r| r.clone()).unwrap_or_default();
    assert_eq!(r.len(), 1);
    assert!(r[0]
        .message
        .starts_with("fmi3InstantiateScheduledExecution: Scheduled Execution is not supported"));
    assert!(r
        .iter()
        .all(|x| x.env == env as usize && x.status == fmi3Error));

    let f = Fmu3::new("cs");
    f.init();
    // SAFETY: a live instance; no array is read.
    let st = unsafe { fmi3EnterEventMode(f.c) };
    assert_eq!(st, fmi3Error);
    // Event Mode belongs to Model Exchange here: a Co-Simulation instance never reaches it.
    assert_eq!(
        f.last_message(),
        "fmi3EnterEventMode: illegal call sequence (state Step Mode)"
    );
}

/// The capabilities the modelDescription declares are enforced by the FMI 3.0 layer too,
/// named as FMI 3.0 spells them.
#[test]
fn undeclared_capabilities_are_refused_by_name() {
    let f = Fmu3::new("caps");
    f.init();
    // SAFETY: a live instance; no array is read.
    let st = unsafe { fmi3GetOutputDerivatives(f.c, null(), 0, null(), null_mut(), 0) };
    assert_eq!(st, fmi3Error);
    assert_eq!(
        f.last_message(),
        "fmi3GetOutputDerivatives: not provided: the modelDescription declares maxOutputDerivativeOrder=\"0\""
    );
}

#[test]
fn logging_off_means_no_log_message_until_set_debug_logging() {
    let f = Fmu3::try_new("quiet", &token(), false, false);
    assert!(!f.c.is_null());
    let (st, _) = f.get_f64(&[99_999]);
    assert_eq!(st, fmi3Error);
    assert!(f.records().is_empty(), "loggingOn = false: not even errors");
    assert_eq!(f.reset(), fmi3OK);
    // SAFETY: a live instance, no categories.
    assert_eq!(unsafe { fmi3SetDebugLogging(f.c, true, 0, null()) }, fmi3OK);
    let (st, _) = f.get_f64(&[99_999]);
    assert_eq!(st, fmi3Error);
    assert_eq!(
        f.last_message(),
        "fmi3GetFloat64: unknown value reference 99999"
    );
}

#[test]
fn a_discarded_step_reports_the_last_good_time_and_a_saved_state_recovers() {
    // An undamped one-element beam asked to step 10^4 s at once: more solver steps than
    // one doStep may take (as in the FMI 2.0 discard test).
    let f = Fmu3::new("discard");
    assert_eq!(f.set_f64(&[vr("zeta"), vr("U")], &[0.0, 1.0]), fmi3OK);
    assert_eq!(f.set_i32(&[vr("n")], &[1]), fmi3OK);
    f.init();
    assert_eq!(f.do_step(0.0, 0.1), (fmi3OK, 0.1));
    let (_, mut saved) = f.get_state();
    let (st, last) = f.do_step(0.1, 1e4);
    assert_eq!(st, fmi3Discard, "{:?}", f.messages());
    assert!(last > 0.1 && last < 1e4 + 0.1, "lastSuccessfulTime {last}");
    let r = f.records();
    assert_eq!(
        r.last().map(|x| x.category.as_str()),
        Some("logStatusDiscard")
    );
    // Time is the last good time; no further step from there, but Terminate is allowed.
    assert_eq!(f.get_f64(&[time_value_reference()]), (fmi3OK, vec![last]));
    // A saved state brings it back to Step Mode.
    assert_eq!(f.set_state(saved), fmi3OK);
    assert_eq!(f.do_step(0.1, 0.1), (fmi3OK, 0.2));
    assert_eq!(f.free_state(&mut saved), fmi3OK);
    let (st, _) = f.do_step(0.2, 1e4);
    assert_eq!(st, fmi3Discard);
    assert_eq!(f.do_step(last, 0.1).0, fmi3Error);
    assert!(f
        .last_message()
        .ends_with("(state Step Mode after a discarded step)"));
    assert_eq!(f.reset(), fmi3OK);
    let g = Fmu3::new("discard-terminate");
    assert_eq!(g.set_f64(&[vr("zeta"), vr("U")], &[0.0, 1.0]), fmi3OK);
    assert_eq!(g.set_i32(&[vr("n")], &[1]), fmi3OK);
    g.init();
    assert_eq!(g.do_step(0.0, 1e4).0, fmi3Discard);
    assert_eq!(g.terminate(), fmi3OK);
}
