//! The chain against an independent Lagrangian: docs/model.md §5's T = Σ T_i written out here
//! from the kinematics (not from the model's a_jk), its mass matrix by polarization, the
//! Coriolis/centrifugal terms by finite differences of Lagrange's equations, and the
//! model's θ̈ against M̂θ̈ + e = τ + J_tipᵀF, at random states, n = 1..8.

#![allow(clippy::needless_range_loop)] // index loops mirror the equations

use crate::model::{Actuator, Input, Params};
use crate::solver::OdeSystem;

use super::Rng;

/// Lengths L_0..L_n and masses m_1..m_n (docs/model.md §1, §5).
fn geometry(p: &Params) -> (Vec<f64>, Vec<f64>, f64) {
    let n = p.n;
    let h = 2.0 * p.h_p + p.h_s;
    let seg = p.l / n as f64;
    let mut len = vec![seg; n + 1];
    len[0] = seg / 2.0;
    len[n] = seg / 2.0;
    let mass = (0..=n).map(|i| p.rho * p.b * h * len[i]).collect();
    (len, mass, h)
}

/// T = Σ_{i=1..n} [½ m_i |ṗ_i|² + ½ m_i L_i (ṗ_i·ê⊥) φ̇_i + ½ m_i (L_i²/3 + h²/12) φ̇_i²].
fn kinetic_energy(p: &Params, theta: &[f64], omega: &[f64]) -> f64 {
    let (len, mass, h) = geometry(p);
    let n = p.n;
    let (mut phi, mut phid) = (0.0, 0.0);
    // p_1 is fixed: ṗ_1 = 0.
    let mut pd = [0.0, 0.0];
    let mut t = 0.0;
    for i in 1..=n {
        phi += theta[i - 1];
        phid += omega[i - 1];
        let (m, l) = (mass[i], len[i]);
        let eperp = [-phi.sin(), phi.cos()];
        t += 0.5 * m * (pd[0] * pd[0] + pd[1] * pd[1])
            + 0.5 * m * l * (pd[0] * eperp[0] + pd[1] * eperp[1]) * phid
            + 0.5 * m * (l * l / 3.0 + h * h / 12.0) * phid * phid;
        // ṗ_{i+1} = ṗ_i + L_i φ̇_i ê⊥(φ_i).
        pd[0] += l * phid * eperp[0];
        pd[1] += l * phid * eperp[1];
    }
    t
}

fn tip(p: &Params, theta: &[f64]) -> [f64; 2] {
    let (len, _, _) = geometry(p);
    let mut r = [len[0], 0.0];
    let mut phi = 0.0;
    for i in 1..=p.n {
        phi += theta[i - 1];
        r[0] += len[i] * phi.cos();
        r[1] += len[i] * phi.sin();
    }
    r
}

/// M̂_ij by polarization of the quadratic form T(θ̇) (exact up to rounding).
fn mass_matrix(p: &Params, theta: &[f64]) -> Vec<Vec<f64>> {
    let n = p.n;
    let unit = |i: usize| {
        let mut e = vec![0.0; n];
        e[i] = 1.0;
        e
    };
    let mut m = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..n {
            let mut eij = unit(i);
            eij[j] += 1.0;
            let tij = kinetic_energy(p, theta, &eij);
            m[i][j] = if i == j {
                2.0 * kinetic_energy(p, theta, &unit(i))
            } else {
                tij - kinetic_energy(p, theta, &unit(i)) - kinetic_energy(p, theta, &unit(j))
            };
        }
    }
    m
}

/// e_i = Σ_jk (∂M̂_ij/∂θ_k − ½ ∂M̂_jk/∂θ_i) θ̇_j θ̇_k, derivatives by central differences.
fn coriolis(p: &Params, theta: &[f64], omega: &[f64]) -> Vec<f64> {
    let n = p.n;
    let eps = 1e-6;
    let dm: Vec<Vec<Vec<f64>>> = (0..n)
        .map(|k| {
            let mut tp = theta.to_vec();
            let mut tm = theta.to_vec();
            tp[k] += eps;
            tm[k] -= eps;
            let (a, b) = (mass_matrix(p, &tp), mass_matrix(p, &tm));
            (0..n)
                .map(|i| (0..n).map(|j| (a[i][j] - b[i][j]) / (2.0 * eps)).collect())
                .collect()
        })
        .collect();
    (0..n)
        .map(|i| {
            let mut s = 0.0;
            for j in 0..n {
                for k in 0..n {
                    s += (dm[k][i][j] - 0.5 * dm[i][j][k]) * omega[j] * omega[k];
                }
            }
            s
        })
        .collect()
}

fn params(n: usize) -> Params {
    Params {
        n,
        kappa0: 30.0,
        ..Params::default()
    }
}

#[test]
fn mass_matrix_and_coriolis_terms_match_the_lagrangian_of_model_md() {
    let mut rng = Rng(0xDEAD_BEEF_1234_5678);
    for n in 1..=8 {
        let p = params(n);
        let mut a = Actuator::new(p.clone()).unwrap();
        for _ in 0..4 {
            // Large angles: up to 1.5 rad per joint (the chain curls past a full turn).
            let theta: Vec<f64> = (0..n).map(|_| 1.5 * rng.next()).collect();
            let omega: Vec<f64> = (0..n).map(|_| 30.0 * rng.next()).collect();
            let m_ref = mass_matrix(&p, &theta);
            let mut m = vec![0.0; n * n];
            a.chain_mut().mass_matrix_theta(&theta, &mut m);
            let m_scale = m_ref[0][0];
            for i in 0..n {
                for j in 0..n {
                    assert!(
                        (m[i * n + j] - m_ref[i][j]).abs() < 1e-12 * m_scale,
                        "n = {n}: M[{i},{j}] = {:e}, Lagrangian {:e}",
                        m[i * n + j],
                        m_ref[i][j]
                    );
                }
            }
            let e_ref = coriolis(&p, &theta, &omega);
            let mut e = vec![0.0; n];
            a.chain_mut().coriolis_theta(&theta, &omega, &mut e);
            let e_scale = m_scale * omega.iter().map(|w| w * w).sum::<f64>();
            for i in 0..n {
                assert!(
                    (e[i] - e_ref[i]).abs() < 1e-7 * e_scale,
                    "n = {n}: e[{i}] = {:e}, Lagrangian {:e}",
                    e[i],
                    e_ref[i]
                );
            }
        }
    }
}

#[test]
fn accelerations_satisfy_the_equations_of_motion() {
    let mut rng = Rng(42);
    for n in 1..=8 {
        let p = params(n);
        let mut a = Actuator::new(p.clone()).unwrap();
        let f_tip = [1.3e-6, -0.7e-6];
        a.set_input(Input {
            u: 0.8,
            f_tip,
            ..Input::default()
        });
        let dim = a.dim();
        let mut y = vec![0.0; dim];
        a.initial_state(&mut y);
        for i in 0..n {
            y[i] = 2e-8 * rng.next();
            y[n + i] += rng.next();
            y[2 * n + i] = 10.0 * rng.next();
        }
        let mut f = vec![0.0; dim];
        a.rhs(0.0, &y, &mut f);
        let (k, m_act) = a.stiffness_and_moment();
        let (k, m_act) = (k.to_vec(), m_act.to_vec());
        let theta = &y[n..2 * n];
        let omega = &y[2 * n..3 * n];
        let beta = a.constants().beta;
        let mhat = mass_matrix(&p, theta);
        let e = coriolis(&p, theta, omega);
        // J_tipᵀF by central differences of the independent tip position.
        let eps = 1e-7;
        for i in 0..n {
            let mut tp = theta.to_vec();
            let mut tm = theta.to_vec();
            tp[i] += eps;
            tm[i] -= eps;
            let (rp, rm) = (tip(&p, &tp), tip(&p, &tm));
            let jt = [(rp[0] - rm[0]) / (2.0 * eps), (rp[1] - rm[1]) / (2.0 * eps)];
            let tau = m_act[i] - k[i] * (theta[i] - a.theta0()) - beta * k[i] * omega[i]
                + jt[0] * f_tip[0]
                + jt[1] * f_tip[1];
            let lhs: f64 = (0..n).map(|j| mhat[i][j] * f[2 * n + j]).sum::<f64>() + e[i];
            let scale = tau.abs() + e[i].abs() + k[i] * 1.0;
            assert!(
                (lhs - tau).abs() < 1e-6 * scale,
                "n = {n}, joint {i}: M̂θ̈ + e = {lhs:e}, τ + J_tipᵀF = {tau:e}"
            );
        }
        // θ̇ rows are the rates.
        for i in 0..n {
            assert_eq!(f[n + i], omega[i]);
        }
    }
}

#[test]
fn static_equilibrium_has_zero_mechanical_rhs() {
    let mut rng = Rng(7);
    for massless in [false, true] {
        for n in [1, 3, 5, 12] {
            let mut a = Actuator::new(Params {
                n,
                massless,
                kappa0: -25.0,
                ..Params::default()
            })
            .unwrap();
            let dim = a.dim();
            let mut y = vec![0.0; dim];
            a.initial_state(&mut y);
            for i in 0..n {
                y[i] = 1e-7 * rng.next();
            }
            let mut f = vec![0.0; dim];
            a.rhs(0.0, &y, &mut f);
            let (k, m) = a.stiffness_and_moment();
            let target: Vec<f64> = (0..n).map(|i| a.theta0() + m[i] / k[i]).collect();
            y[n..2 * n].copy_from_slice(&target);
            a.rhs(0.0, &y, &mut f);
            let (k, m) = a.stiffness_and_moment();
            let (k, m) = (k.to_vec(), m.to_vec());
            let mscale = m.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            // The acceleration an unbalanced moment of that size would cause.
            let mut mhat = vec![0.0; n * n];
            a.chain_mut().mass_matrix_theta(&target, &mut mhat);
            let i_min = (0..n)
                .map(|i| mhat[i * n + i])
                .fold(f64::INFINITY, f64::min);
            for i in 0..n {
                if massless {
                    // θ̇ = (M − KΔ)/c: rounding of M relative to c.
                    assert!(f[n + i].abs() < 1e-14 * mscale / (a.constants().beta * k[i]));
                } else {
                    assert!(
                        f[2 * n + i].abs() < 1e-13 * mscale / i_min,
                        "{:e} vs {:e}",
                        f[2 * n + i],
                        mscale / i_min
                    );
                }
            }
        }
    }
}

#[test]
fn uniform_bend_gives_the_polygon_of_a_circular_arc() {
    // θ_i = κ L/n for every joint: the chain is a regular polygon inscribed in the arc.
    for n in [1, 4, 9] {
        let p = Params {
            n,
            ..Params::default()
        };
        let mut a = Actuator::new(p.clone()).unwrap();
        let dim = a.dim();
        let mut y = vec![0.0; dim];
        let kappa = 2.5 * std::f64::consts::PI / p.l; // 2.5π rad over L: past a full turn
        for i in 0..n {
            y[n + i] = kappa * p.l / n as f64;
        }
        let mut out = crate::model::Outputs::default();
        a.outputs(0.0, &y, &mut out);
        let r = tip(&p, &y[n..2 * n]);
        assert!((out.x_tip - r[0]).abs() < 1e-15 && (out.y_tip - r[1]).abs() < 1e-15);
        assert!((out.theta_tip - kappa * p.l).abs() < 1e-12);
        // The shape's last station is the tip; the first is the clamp.
        assert!((out.shape_x[10] - r[0]).abs() < 1e-15 && (out.shape_y[10] - r[1]).abs() < 1e-15);
        assert_eq!((out.shape_x[0], out.shape_y[0]), (0.0, 0.0));
        // Consecutive stations are chords: never longer than the arc length L/10.
        for s in 1..11 {
            let d =
                (out.shape_x[s] - out.shape_x[s - 1]).hypot(out.shape_y[s] - out.shape_y[s - 1]);
            assert!(d <= p.l / 10.0 * (1.0 + 1e-12));
        }
    }
}
