//! A communication step the solver cannot finish: fmi2Discard with the reason in the
//! log, fmi2LastSuccessfulTime and fmi2Terminated answer, the instance is in stepFailed
//! (doStep and setters refused, getters and terminate allowed), and a saved FMU state
//! brings it back to stepComplete to continue.
//!
//! Scenario: an undamped beam (zeta = 0, n = 1, f_1 ≈ 15 Hz) asked to step 10^4 s at
//! once; resolving ~10^5 oscillations needs more than the per-doStep step limit.

use trilayer_testkit::abi2::fmi2GetBooleanStatus;
use trilayer_testkit::abi2::*;
use trilayer_testkit::fmi::*;

#[test]
fn solver_failure_is_a_discard_with_last_successful_time_and_a_restorable_state() {
    let fmu = Fmu::new("discard");
    assert_eq!(fmu.set_real(&[vr("zeta")], &[0.0]), fmi2OK);
    assert_eq!(fmu.set_integer(&[vr("n")], &[1]), fmi2OK);
    assert_eq!(fmu.set_real(&[vr("U")], &[1.0]), fmi2OK);
    fmu.init();
    assert_eq!(fmu.do_step(0.0, 0.1), fmi2OK);
    let (_, mut saved) = fmu.get_state();
    let after_save = {
        assert_eq!(fmu.do_step(0.1, 0.1), fmi2OK);
        let o = bits(&fmu.outputs());
        assert_eq!(fmu.set_state(saved), fmi2OK);
        o
    };
    fmu.clear_log();

    assert_eq!(fmu.do_step(0.1, 1e4), fmi2Discard);
    let r = fmu.records();
    let last = r.last().expect("a log line");
    assert_eq!(
        (last.status, last.category.as_str()),
        (fmi2Discard, "logStatusDiscard")
    );
    assert!(
        last.message
            .starts_with("fmi2DoStep: more than 100000 solver steps in one communication step"),
        "{}",
        last.message
    );
    let (s, t_last) = fmu.last_successful_time();
    assert_eq!(s, fmi2OK);
    assert!(t_last > 0.1 && t_last < 1e4 + 0.1, "{t_last}");
    assert!(last
        .message
        .ends_with(&format!("(last successful time {t_last} s)")));
    let mut terminated = fmi2True;
    // SAFETY: `terminated` is writable.
    let s = unsafe { fmi2GetBooleanStatus(fmu.c, fmi2Terminated, &mut terminated) };
    assert_eq!((s, terminated), (fmi2OK, fmi2False));

    // stepFailed: no more steps or inputs, but outputs (of the last accepted state).
    assert_eq!(fmu.do_step(t_last, 0.1), fmi2Error);
    assert_eq!(
        fmu.last_message(),
        "fmi2DoStep: illegal call sequence (state stepFailed)"
    );
    assert_eq!(fmu.set_real(&[vr("U")], &[0.0]), fmi2Error);
    assert!(fmu.outputs().iter().all(|x| x.is_finite()));

    // The saved state continues as if nothing had happened.
    assert_eq!(fmu.set_state(saved), fmi2OK);
    assert_eq!(fmu.do_step(0.1, 0.1), fmi2OK);
    assert_eq!(bits(&fmu.outputs()), after_save);
    assert_eq!(fmu.free_state(&mut saved), fmi2OK);

    // Terminate is allowed from stepFailed too.
    assert_eq!(fmu.do_step(0.2, 1e4), fmi2Discard);
    assert_eq!(fmu.terminate(), fmi2OK);
}
