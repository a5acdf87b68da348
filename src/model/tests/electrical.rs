//! The transmission line (docs/model.md §3): exact inversion of the secant law, the node
//! solve's Kirchhoff residuals, the current sums, the local-voltage output, and the
//! electrical power identity U·i = P_joule + Σ u_i i_i.

#![allow(clippy::needless_range_loop)] // index loops mirror the equations

use crate::model::{Actuator, Input, Outputs, Params};
use crate::solver::OdeSystem;

use super::Rng;

#[test]
fn secant_law_inversion_round_trips_to_machine_precision() {
    // The default law, and one without cancellation (condition ≈ 1) where the bound
    // below is a few ulps.
    let benign = Params {
        c_c_v: [4e7, 1e7, 2e6, 0.0, 0.0, 0.0, 0.0],
        ..Params::default()
    };
    for p in [Params::default(), benign] {
        let a = Actuator::new(p).unwrap();
        // Both laws take the verified two-step path; the general loop is tested below.
        assert!(a.line().fast_inversion());
        round_trip(&a);
    }
    // A law whose Newton constant is too large for the two-step path: C_V with a steep
    // interior rise (positive, Q increasing) goes through the safeguarded loop.
    let steep = Params {
        c_c_v: [1e7, 0.0, 0.0, 0.0, 0.0, 0.0, 2e6],
        ..Params::default()
    };
    let a = Actuator::new(steep).unwrap();
    assert!(!a.line().fast_inversion());
    round_trip(&a);
}

fn round_trip(a: &Actuator) {
    let (line, laws) = (a.line(), a.laws());
    let mut us: Vec<f64> = vec![0.0, 1e-9, 0.1, 0.25, 0.3, 1.1, 1.5, 1.65, 1.7, 3.0, 20.0];
    // Both sides of the window edge |u| = 0.25 V and of the top edge 1.65 V.
    for d in [1e-15, 1e-12, 1e-9, 1e-6] {
        us.extend([0.25 - d, 0.25 + d, 1.65 - d, 1.65 + d]);
    }
    let mut rng = Rng(99);
    us.extend((0..2000).map(|_| 2.0 * rng.next().abs()));
    for &u0 in &us {
        for u in [u0, -u0] {
            let q = line.charge(laws, u);
            let (ui, du, _) = line.cell_voltage(laws, q);
            // Rounding of evaluating the polynomial C_V itself: Horner's error bound is
            // 2·deg·ε·Σ|c_k|a^k, large where the alternating terms cancel. Q(u) is known only
            // to that accuracy, and u to it times the sensitivity Q/(u·dQ/du).
            let w = (2.0 * u.abs()).clamp(0.5, 3.3);
            let c = &a.params().c_c_v;
            let abs_sum: f64 = c
                .iter()
                .enumerate()
                .map(|(k, ck)| ck.abs() * w.powi(k as i32))
                .sum();
            let value: f64 = c
                .iter()
                .enumerate()
                .map(|(k, ck)| ck * w.powi(k as i32))
                .sum();
            let cond = abs_sum / value.abs();
            let sens = if u == 0.0 { 1.0 } else { (q * du / u).abs() };
            assert!(
                (ui - u).abs() <= (4.0 + 12.0 * cond * sens) * f64::EPSILON * u.abs(),
                "u = {u:e}: inverted {ui:e}, fast {}, cond {cond}, sens {sens}",
                line.fast_inversion()
            );
            let q2 = line.charge(laws, ui);
            assert!(
                (q2 - q).abs() <= (4.0 + 12.0 * cond) * f64::EPSILON * q.abs(),
                "u = {u:e}: Q = {q:e}, Q(u(Q)) = {q2:e}, rel {:e}",
                (q2 - q) / q
            );
            // du/dQ against a central difference away from the kinks.
            if (u.abs() - 0.25).abs() > 1e-3 && (u.abs() - 1.65).abs() > 1e-3 && u.abs() > 1e-3 {
                let h = 1e-7 * q.abs();
                let fd = (line.cell_voltage(laws, q + h).0 - line.cell_voltage(laws, q - h).0)
                    / (2.0 * h);
                assert!(
                    ((du - fd) / du).abs() < 1e-6,
                    "u = {u}: du/dQ {du:e}, FD {fd:e}"
                );
            }
        }
    }
}

#[test]
fn d2u_dq2_matches_finite_differences() {
    let a = Actuator::new(Params::default()).unwrap();
    let (line, laws) = (a.line(), a.laws());
    for u in [-1.4, -0.9, -0.4, 0.3, 0.6, 1.2, 1.6] {
        let q = line.charge(laws, u);
        let (_, _, d2) = line.cell_voltage(laws, q);
        let h = 1e-5 * q.abs();
        let fd = (line.cell_voltage(laws, q + h).1 - line.cell_voltage(laws, q - h).1) / (2.0 * h);
        let s = line.cell_voltage(laws, q).1 / q.abs();
        assert!((d2 - fd).abs() < 1e-6 * s, "u = {u}: {d2:e} vs {fd:e}");
    }
}

#[test]
fn node_solve_satisfies_kirchhoff_and_currents_add_up() {
    let mut rng = Rng(5);
    for n in [1, 2, 5, 17, 100] {
        let mut a = Actuator::new(Params {
            n,
            ..Params::default()
        })
        .unwrap();
        a.set_input(Input {
            u: 1.1,
            ..Input::default()
        });
        let dim = a.dim();
        let mut y = vec![0.0; dim];
        a.initial_state(&mut y);
        for i in 0..n {
            y[i] = 3e-5 / n as f64 * rng.next();
        }
        let mut f = vec![0.0; dim];
        a.rhs(0.0, &y, &mut f);
        let line = a.line();
        let scale = line.i_rail.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        for i in 0..n {
            assert!(
                line.kcl_residual(i).abs() < 1e-13 * scale,
                "n = {n}: KCL at node {i}"
            );
            assert_eq!(f[i], line.i_cell[i]);
        }
        let sum: f64 = line.i_cell.iter().sum();
        assert!((sum - line.terminal_current()).abs() < 1e-13 * scale);
        let mut out = Outputs::default();
        a.outputs(0.0, &y, &mut out);
        assert_eq!(out.i, a.line().terminal_current());
        assert_eq!(out.v[0], 1.1);
        assert!((out.q - y[..n].iter().sum::<f64>()).abs() == 0.0);
    }
}

#[test]
fn electrical_power_identity_holds_to_rounding() {
    // U·i = Σ R_S i_i² + Σ R_rail I_i² + Σ u_i i_i: energy conservation of the network.
    let mut rng = Rng(11);
    for n in [1, 3, 5, 20] {
        let mut a = Actuator::new(Params {
            n,
            ..Params::default()
        })
        .unwrap();
        for _ in 0..20 {
            a.set_input(Input {
                u: 1.5 * rng.next(),
                ..Input::default()
            });
            let dim = a.dim();
            let mut y = vec![0.0; dim];
            a.initial_state(&mut y);
            for i in 0..n {
                y[i] = 4e-5 / n as f64 * rng.next();
            }
            let mut f = vec![0.0; dim];
            a.rhs(0.0, &y, &mut f);
            let e = a.energy_offset();
            let (p_in, p_j, p_el) = (f[e], f[e + 1], f[e + 2]);
            let scale = p_in.abs() + p_j.abs() + p_el.abs();
            assert!(
                (p_in - p_j - p_el).abs() < 1e-13 * scale,
                "{p_in:e} {p_j:e} {p_el:e}"
            );
            assert!(p_j >= 0.0);
        }
    }
}

#[test]
fn local_voltage_interpolates_the_nodes() {
    let n = 4;
    let mut a = Actuator::new(Params {
        n,
        ..Params::default()
    })
    .unwrap();
    a.set_input(Input {
        u: -0.9,
        ..Input::default()
    });
    let mut y = vec![0.0; a.dim()];
    a.initial_state(&mut y);
    let mut out = Outputs::default();
    a.outputs(0.0, &y, &mut out);
    let v = a.line().v.clone();
    let l = a.params().l;
    let node = |i: usize| (i as f64 + 0.5) * l / n as f64;
    // Station k = 1 (x = L/10) lies between x = 0 and x_1 = L/8.
    let x = l / 10.0;
    let expect = -0.9 + (v[0] + 0.9) * x / node(0);
    assert!((out.v[1] - expect).abs() < 1e-15);
    // Station 5 (x = L/2) lies between x_2 = 3L/8 and x_3 = 5L/8: midway.
    assert!((out.v[5] - 0.5 * (v[1] + v[2])).abs() < 1e-15);
    // Beyond x_n = 7L/8 the last node voltage is held.
    assert_eq!(out.v[10], v[3]);
    assert_eq!(out.v[9], v[3]);
}
