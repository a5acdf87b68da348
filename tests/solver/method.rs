//! Rodas4 against exact solutions and published reference values: stiff benchmarks
//! (Robertson, Van der Pol), exact landing on stop times, the step size carried across
//! calls, and the restart after a discontinuity. (The order of the method and of its error
//! estimate and L-stability are unit tests in src/solver/tests.rs: they need fixed steps.)

use std::cell::Cell;
use std::rc::Rc;

use nalgebra::DMatrix;
use trilayer_fmu::solver::{DenseSystem, OdeSystem, Rodas4, Tolerances};
use trilayer_testkit::ode::{prothero_robinson, tolerances as tol};

fn robertson() -> impl OdeSystem {
    DenseSystem::new(
        3,
        |_t: f64, y: &[f64], f: &mut [f64]| {
            let r1 = 0.04 * y[0];
            let r2 = 1e4 * y[1] * y[2];
            let r3 = 3e7 * y[1] * y[1];
            f[0] = -r1 + r2;
            f[1] = r1 - r2 - r3;
            f[2] = r3;
        },
        |_t: f64, y: &[f64], j: &mut DMatrix<f64>| {
            j[(0, 0)] = -0.04;
            j[(0, 1)] = 1e4 * y[2];
            j[(0, 2)] = 1e4 * y[1];
            j[(1, 0)] = 0.04;
            j[(1, 1)] = -1e4 * y[2] - 6e7 * y[1];
            j[(1, 2)] = -1e4 * y[1];
            j[(2, 1)] = 6e7 * y[1];
        },
    )
}

#[test]
fn robertson_matches_the_reference_at_t_40() {
    // Reference: Hairer & Wanner II, §IV.10 (RADAU at tight tolerance).
    let reference = [
        0.715_827_068_719_4,
        9.185_534_764_557e-6,
        0.284_163_745_745_8,
    ];
    let mut sys = robertson();
    let mut s = Rodas4::new(
        3,
        Tolerances {
            rtol: 1e-9,
            atol: vec![1e-12, 1e-16, 1e-12],
        },
    );
    s.reset(0.0, &[1.0, 0.0, 0.0]);
    s.advance_to(&mut sys, 40.0, 100_000).unwrap();
    assert_eq!(s.t(), 40.0);
    for (k, (&y, &r)) in s.y().iter().zip(&reference).enumerate() {
        let rel = (y - r).abs() / r;
        assert!(rel < 1e-7, "y{k} = {y} vs {r}: rel {rel}");
    }
    // Rosenbrock stages with the exact Jacobian keep the linear invariant y1+y2+y3 = 1.
    let sum: f64 = s.y().iter().sum();
    assert!((sum - 1.0).abs() < 1e-13, "invariant drift {}", sum - 1.0);
}

fn van_der_pol(eps: f64) -> impl OdeSystem {
    DenseSystem::new(
        2,
        move |_t: f64, y: &[f64], f: &mut [f64]| {
            f[0] = y[1];
            f[1] = ((1.0 - y[0] * y[0]) * y[1] - y[0]) / eps;
        },
        move |_t: f64, y: &[f64], j: &mut DMatrix<f64>| {
            j[(0, 1)] = 1.0;
            j[(1, 0)] = (-2.0 * y[0] * y[1] - 1.0) / eps;
            j[(1, 1)] = (1.0 - y[0] * y[0]) / eps;
        },
    )
}

#[test]
fn van_der_pol_stiff_matches_the_reference_at_t_2() {
    // ε = 1e-6, y(0) = (2, 0); reference from the IVP test set (RADAU, tol 1e-18).
    let reference = [1.706_167_732_170_483, -0.892_809_701_024_797_5];
    let mut errs = Vec::new();
    for rtol in [1e-5, 1e-7, 1e-9] {
        let mut sys = van_der_pol(1e-6);
        let mut s = Rodas4::new(2, tol(rtol, rtol, 2));
        s.reset(0.0, &[2.0, 0.0]);
        s.advance_to(&mut sys, 2.0, 100_000).unwrap();
        let e = (0..2)
            .map(|k| (s.y()[k] - reference[k]).abs())
            .fold(0.0, f64::max);
        errs.push(e);
    }
    // Tolerance proportionality: each factor 100 in rtol buys at least a factor 10.
    assert!(errs[2] < 1e-6, "errors {errs:?}");
    assert!(
        errs[1] < errs[0] / 10.0 && errs[2] < errs[1] / 10.0,
        "errors {errs:?}"
    );
}

#[test]
fn lands_exactly_on_every_stop_time_and_never_looks_beyond() {
    let max_t = Rc::new(Cell::new(f64::NEG_INFINITY));
    let seen = max_t.clone();
    let mut sys = DenseSystem::new(
        2,
        move |t: f64, y: &[f64], f: &mut [f64]| {
            seen.set(seen.get().max(t));
            f[0] = y[1];
            f[1] = ((1.0 - y[0] * y[0]) * y[1] - y[0]) / 1e-3;
        },
        |_t: f64, y: &[f64], j: &mut DMatrix<f64>| {
            j[(0, 1)] = 1.0;
            j[(1, 0)] = (-2.0 * y[0] * y[1] - 1.0) / 1e-3;
            j[(1, 1)] = (1.0 - y[0] * y[0]) / 1e-3;
        },
    );
    let mut s = Rodas4::new(2, tol(1e-6, 1e-6, 2));
    s.reset(0.0, &[2.0, 0.0]);
    let mut t_end = 0.0;
    for k in 1..=300 {
        // Communication points with rounding in their last bits, as importers make them.
        t_end += 0.01;
        s.advance_to(&mut sys, t_end, 100_000).unwrap();
        assert_eq!(s.t().to_bits(), t_end.to_bits(), "step {k}");
        assert!(
            max_t.get() <= t_end,
            "f evaluated at {} > {t_end}",
            max_t.get()
        );
    }
    // An advance to the current time is a no-op.
    let before = s.stats();
    s.advance_to(&mut sys, t_end, 10).unwrap();
    assert_eq!(s.stats(), before);
}

#[test]
fn step_size_is_carried_across_calls() {
    // A smooth problem stepped in 1000 communication steps needs about one solver step
    // per call, and one long call needs far fewer steps in all.
    let run = |calls: usize| {
        let mut sys = prothero_robinson(-1.0);
        let mut s = Rodas4::new(1, tol(1e-6, 1e-6, 1));
        s.reset(0.0, &[0.0]);
        for k in 1..=calls {
            s.advance_to(&mut sys, k as f64 / calls as f64, 100_000)
                .unwrap();
        }
        (s.stats(), (s.y()[0] - 1f64.sin()).abs())
    };
    let (many, e_many) = run(1000);
    let (one, e_one) = run(1);
    assert!(many.steps <= 1003, "{many:?}");
    assert!(many.rejected <= 3, "{many:?}");
    assert!(one.steps < 40, "{one:?}");
    assert!(e_many < 1e-6 && e_one < 1e-5, "{e_many} {e_one}");
}

#[test]
fn restart_after_an_input_jump_is_cheap_and_accurate() {
    // y' = −100 (y − u) with u jumping from 0 to 1 at t = 1: exact y = 1 − e^{−100(t−1)}.
    let u = Rc::new(Cell::new(0.0));
    let uu = u.clone();
    let mut sys = DenseSystem::new(
        1,
        move |_t: f64, y: &[f64], f: &mut [f64]| f[0] = -100.0 * (y[0] - uu.get()),
        |_t: f64, _y: &[f64], j: &mut DMatrix<f64>| j[(0, 0)] = -100.0,
    );
    let mut s = Rodas4::new(1, tol(1e-8, 1e-10, 1));
    s.reset(0.0, &[0.0]);
    s.advance_to(&mut sys, 1.0, 100_000).unwrap();
    let h_before = s.step_size();
    u.set(1.0);
    s.notify_discontinuity();
    let before = s.stats();
    s.advance_to(&mut sys, 1.1, 100_000).unwrap();
    let after = s.stats();
    let exact = 1.0 - (-100.0f64 * 0.1).exp();
    assert!((s.y()[0] - exact).abs() < 1e-7, "{} vs {exact}", s.y()[0]);
    // The long carried step fails its error test by far, and the retry starts from the
    // initial step estimate instead of shrinking by the ratio limit step after step.
    assert!(
        after.rejected - before.rejected <= 2,
        "{before:?} {after:?}"
    );
    assert!(h_before > 0.05, "h before the jump {h_before}");

    // A jump the carried step can take: tried as it is, no initial estimate (whose one
    // extra evaluation of f would break 6 per step + 5 per rejection), and the proposal
    // after it is at least the carried one.
    s.advance_to(&mut sys, 2.0, 100_000).unwrap();
    let h_before = s.step_size();
    u.set(1.0 + 1e-9);
    s.notify_discontinuity();
    let before = s.stats();
    s.advance_to(&mut sys, 2.0 + h_before, 100_000).unwrap();
    let after = s.stats();
    assert_eq!(after.steps - before.steps, 1, "{before:?} {after:?}");
    assert_eq!(after.rejected, before.rejected);
    assert_eq!(after.rhs_evals - before.rhs_evals, 6);
    assert!(s.step_size() >= h_before, "{} < {h_before}", s.step_size());
}
