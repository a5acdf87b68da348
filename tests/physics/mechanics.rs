//! Mechanics of the integrated model, seen through the outputs only and checked against
//! quantities computed from the parameters (`independent.rs`): energy conservation without
//! damping, free decay (f_1 and ζ from period and log decrement), the static limit
//! θ − θ⁰ = M/k, the circular arc under a uniform moment (also past a full turn), and the
//! tip-force bend of docs/model.md §9.

use std::f64::consts::PI;

use trilayer_fmu::model::{Outputs, Params};
use trilayer_fmu::simulation::Simulation;
use trilayer_fmu::variables::InputVar;

use crate::independent;

/// Run a simulation with constant inputs U and F_tip_y, calling `sample` after every
/// step of `dt` up to `t_end`.
fn run(
    params: Params,
    u: f64,
    f_tip_y: f64,
    rtol: f64,
    dt: f64,
    t_end: f64,
    mut sample: impl FnMut(f64, &Outputs),
) -> Simulation {
    let mut sim = Simulation::new(params, rtol, 0.0).unwrap();
    sim.set_input(InputVar::U, u);
    sim.set_input(InputVar::FTipY, f_tip_y);
    let steps = (t_end / dt).round() as usize;
    for k in 1..=steps {
        sim.do_step(dt).unwrap();
        sample(k as f64 * dt, sim.outputs());
    }
    sim
}

/// The joint angles θ_1 … θ_5 of an n = 5 chain, from its outputs: the joints are the beam
/// stations k = 1, 3, 5, 7, 9 (s = kL/10), so each absolute angle φ_i is the direction of
/// the chord from joint i to joint i + 1, and φ_5 is θ_tip.
fn joint_angles_n5(o: &Outputs) -> [f64; 5] {
    let mut phi = [0.0; 5];
    for (i, phi) in phi.iter_mut().take(4).enumerate() {
        let (a, b) = (2 * i + 1, 2 * i + 3);
        *phi = (o.shape_y[b] - o.shape_y[a]).atan2(o.shape_x[b] - o.shape_x[a]);
    }
    phi[4] = o.theta_tip;
    let mut theta = [0.0; 5];
    let mut prev = 0.0;
    for i in 0..5 {
        // Relative angles are below π: wrap the difference of the chord directions.
        let d = phi[i] - prev;
        theta[i] = d - 2.0 * PI * (d / (2.0 * PI)).round();
        prev += theta[i];
    }
    theta
}

#[test]
fn undamped_motion_under_a_tip_force_conserves_energy() {
    // ζ = 0 and a tip-force step from rest: the force's work W_ext goes into E_kin + E_pot
    // and stays there, every mode excited and none damped (rtol 1e-8 resolves them).
    for (n, t_end) in [(3, 1.0), (5, 0.3)] {
        let p = Params {
            n,
            zeta: 0.0,
            ..Params::default()
        };
        let (mut worst, mut max_kin, mut max_ext) = (0.0f64, 0.0f64, 0.0f64);
        let mut rows = Vec::new();
        run(p, 0.0, -5e-7, 1e-8, 0.01, t_end, |_, o| {
            rows.push((o.e_kin + o.e_pot, o.w_ext));
            max_kin = max_kin.max(o.e_kin);
            max_ext = max_ext.max(o.w_ext.abs());
        });
        for (e, w) in rows {
            worst = worst.max((e - w).abs() / max_ext);
        }
        println!("n = {n}: |E_kin + E_pot − W_ext| / max W_ext = {worst:.1e}");
        assert!(worst < 1e-9, "n = {n}: relative energy drift {worst:e}");
        // It really moved: a good part of the energy passes through the kinetic form.
        assert!(
            max_kin > 0.2 * max_ext,
            "n = {n}: max E_kin {max_kin:e} of {max_ext:e}"
        );
    }
}

#[test]
fn natural_frequencies_match_the_chain_computed_from_the_parameters() {
    for n in [1, 2, 3, 5, 20] {
        let p = Params {
            n,
            ..Params::default()
        };
        let reported = Simulation::new(p.clone(), 1e-6, 0.0).unwrap().constants().f;
        let omega = independent::natural_frequencies(&p);
        for (k, reported) in reported.iter().enumerate() {
            let f = omega.get(k).map_or(0.0, |w| w / (2.0 * PI));
            let rel = (reported - f).abs() / f.max(f64::MIN_POSITIVE);
            assert!(
                rel < 1e-10,
                "n = {n}, f_{}: {reported} vs {f}: {rel:e}",
                k + 1
            );
        }
    }
}

#[test]
fn free_decay_gives_f1_and_zeta() {
    // A small tip-force step from rest (θ ≈ 1e-3 rad: linear to ~1e-6) rings down about the
    // static bend; the peak-to-trough swings decay by e^(−δ) per period.
    let zeta = 0.039;
    let p = Params {
        zeta,
        ..Params::default()
    };
    let f1 = independent::natural_frequencies(&p)[0] / (2.0 * PI);
    let dt = 2e-4;
    let mut series = Vec::new();
    run(p, 0.0, -3e-10, 1e-10, dt, 1.5, |t, o| {
        series.push((t, o.theta_tip))
    });
    // Skip the first 3 periods: the higher modes (ζ_k = ζ ω_k/ω₁) die out there.
    let start = (3.0 / f1 / dt) as usize;
    // Extrema (time, value) by parabolic interpolation, alternately maxima and minima.
    let mut extrema = Vec::new();
    for k in start + 1..series.len() - 1 {
        let (a, b, c) = (series[k - 1].1, series[k].1, series[k + 1].1);
        if (b - a) * (b - c) > 0.0 {
            let d = 0.5 * (a - c) / (a - 2.0 * b + c);
            extrema.push((series[k].0 + d * dt, b - 0.25 * (a - c) * d));
        }
    }
    let swings: Vec<(f64, f64)> = extrema
        .windows(2)
        .map(|w| (w[0].0, (w[0].1 - w[1].1).abs()))
        .collect();
    assert!(swings.len() >= 16, "{} swings", swings.len());
    // Swings a whole number of periods apart (two extrema per period).
    let m = (swings.len() - 1) / 2 * 2;
    let periods = (m / 2) as f64;
    let period = (swings[m].0 - swings[0].0) / periods;
    let delta = (swings[0].1 / swings[m].1).ln() / periods;
    let zeta_measured = delta / (4.0 * PI * PI + delta * delta).sqrt();
    let f1_measured = 1.0 / period / (1.0 - zeta_measured * zeta_measured).sqrt();
    let (ef, ez) = (f1_measured / f1 - 1.0, zeta_measured / zeta - 1.0);
    println!("free decay: f_1 error {ef:.1e}, ζ error {ez:.1e}");
    assert!(ef.abs() < 1e-6, "f1 {f1_measured} vs {f1}");
    assert!(ez.abs() < 1e-6, "zeta {zeta_measured} vs {zeta}");
}

#[test]
fn static_limit_is_moment_over_stiffness() {
    // At rest under a constant U every cell has u_i = U and Q_i = C_i(U)·U, so each joint
    // stands at θ⁰ + M(U)/k(U), both from the parameters.
    for kappa0 in [0.0, 200.0] {
        let p = Params {
            kappa0,
            ..Params::default()
        };
        let u = 0.8;
        let sim = run(p.clone(), u, 0.0, 1e-10, 1.0, 30.0, |_, _| ());
        let expected = independent::static_joint_angle(&p, u);
        let q = p.n as f64 * independent::cell_charge(&p, u);
        let o = sim.outputs();
        assert!((o.q - q).abs() < 1e-12 * q, "Q {} vs {q}", o.q);
        println!("κ0 {kappa0}: Q error {:.1e}", (o.q - q).abs() / q);
        for (i, theta) in joint_angles_n5(o).iter().enumerate() {
            let rel = (theta - expected).abs() / (expected - kappa0 * p.l / 5.0).abs();
            println!("κ0 {kappa0}, joint {i}: θ − θ⁰ error {rel:.1e}");
            assert!(
                rel < 1e-12,
                "κ0 {kappa0}, joint {i}: {theta} vs {expected}: {rel:e}"
            );
        }
    }
}

/// Tip of the chain with equal relative angles θ: RFE_0 and RFE_n of L/(2n), the others
/// L/n (docs/model.md §1), as a closed-form geometric sum.
fn arc_tip(l: f64, n: usize, theta: f64) -> (f64, f64) {
    let seg = l / n as f64;
    // Σ_{i=1}^{n−1} e^{iiθ} = e^{iθ}(1 − e^{i(n−1)θ}) / (1 − e^{iθ}) (θ ≠ 0).
    let (nr, ni) = (
        1.0 - ((n - 1) as f64 * theta).cos(),
        -((n - 1) as f64 * theta).sin(),
    );
    let (dr, di) = (1.0 - theta.cos(), -theta.sin());
    let den = dr * dr + di * di;
    let (qr, qi) = ((nr * dr + ni * di) / den, (ni * dr - nr * di) / den);
    let (sr, si) = (
        theta.cos() * qr - theta.sin() * qi,
        theta.sin() * qr + theta.cos() * qi,
    );
    let nt = n as f64 * theta;
    (
        0.5 * seg + seg * sr + 0.5 * seg * nt.cos(),
        seg * si + 0.5 * seg * nt.sin(),
    )
}

#[test]
fn uniform_moment_bends_the_chain_into_a_circular_arc() {
    // Equal moments and stiffnesses at rest give equal joint angles θ = M/k, computed from
    // the parameters; a larger α takes the tip past a full turn.
    for (alpha, past_full_turn) in [(3.6e-10, false), (5e-10, true)] {
        let p = Params {
            alpha,
            ..Params::default()
        };
        let n = p.n;
        let u = 1.1;
        let sim = run(p.clone(), u, 0.0, 1e-10, 1.0, 40.0, |_, _| ());
        let theta = independent::static_joint_angle(&p, u);
        let o = sim.outputs();
        let rel = (o.theta_tip - n as f64 * theta).abs() / (n as f64 * theta);
        println!(
            "α {alpha}: θ_tip error {rel:.1e}, tip error {:.1e} L",
            (o.x_tip - arc_tip(p.l, n, theta).0)
                .abs()
                .max((o.y_tip - arc_tip(p.l, n, theta).1).abs())
                / p.l
        );
        assert!(
            rel < 1e-8,
            "θ_tip {} vs {}: {rel:e}",
            o.theta_tip,
            n as f64 * theta
        );
        assert_eq!(
            o.theta_tip.abs() > 2.0 * PI,
            past_full_turn,
            "θ_tip = {}",
            o.theta_tip
        );
        let (x, yy) = arc_tip(p.l, n, theta);
        let tol = 1e-12 * p.l;
        assert!(
            (o.x_tip - x).abs() < tol && (o.y_tip - yy).abs() < tol,
            "{o:?} vs {x} {yy}"
        );
        // The joints (beam stations k = 1, 3, …, 9 for n = 5) lie on one circle of
        // radius (L/n) / (2 sin(θ/2)) around the centre of the arc.
        let r = p.l / n as f64 / (2.0 * (0.5 * theta).sin().abs());
        // Centre: perpendicular to the chord from joint 1 to joint 2 through its middle.
        let (ax, ay) = (o.shape_x[1], o.shape_y[1]);
        let (bx, by) = (o.shape_x[3], o.shape_y[3]);
        let (mx, my) = (0.5 * (ax + bx), 0.5 * (ay + by));
        let chord = ((bx - ax).powi(2) + (by - ay).powi(2)).sqrt();
        // Signed distance of the centre from the chord, left of the chord for 0 < θ < π.
        let d = 0.5 * chord / (0.5 * theta).tan();
        let (cx, cy) = (mx - d * (by - ay) / chord, my + d * (bx - ax) / chord);
        for k in (1..10).step_by(2) {
            let dist = ((o.shape_x[k] - cx).powi(2) + (o.shape_y[k] - cy).powi(2)).sqrt();
            assert!((dist - r).abs() < 1e-12 * p.l, "station {k}: {dist} vs {r}");
        }
    }
}

#[test]
fn two_micronewton_tip_force_bends_n3_as_model_md_section_9_says() {
    let p = Params {
        n: 3,
        ..Params::default()
    };
    let f = -2e-6;
    let dt = 1e-3;
    let mut series = vec![0.0];
    let sim = run(p.clone(), 0.0, f, 1e-10, dt, 10.0, |_, o| {
        series.push(o.theta_tip)
    });
    // The first minimum, between samples by a parabola through the three around it.
    let k = (1..series.len() - 1)
        .find(|&k| series[k] <= series[k - 1] && series[k] < series[k + 1])
        .expect("an overshoot");
    let (a, b, c) = (series[k - 1], series[k], series[k + 1]);
    let d = 0.5 * (a - c) / (a - 2.0 * b + c);
    let peak = ((k as f64 + d) * dt, b - 0.25 * (a - c) * d);
    let o = sim.outputs();
    assert_eq!(o.q, 0.0, "no charge: the bend is purely mechanical");
    // The static bend, from the parameters: k θ_i = ((r_tip − p_i) × F)_z at every joint.
    let theta = independent::static_angles_under_tip_force(&p, [0.0, f]);
    let tip_angle: f64 = theta.iter().sum();
    let tip = independent::tip(&p, &theta);
    println!(
        "peak θ_tip {:.4} at {:.4} s; static {:.6} (from the parameters {tip_angle:.6})",
        peak.1, peak.0, o.theta_tip
    );
    let rel = (o.theta_tip - tip_angle).abs() / tip_angle.abs();
    println!(
        "static θ_tip error {rel:.1e}, tip error {:.1e} L",
        (o.x_tip - tip[0]).abs().max((o.y_tip - tip[1]).abs()) / p.l
    );
    assert!(
        rel < 1e-8,
        "static θ_tip {} vs {tip_angle}: {rel:e}",
        o.theta_tip
    );
    let tol = 1e-11 * p.l;
    assert!(
        (o.x_tip - tip[0]).abs() < tol && (o.y_tip - tip[1]).abs() < tol,
        "tip ({}, {}) vs {tip:?}",
        o.x_tip,
        o.y_tip
    );
    // docs/model.md §9: the suddenly applied force overshoots (ζ = 0.39) to about −1.75 rad
    // at 27 ms, and settles at −1.31 rad, below π/2 as it must be for a force fixed in space.
    assert!((peak.1 + 1.75).abs() < 0.005, "peak θ_tip = {}", peak.1);
    assert!((peak.0 - 0.027).abs() < 0.0005, "peak at {} s", peak.0);
    assert!(
        (o.theta_tip + 1.31).abs() < 0.005,
        "static θ_tip = {}",
        o.theta_tip
    );
}
