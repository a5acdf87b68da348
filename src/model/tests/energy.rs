//! The energy integrands of docs/model.md §6 at random states: the mechanical power identity
//!   Σ M_i θ̇_i + F·ṙ_tip = dT/dt + dV/dt + Σ c_i θ̇_i² − ½ Σ k̇_i (θ_i − θ_i⁰)²,
//! with dT/dt and dV/dt from directional central differences of E_kin and E_pot (outputs)
//! along the flow, and E_el's integrand u_i i_i consistent with the secant law.

#![allow(clippy::needless_range_loop)] // index loops mirror the equations

use crate::model::{Actuator, Input, Outputs, Params};
use crate::solver::OdeSystem;

use super::Rng;

fn random_state(a: &Actuator, rng: &mut Rng) -> Vec<f64> {
    let n = a.n();
    let mut y = vec![0.0; a.dim()];
    a.initial_state(&mut y);
    for i in 0..n {
        let u = 0.3 + 0.5 * (rng.next() + 1.0);
        y[i] = a
            .line()
            .charge(a.laws(), if rng.next() < 0.0 { -u } else { u });
        y[n + i] += 0.8 * rng.next();
        if !a.params().massless {
            y[2 * n + i] = 5.0 * rng.next();
        }
    }
    y
}

fn energies(a: &mut Actuator, t: f64, y: &[f64]) -> (f64, f64) {
    let mut out = Outputs::default();
    a.outputs(t, y, &mut out);
    (out.e_kin, out.e_pot)
}

#[test]
fn mechanical_power_identity_holds_along_the_flow() {
    let mut rng = Rng(2024);
    for massless in [false, true] {
        for n in [1, 2, 3, 5, 8] {
            let mut a = Actuator::new(Params {
                n,
                massless,
                kappa0: 20.0,
                ..Params::default()
            })
            .unwrap();
            a.set_input(Input {
                u: 0.9,
                f_tip: [0.8e-6, 1.1e-6],
                ..Input::default()
            });
            for _ in 0..5 {
                let y = random_state(&a, &mut rng);
                let dim = a.dim();
                let mut f = vec![0.0; dim];
                a.rhs(0.0, &y, &mut f);
                let e = a.energy_offset();
                let (w_act, w_ext, w_damp, w_mod) = (f[e + 3], f[e + 4], f[e + 5], f[e + 6]);
                let eps = 1e-7;
                let yp: Vec<f64> = y.iter().zip(&f).map(|(y, f)| y + eps * f).collect();
                let ym: Vec<f64> = y.iter().zip(&f).map(|(y, f)| y - eps * f).collect();
                let (tp, vp) = energies(&mut a, eps, &yp);
                let (tm, vm) = energies(&mut a, -eps, &ym);
                let dt = (tp - tm) / (2.0 * eps);
                let dv = (vp - vm) / (2.0 * eps);
                let lhs = w_act + w_ext;
                let rhs = dt + dv + w_damp - w_mod;
                let scale = w_act.abs() + w_ext.abs() + dt.abs() + dv.abs() + w_damp + w_mod.abs();
                assert!(
                    (lhs - rhs).abs() < 1e-6 * scale,
                    "n = {n}, massless = {massless}: {lhs:e} vs {rhs:e} (scale {scale:e})"
                );
                assert!(w_damp >= 0.0);
                if massless {
                    assert_eq!(dt, 0.0);
                }
            }
        }
    }
}

#[test]
fn stored_electrical_energy_rate_is_u_dq() {
    // E_el = Σ ∫ u_i dQ_i: its integrand is Σ u_i·i_i with u_i the secant-law voltage.
    let mut rng = Rng(3);
    let mut a = Actuator::new(Params::default()).unwrap();
    a.set_input(Input {
        u: -1.2,
        ..Input::default()
    });
    let y = random_state(&a, &mut rng);
    let mut f = vec![0.0; a.dim()];
    a.rhs(0.0, &y, &mut f);
    let n = a.n();
    let expect: f64 = (0..n)
        .map(|i| a.line().cell_voltage(a.laws(), y[i]).0 * f[i])
        .sum();
    let e = a.energy_offset();
    assert!((f[e + 2] - expect).abs() <= 1e-15 * expect.abs());
    // W_in's integrand is U·i.
    assert_eq!(f[e], -1.2 * a.line().terminal_current());
}
