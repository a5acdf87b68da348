//! The analytic Jacobian against central finite differences of `rhs`, and the structured
//! solve of W = c·I − J against a dense nalgebra LU, at random states, n = 1..8, both
//! variants, with a tip force, an input ramp and κ₀ ≠ 0.

#![allow(clippy::needless_range_loop)] // index loops mirror the equations

use crate::model::{Actuator, Input, Params};
use crate::solver::OdeSystem;
use nalgebra::{DMatrix, DVector};

use super::Rng;

/// A random state: cell voltages spread over ±1.4 V (inside the fitted range, avoiding the
/// clamp corners), large angles and rates.
fn random_state(a: &mut Actuator, rng: &mut Rng) -> Vec<f64> {
    let n = a.n();
    let dim = a.dim();
    let mut y = vec![0.0; dim];
    a.initial_state(&mut y);
    for i in 0..n {
        // |u| in (0.3, 1.4) V so that no clamp edge lies within the FD stencil.
        let mag = 0.3 + 0.55 * (rng.next() + 1.0);
        let u = if rng.next() < 0.0 { -mag } else { mag };
        y[i] = a
            .line()
            .charge(&crate::model::laws::Laws::new(a.params()).unwrap(), u);
        y[n + i] += 0.6 * rng.next();
        if !a.params().massless {
            y[2 * n + i] = 20.0 * rng.next();
        }
    }
    for e in 0..7 {
        y[a.energy_offset() + e] = rng.next() * 1e-4;
    }
    y
}

fn fd_jacobian(a: &mut Actuator, t: f64, y: &[f64]) -> DMatrix<f64> {
    let dim = a.dim();
    let mut jac = DMatrix::zeros(dim, dim);
    let (mut fp, mut fm) = (vec![0.0; dim], vec![0.0; dim]);
    for c in 0..dim {
        let h = 1e-6 * y[c].abs().max(if c < a.n() { 1e-12 } else { 1e-3 });
        let mut yp = y.to_vec();
        let mut ym = y.to_vec();
        yp[c] += h;
        ym[c] -= h;
        a.rhs(t, &yp, &mut fp);
        a.rhs(t, &ym, &mut fm);
        for r in 0..dim {
            jac[(r, c)] = (fp[r] - fm[r]) / (2.0 * h);
        }
    }
    jac
}

fn variants() -> Vec<Params> {
    let mut v = Vec::new();
    for n in 1..=8 {
        for massless in [false, true] {
            v.push(Params {
                n,
                massless,
                kappa0: 40.0,
                ..Params::default()
            });
        }
    }
    v
}

fn input() -> Input {
    Input {
        t0: 0.1,
        u: 0.7,
        du: 3.0,
        f_tip: [1.5e-6, -2.0e-6],
        df_tip: [4e-6, 1e-6],
    }
}

#[test]
fn analytic_jacobian_matches_finite_differences() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    for p in variants() {
        let mut a = Actuator::new(p.clone()).unwrap();
        a.set_input(input());
        for _ in 0..3 {
            let y = random_state(&mut a, &mut rng);
            let t = 0.15;
            let mut jac = DMatrix::zeros(1, 1);
            a.dense_jacobian(t, &y, &mut jac);
            let fd = fd_jacobian(&mut a, t, &y);
            let dim = a.dim();
            // Column scales: the typical size of each state, so that entries of one row
            // are compared in the same units (∂f_r/∂y_c · |y_c|).
            let scale: Vec<f64> = (0..dim).map(|c| y[c].abs().max(1e-12)).collect();
            for r in 0..dim {
                let row_scale = (0..dim)
                    .map(|c| (fd[(r, c)].abs().max(jac[(r, c)].abs())) * scale[c])
                    .fold(0.0, f64::max);
                for c in 0..dim {
                    let err = (jac[(r, c)] - fd[(r, c)]).abs() * scale[c];
                    assert!(
                        err <= 1e-6 * row_scale + 1e-300,
                        "n = {}, massless = {}: J[{r},{c}] = {:e}, FD {:e}",
                        p.n,
                        p.massless,
                        jac[(r, c)],
                        fd[(r, c)]
                    );
                }
            }
        }
    }
}

#[test]
fn time_derivative_matches_finite_differences_in_t() {
    let mut rng = Rng(12345);
    for p in variants() {
        let mut a = Actuator::new(p.clone()).unwrap();
        a.set_input(input());
        let y = random_state(&mut a, &mut rng);
        let dim = a.dim();
        let (t, h) = (0.15, 1e-5);
        let (mut fp, mut fm, mut dt) = (vec![0.0; dim], vec![0.0; dim], vec![0.0; dim]);
        a.rhs(t + h, &y, &mut fp);
        a.rhs(t - h, &y, &mut fm);
        a.time_derivative(t, &y, &mut dt);
        for r in 0..dim {
            let fd = (fp[r] - fm[r]) / (2.0 * h);
            let scale = fd.abs().max(dt[r].abs()).max(fp[r].abs() * 1e-6);
            assert!(
                (fd - dt[r]).abs() <= 1e-5 * scale + 1e-300,
                "n = {}, massless = {}: df/dt[{r}] = {:e}, FD {:e}",
                p.n,
                p.massless,
                dt[r],
                fd
            );
        }
    }
}

#[test]
fn structured_solve_matches_a_dense_lu() {
    let mut rng = Rng(777);
    let mut all = variants();
    for n in [20, 50, 100] {
        all.push(Params {
            n,
            kappa0: 40.0,
            ..Params::default()
        });
    }
    let (mut fallbacks, mut factorizations) = (0, 0);
    for p in all {
        let mut a = Actuator::new(p.clone()).unwrap();
        a.set_input(input());
        let y = random_state(&mut a, &mut rng);
        let dim = a.dim();
        let mut jac = DMatrix::zeros(dim, dim);
        a.dense_jacobian(0.2, &y, &mut jac);
        a.jacobian(0.2, &y);
        for c in [1e2, 3e4, 1e7] {
            assert!(a.factorize(c));
            let w = DMatrix::identity(dim, dim) * c - &jac;
            let b: Vec<f64> = (0..dim).map(|_| rng.next()).collect();
            let x_dense = w.clone().lu().solve(&DVector::from_vec(b.clone())).unwrap();
            let mut x = b.clone();
            a.solve(&mut x);
            // Compare residuals relative to |W|·|x|: W x − b.
            let xv = DVector::from_vec(x.clone());
            let res = &w * &xv - DVector::from_vec(b.clone());
            let scale = (w.abs() * xv.abs()).max();
            assert!(
                res.amax() <= 1e-12 * scale,
                "n = {}: residual {:e}",
                p.n,
                res.amax()
            );
            for i in 0..dim {
                let s = x_dense[i].abs().max(1e-300);
                assert!(
                    ((x[i] - x_dense[i]) / s).abs() < 1e-6
                        || (x[i] - x_dense[i]).abs() < 1e-12 * xv.amax()
                );
            }
        }
        if !p.massless {
            fallbacks += a.dense_fallbacks();
            factorizations += 3;
        }
    }
    // Both factorizations of the mechanical block were checked above: the O(n) structured
    // LU for most, the dense fallback (a pivot not positive: these random rates of up to
    // 20 rad/s per joint with c = 1e2) for some.
    assert!(
        fallbacks > 0 && 2 * fallbacks < factorizations,
        "{fallbacks} fallbacks of {factorizations}"
    );
}

#[test]
fn factorize_refuses_non_finite_matrices() {
    let mut a = Actuator::new(Params::default()).unwrap();
    let mut y = vec![0.0; a.dim()];
    a.initial_state(&mut y);
    a.jacobian(0.0, &y);
    assert!(!a.factorize(f64::NAN));
    assert!(!a.factorize(0.0));
    assert!(a.factorize(1e3));
    y[5] = f64::NAN;
    a.jacobian(0.0, &y);
    assert!(!a.factorize(1e3));
}

/// The O(n) structured LU of the mechanical block is what the solver uses on a real run:
/// the default experiment (±1.1 V square wave, 20 s) at n = 5 and 50 never needs the dense
/// fallback (the fallback exists for states like the random ones above: rates of 20 rad/s
/// with step sizes of 10 ms).
#[test]
fn the_default_experiment_takes_the_structured_factorization() {
    use crate::solver::Rodas4;
    for n in [5, 50] {
        let mut a = Actuator::new(Params {
            n,
            ..Params::default()
        })
        .unwrap();
        let mut y = vec![0.0; a.dim()];
        a.initial_state(&mut y);
        let mut s = Rodas4::new(a.dim(), a.tolerances(1e-6));
        s.reset(0.0, &y);
        for k in 0..4 {
            a.set_input(Input {
                t0: 5.0 * k as f64,
                u: if k % 2 == 0 { 1.1 } else { -1.1 },
                ..Default::default()
            });
            s.notify_discontinuity();
            s.advance_to(&mut a, 5.0 * (k + 1) as f64, 100_000).unwrap();
        }
        assert!(s.stats().lu_decomps > 1000, "n = {n}: {:?}", s.stats());
        assert_eq!(a.dense_fallbacks(), 0, "n = {n}");
    }
}
