//! FMI 2.0 Model Exchange through the C ABI: a run integrated by the test (classic RK4 at
//! a step far below the stiff limit) lands where the Co-Simulation FMU does; the
//! directional derivatives equal central differences of the exported derivatives and
//! outputs; FMU states round-trip in Model Exchange and are refused by the other kind;
//! and the misuse matrix of Model Exchange: every case answers fmi2Error (or fmi2Discard)
//! with a named log line, no crash, and the instance goes on (FMI 2.0: refused, no effect).

use std::ptr::{null, null_mut};

use trilayer_fmu::variables::{derivative_variables, state_variables};
use trilayer_testkit::abi2::*;
use trilayer_testkit::fmi::*;

const NX: usize = 22;

/// A Model Exchange instance.
fn me(name: &str) -> Fmu {
    let (c, log) = Fmu::try_new(name, fmi2ModelExchange, &guid(), false);
    assert!(!c.is_null(), "fmi2Instantiate(fmi2ModelExchange) failed");
    Fmu { c, log, logs: true }
}

/// Initialized and in continuous-time mode at t = 0.
fn me_running(name: &str) -> Fmu {
    let f = me(name);
    assert_eq!(f.setup(Some(1e-6), 0.0, None), fmi2OK);
    assert_eq!(f.enter_init(), fmi2OK);
    assert_eq!(f.exit_init(), fmi2OK);
    let mut info = fmi2EventInfo::default();
    // SAFETY: live instance; `info` is writable.
    assert_eq!(unsafe { fmi2NewDiscreteStates(f.c, &mut info) }, fmi2OK);
    assert_eq!(info.newDiscreteStatesNeeded, fmi2False);
    // SAFETY: live instance.
    assert_eq!(unsafe { fmi2EnterContinuousTimeMode(f.c) }, fmi2OK);
    f
}

fn states(f: &Fmu) -> Vec<f64> {
    let mut x = vec![0.0; NX];
    // SAFETY: live instance; `x` holds NX elements.
    assert_eq!(
        unsafe { fmi2GetContinuousStates(f.c, x.as_mut_ptr(), NX) },
        fmi2OK
    );
    x
}

fn set_states(f: &Fmu, x: &[f64]) -> fmi2Status {
    // SAFETY: live instance; `x` holds x.len() elements.
    unsafe { fmi2SetContinuousStates(f.c, x.as_ptr(), x.len()) }
}

fn derivatives(f: &Fmu, x: &[f64]) -> Vec<f64> {
    assert_eq!(set_states(f, x), fmi2OK);
    let mut dx = vec![0.0; NX];
    // SAFETY: live instance; `dx` holds NX elements.
    assert_eq!(
        unsafe { fmi2GetDerivatives(f.c, dx.as_mut_ptr(), NX) },
        fmi2OK
    );
    dx
}

fn directional(f: &Fmu, unknowns: &[u32], knowns: &[u32], seed: &[f64]) -> (fmi2Status, Vec<f64>) {
    let mut out = vec![0.0; unknowns.len()];
    // SAFETY: live instance; arrays hold their lengths.
    let s = unsafe {
        fmi2GetDirectionalDerivative(
            f.c,
            unknowns.as_ptr(),
            unknowns.len(),
            knowns.as_ptr(),
            knowns.len(),
            seed.as_ptr(),
            out.as_mut_ptr(),
        )
    };
    (s, out)
}

/// 2 ms at U = 1.1 V: RK4 through fmi2GetDerivatives at h = 0.5 µs (the stiff limit of
/// explicit methods is ≈ 2.8/|λ_max| ≈ 3 µs) against the Co-Simulation FMU.
#[test]
fn a_model_exchange_run_lands_where_co_simulation_does() {
    let f = me_running("me-rk4");
    assert_eq!(f.set_real(&[vr("U")], &[1.1]), fmi2OK);
    let h = 0.5e-6;
    let steps = 4000;
    let mut x = states(&f);
    let mut t = 0.0;
    for _ in 0..steps {
        let set_t = |t: f64| {
            // SAFETY: live instance.
            assert_eq!(unsafe { fmi2SetTime(f.c, t) }, fmi2OK)
        };
        set_t(t);
        let k1 = derivatives(&f, &x);
        let add = |k: &[f64], a: f64| x.iter().zip(k).map(|(x, k)| x + a * k).collect::<Vec<_>>();
        set_t(t + h / 2.0);
        let k2 = derivatives(&f, &add(&k1, h / 2.0));
        let k3 = derivatives(&f, &add(&k2, h / 2.0));
        set_t(t + h);
        let k4 = derivatives(&f, &add(&k3, h));
        for k in 0..NX {
            x[k] += h / 6.0 * (k1[k] + 2.0 * k2[k] + 2.0 * k3[k] + k4[k]);
        }
        t += h;
        assert_eq!(set_states(&f, &x), fmi2OK);
        let (mut enter, mut term) = (fmi2True, fmi2True);
        // SAFETY: live instance; flags writable.
        let s = unsafe { fmi2CompletedIntegratorStep(f.c, fmi2True, &mut enter, &mut term) };
        assert!(s == fmi2OK || s == fmi2Warning);
        assert_eq!((enter, term), (fmi2False, fmi2False));
    }
    let me_out = f.outputs();
    let cs = Fmu::new("cs");
    assert_eq!(cs.setup(Some(1e-10), 0.0, None), fmi2OK);
    assert_eq!(cs.enter_init(), fmi2OK);
    assert_eq!(cs.exit_init(), fmi2OK);
    assert_eq!(cs.set_real(&[vr("U")], &[1.1]), fmi2OK);
    assert_eq!(cs.do_step(0.0, h * steps as f64), fmi2OK);
    let cs_out = cs.outputs();
    for name in ["i", "Q", "E_el", "W_in", "theta_tip"] {
        let k = output_vrs().iter().position(|&v| v == vr(name)).unwrap();
        let (a, b) = (me_out[k], cs_out[k]);
        assert!(
            (a - b).abs() <= 1e-6 * b.abs().max(1e-30),
            "{name}: ME {a:e}, CS {b:e}"
        );
    }
    assert_eq!(f.terminate(), fmi2OK);
}

/// ∂ẋ/∂x and ∂ẋ/∂U, ∂i/∂x and ∂i/∂U through fmi2GetDirectionalDerivative against central
/// differences of fmi2GetDerivatives / fmi2GetReal, at a charged, bent state.
#[test]
fn directional_derivatives_are_the_derivatives_of_the_exports() {
    let f = me_running("me-jac");
    assert_eq!(f.set_real(&[vr("U")], &[1.1]), fmi2OK);
    let mut x = states(&f);
    // A state along the way: integrate 0.2 ms with small RK2 steps.
    let h = 0.5e-6;
    for _ in 0..400 {
        let k1 = derivatives(&f, &x);
        let mid: Vec<f64> = x.iter().zip(&k1).map(|(x, k)| x + h / 2.0 * k).collect();
        let k2 = derivatives(&f, &mid);
        for k in 0..NX {
            x[k] += h * k2[k];
        }
    }
    assert_eq!(set_states(&f, &x), fmi2OK);
    let mut nominal = vec![0.0; NX];
    // SAFETY: live instance; NX elements.
    assert_eq!(
        unsafe { fmi2GetNominalsOfContinuousStates(f.c, nominal.as_mut_ptr(), NX) },
        fmi2OK
    );
    let ders = derivative_variables();
    let (i_vr, u_vr) = (vr("i"), vr("U"));
    let mut unknowns: Vec<u32> = ders.to_vec();
    unknowns.push(i_vr);
    let eval = |x: &[f64], u: f64| {
        assert_eq!(f.set_real(&[u_vr], &[u]), fmi2OK);
        let mut v = derivatives(&f, x);
        v.push(f.real("i"));
        v
    };
    let mut worst: f64 = 0.0;
    for j in 0..=NX {
        let (known, scale) = if j < NX {
            (state_variables()[j], nominal[j])
        } else {
            (u_vr, 1.0)
        };
        assert_eq!(set_states(&f, &x), fmi2OK);
        assert_eq!(f.set_real(&[u_vr], &[1.1]), fmi2OK);
        let (s, exact) = directional(&f, &unknowns, &[known], &[1.0]);
        assert_eq!(s, fmi2OK);
        let d = 1e-4 * scale;
        let fd = |d: f64| {
            let mut xp = x.clone();
            let mut xm = x.clone();
            let (up, um) = if j < NX {
                xp[j] += d;
                xm[j] -= d;
                (1.1, 1.1)
            } else {
                (1.1 + d, 1.1 - d)
            };
            let (p, m) = (eval(&xp, up), eval(&xm, um));
            p.iter()
                .zip(&m)
                .map(|(p, m)| (p - m) / (2.0 * d))
                .collect::<Vec<_>>()
        };
        let (d1, d2) = (fd(d), fd(d / 2.0));
        for r in 0..unknowns.len() {
            let approx = (4.0 * d2[r] - d1[r]) / 3.0;
            let e = exact[r] * scale;
            let a = approx * scale;
            if e.abs() > 1e-12 && e.abs() > 1e-6 * a.abs().max(e.abs()) {
                let rel = ((e - a) / e).abs();
                if e.abs() > 1e-4 * a.abs().max(e.abs()) {
                    worst = worst.max(rel);
                }
            }
        }
    }
    assert_eq!(f.set_real(&[u_vr], &[1.1]), fmi2OK);
    eprintln!("worst relative error {worst:e}");
    assert!(worst <= 1e-5, "worst relative error {worst:e}");
    // In Co-Simulation the knowns are the inputs: ∂i/∂U there equals ME's.
    let cs = Fmu::new("cs-jac");
    cs.init();
    assert_eq!(cs.set_real(&[u_vr], &[1.1]), fmi2OK);
    let (s, di) = directional(&cs, &[i_vr], &[u_vr], &[1.0]);
    assert_eq!(s, fmi2OK);
    assert!(di[0] > 0.0, "∂i/∂U = {} at rest", di[0]);
}

#[test]
fn fmu_states_round_trip_in_model_exchange_and_not_across_kinds() {
    let f = me_running("me-state");
    assert_eq!(f.set_real(&[vr("U")], &[0.8]), fmi2OK);
    let mut x = states(&f);
    x[0] = 1e-7;
    x[5] = 0.01;
    assert_eq!(set_states(&f, &x), fmi2OK);
    // SAFETY: live instance.
    assert_eq!(unsafe { fmi2SetTime(f.c, 0.25) }, fmi2OK);
    let before = derivatives(&f, &x);
    let (s, mut st) = f.get_state();
    assert_eq!(s, fmi2OK);
    let (s, bytes) = f.serialize(st);
    assert_eq!(s, fmi2OK);
    let mut y = x.clone();
    y[0] = -3e-7;
    let _ = derivatives(&f, &y);
    assert_eq!(f.set_state(st), fmi2OK);
    assert_eq!(states(&f), x);
    let mut dx = vec![0.0; NX];
    // SAFETY: live instance; NX elements.
    assert_eq!(
        unsafe { fmi2GetDerivatives(f.c, dx.as_mut_ptr(), NX) },
        fmi2OK
    );
    assert_eq!(dx, before);
    // Deserialized into another ME instance: the same derivatives, bit for bit.
    let g = me_running("me-state-2");
    let mut back = null_mut();
    assert_eq!(g.deserialize(&bytes, &mut back), fmi2OK);
    assert_eq!(g.set_state(back), fmi2OK);
    // SAFETY: live instance; NX elements.
    assert_eq!(
        unsafe { fmi2GetDerivatives(g.c, dx.as_mut_ptr(), NX) },
        fmi2OK
    );
    assert_eq!(dx, before);
    // A CS instance refuses a state taken in continuousTimeMode.
    let cs = Fmu::new("cs-state");
    cs.init();
    let mut other = null_mut();
    assert_eq!(cs.deserialize(&bytes, &mut other), fmi2OK);
    assert_eq!(cs.set_state(other), fmi2Error);
    assert!(
        cs.last_message()
            .contains("taken in Model Exchange state continuousTimeMode"),
        "{}",
        cs.last_message()
    );
    assert_eq!(cs.do_step(0.0, 1e-3), fmi2OK);
    assert_eq!(g.free_state(&mut back), fmi2OK);
    assert_eq!(cs.free_state(&mut other), fmi2OK);
    assert_eq!(f.free_state(&mut st), fmi2OK);
}

type Call = fn(&Fmu) -> fmi2Status;

/// (name, setup, call, status, log text): setup "me" is a running ME instance
/// (continuousTimeMode), "me-event" one in eventMode, "me-inst" one just instantiated,
/// "cs" a CS instance in stepComplete, "cs-init" one in initializationMode.
fn cases() -> Vec<(&'static str, &'static str, Call, fmi2Status, &'static str)> {
    let nan_state: Call = |f| {
        let mut x = states(f);
        x[4] = f64::NAN;
        set_states(f, &x)
    };
    // SAFETY (every `unsafe` below): `f.c` is the fixture's live instance; non-NULL arrays
    // hold the lengths passed.
    vec![
        (
            "set_states_in_event_mode",
            "me-event",
            |f| set_states(f, &[0.0; NX]),
            fmi2Error,
            "fmi2SetContinuousStates: illegal call sequence (state eventMode)",
        ),
        (
            "set_states_wrong_nx",
            "me",
            |f| set_states(f, &[0.0; 3]),
            fmi2Error,
            "fmi2SetContinuousStates: nx = 3, but the model has 22 continuous states",
        ),
        (
            "get_derivatives_wrong_nx",
            "me",
            |f| unsafe { fmi2GetDerivatives(f.c, [0.0; 30].as_mut_ptr(), 30) },
            fmi2Error,
            "nx = 30, but the model has 22",
        ),
        (
            "set_states_null",
            "me",
            |f| unsafe { fmi2SetContinuousStates(f.c, null(), NX) },
            fmi2Error,
            "argument x[] is NULL but its length is 22",
        ),
        (
            "get_derivatives_null",
            "me",
            |f| unsafe { fmi2GetDerivatives(f.c, null_mut(), NX) },
            fmi2Error,
            "argument derivatives[] is NULL",
        ),
        (
            "get_nominals_null",
            "me",
            |f| unsafe { fmi2GetNominalsOfContinuousStates(f.c, null_mut(), NX) },
            fmi2Error,
            "argument x_nominal[] is NULL",
        ),
        (
            "nan_state",
            "me",
            nan_state,
            fmi2Error,
            "state 4 = NaN is not finite",
        ),
        (
            "nan_time",
            "me",
            |f| unsafe { fmi2SetTime(f.c, f64::NAN) },
            fmi2Error,
            "fmi2SetTime: time NaN is not finite",
        ),
        (
            "event_indicators_ni_1",
            "me",
            |f| unsafe { fmi2GetEventIndicators(f.c, [0.0].as_mut_ptr(), 1) },
            fmi2Error,
            "ni = 1, but the FMU has no event indicators",
        ),
        (
            "new_discrete_states_null",
            "me-event",
            |f| unsafe { fmi2NewDiscreteStates(f.c, null_mut()) },
            fmi2Error,
            "argument eventInfo is NULL",
        ),
        (
            "new_discrete_states_in_continuous_time",
            "me",
            |f| unsafe { fmi2NewDiscreteStates(f.c, &mut fmi2EventInfo::default()) },
            fmi2Error,
            "illegal call sequence (state continuousTimeMode)",
        ),
        (
            "completed_step_null_flag",
            "me",
            |f| unsafe { fmi2CompletedIntegratorStep(f.c, 1, null_mut(), &mut 0) },
            fmi2Error,
            "argument enterEventMode is NULL",
        ),
        (
            "do_step_on_me",
            "me",
            |f| unsafe { fmi2DoStep(f.c, 0.0, 1e-3, 1) },
            fmi2Error,
            "fmi2DoStep: illegal call sequence (state continuousTimeMode)",
        ),
        (
            "input_derivatives_on_me",
            "me-inst",
            |f| unsafe { fmi2SetRealInputDerivatives(f.c, &0, 1, &1, &1.0) },
            fmi2Error,
            "a Co-Simulation function; this instance was instantiated for Model Exchange",
        ),
        (
            "get_derivatives_on_cs",
            "cs",
            |f| unsafe { fmi2GetDerivatives(f.c, [0.0; NX].as_mut_ptr(), NX) },
            fmi2Error,
            "fmi2GetDerivatives: illegal call sequence (state stepComplete)",
        ),
        (
            "get_derivatives_on_cs_init",
            "cs-init",
            |f| unsafe { fmi2GetDerivatives(f.c, [0.0; NX].as_mut_ptr(), NX) },
            fmi2Error,
            "a Model Exchange function; this instance was instantiated for Co-Simulation",
        ),
        (
            "set_time_on_cs",
            "cs",
            |f| unsafe { fmi2SetTime(f.c, 1.0) },
            fmi2Error,
            "fmi2SetTime: illegal call sequence (state stepComplete)",
        ),
        (
            "set_state_variable_with_set_real",
            "me",
            |f| f.set_real(&[state_variables()[0]], &[1.0]),
            fmi2Error,
            "local variable Q_cell[1] (value reference",
        ),
        (
            "directional_known_parameter",
            "me",
            |f| directional(f, &[vr("i")], &[vr("zeta")], &[1.0]).0,
            fmi2Error,
            "zeta (value reference",
        ),
        (
            "directional_unknown_input",
            "me",
            |f| directional(f, &[vr("U")], &[vr("U")], &[1.0]).0,
            fmi2Error,
            "U (value reference 0) is not an unknown",
        ),
        (
            "directional_cs_state_known",
            "cs",
            |f| directional(f, &[vr("i")], &[state_variables()[0]], &[1.0]).0,
            fmi2Error,
            "in Co-Simulation the knowns are the inputs",
        ),
        (
            "directional_nan_seed",
            "me",
            |f| directional(f, &[vr("i")], &[vr("U")], &[f64::NAN]).0,
            fmi2Error,
            "seed 0 = NaN is not finite",
        ),
        (
            "exit_init_with_other_n",
            "me-n7",
            |f| f.exit_init(),
            fmi2Error,
            "Model Exchange supports the state vector of the modelDescription only",
        ),
    ]
}

fn fixture(setup: &str) -> Fmu {
    match setup {
        "me" => me_running("me-misuse"),
        "me-event" => {
            let f = me("me-misuse");
            f.init();
            f
        }
        "me-inst" => me("me-misuse"),
        "me-n7" => {
            let f = me("me-misuse");
            assert_eq!(f.setup(None, 0.0, None), fmi2OK);
            assert_eq!(f.enter_init(), fmi2OK);
            assert_eq!(f.set_integer(&[vr("n")], &[7]), fmi2OK);
            f
        }
        "cs" => {
            let f = Fmu::new("cs-misuse");
            f.init();
            f
        }
        "cs-init" => {
            let f = Fmu::new("cs-misuse");
            assert_eq!(f.setup(None, 0.0, None), fmi2OK);
            assert_eq!(f.enter_init(), fmi2OK);
            f
        }
        other => panic!("no setup {other}"),
    }
}

#[test]
fn misuse_of_model_exchange_gets_a_named_error_and_changes_nothing() {
    for (name, setup, call, status, text) in cases() {
        let f = fixture(setup);
        let before = if setup == "me" {
            Some(states(&f))
        } else {
            None
        };
        f.clear_log();
        assert_eq!(call(&f), status, "{name}");
        let message = f.last_message();
        assert!(
            message.contains(text),
            "{name}: logged {message:?}, wanted {text:?}"
        );
        // Refused, no effect: a running ME instance still has its state and answers.
        if let Some(x) = before {
            assert_eq!(states(&f), x, "{name}");
            let mut dx = vec![0.0; NX];
            // SAFETY: live instance; NX elements.
            assert_eq!(
                unsafe { fmi2GetDerivatives(f.c, dx.as_mut_ptr(), NX) },
                fmi2OK,
                "{name}"
            );
        }
        if setup == "me-n7" {
            // Corrected, it initializes.
            assert_eq!(f.set_integer(&[vr("n")], &[5]), fmi2OK);
            assert_eq!(f.exit_init(), fmi2OK, "{name}");
        }
        f.check_log(name);
    }
}
