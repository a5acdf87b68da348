//! The electrical side of the integrated model: the lumped RC limit,
//! the half-cycle asymmetry of the paper and its disappearance for identical electrode
//! laws, and docs/model.md §9's expectations for the paper's square wave.

use trilayer_fmu::model::Params;
use trilayer_fmu::simulation::Simulation;
use trilayer_fmu::variables::InputVar;

#[test]
fn lumped_rc_with_constant_laws_is_an_exponential() {
    // n = 1, every law constant: one cell of capacitance C behind R = R_rail,1 + R_S,1.
    let (sigma_top, sigma_bot, c_v) = (800.0, 6000.0, 4.0e7);
    let p = Params {
        n: 1,
        c_sigma_top: [sigma_top, 0.0, 0.0, 0.0],
        c_sigma_bot: [sigma_bot, 0.0, 0.0, 0.0],
        c_c_v: [c_v, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        c_e_p: [22.7e6, 0.0, 0.0, 0.0],
        ..Params::default()
    };
    // docs/model.md §3 with n = 1: d_1 = L/2, cell length L.
    let c = c_v * p.b * p.h_p * p.l / 2.0;
    let r_s = p.h_s / (p.sigma_s * p.b * p.l);
    let r_rail = 0.5 * p.l / (p.h_p * p.b) * (1.0 / sigma_top + 1.0 / sigma_bot);
    let (r, u) = (r_rail + r_s, 1.0);
    let tau = r * c;
    let mut sim = Simulation::new(p, 1e-11, 0.0).unwrap();
    sim.set_input(InputVar::U, u);
    let i0 = sim.outputs().i;
    assert!((i0 - u / r).abs() < 1e-12 * (u / r), "{i0} vs {}", u / r);
    let dt = tau / 20.0;
    let (mut worst_i, mut worst_q) = (0.0f64, 0.0f64);
    for k in 1..=100 {
        sim.do_step(dt).unwrap();
        let t = k as f64 * dt;
        let exact = u / r * (-t / tau).exp();
        let i = sim.outputs().i;
        worst_i = worst_i.max((i - exact).abs() / exact);
        assert!((i - exact).abs() < 1e-9 * exact, "t = {t}: {i} vs {exact}");
        // The charge is the integral of the current.
        let q_exact = c * u * (1.0 - (-t / tau).exp());
        worst_q = worst_q.max((sim.outputs().q - q_exact).abs() / (c * u));
        assert!((sim.outputs().q - q_exact).abs() < 1e-11 * c * u, "t = {t}");
    }
    println!("RC limit: current error {worst_i:.1e} (relative), charge {worst_q:.1e} of C·U");
}

/// Current right after each jump of a ±1.1 V, 0.1 Hz square wave that starts at `first`,
/// over `periods` periods: `(time of the jump, current just after it)`.
fn jump_currents(p: Params, first: f64, periods: usize, rtol: f64) -> Vec<(f64, f64)> {
    let mut sim = Simulation::new(p, rtol, 0.0).unwrap();
    let mut out = Vec::new();
    let mut u = first;
    for _ in 0..2 * periods {
        sim.set_input(InputVar::U, u);
        out.push((sim.time(), sim.outputs().i));
        for _ in 0..50 {
            sim.do_step(0.1).unwrap();
        }
        u = -u;
    }
    out
}

#[test]
fn half_cycles_differ_with_the_paper_laws_and_match_for_identical_laws() {
    // Jumps at 10 s (−1.1 → +1.1) and 15 s (+1.1 → −1.1) of the paper's wave.
    let paper = jump_currents(Params::default(), 1.1, 2, 1e-8);
    let (up, down) = (paper[2].1, paper[3].1);
    assert!(up > 0.0 && down < 0.0);
    assert!((down.abs() / up - 1.0).abs() > 0.5, "peaks {up} and {down}");

    // Identical laws for both electrodes (σ_bot's law equals σ_top's: each electrode,
    // oxidized or reduced, conducts alike): the line is odd in U. With α = 0 the
    // mechanics stays at rest, so the integrator sees exact mirror images of one run in
    // the other — the mirrored transitions' peaks agree to rounding.
    let sym = Params {
        c_sigma_bot: Params::default().c_sigma_top,
        alpha: 0.0,
        ..Params::default()
    };
    let a = jump_currents(sym.clone(), 1.1, 1, 1e-8);
    let b = jump_currents(sym, -1.1, 1, 1e-8);
    for (x, y) in a.iter().zip(&b) {
        assert!(
            (x.1 + y.1).abs() <= 4.0 * f64::EPSILON * x.1.abs(),
            "{x:?} vs {y:?}"
        );
    }
    // And the asymmetry with α = 0 and the paper's laws is as large: it is electrical.
    let asym = Params {
        alpha: 0.0,
        ..Params::default()
    };
    let a = jump_currents(asym.clone(), 1.1, 1, 1e-8);
    let b = jump_currents(asym, -1.1, 1, 1e-8);
    assert!(
        (a[1].1 + b[1].1).abs() > 0.1 * a[1].1.abs(),
        "{a:?} vs {b:?}"
    );
}

#[test]
fn paper_square_wave_matches_model_md_section_9() {
    let mut sim = Simulation::new(Params::default(), 1e-7, 0.0).unwrap();
    let (mut tip_lo, mut tip_hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut i_lo, mut i_hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut split = None;
    let h = 0.005;
    for k in 0..4000 {
        let t = k as f64 * h;
        let u = trilayer_fmu::interface::DEFAULT_EXPERIMENT.u_at(t);
        sim.set_input(InputVar::U, u);
        let o = sim.outputs();
        i_lo = i_lo.min(o.i);
        i_hi = i_hi.max(o.i);
        sim.do_step(h).unwrap();
        let o = sim.outputs();
        tip_lo = tip_lo.min(o.theta_tip);
        tip_hi = tip_hi.max(o.theta_tip);
        if k == 999 {
            // End of the first half period from rest.
            split = Some((o.e_el / o.w_in, o.w_joule / o.w_in, o.w_act / o.w_in));
        }
    }
    // §9 gives these to two or three digits; each must hold to half a unit of the last one
    // (measured −5.048 / +5.794 rad, −7.387 / +3.329 mA, 0.6295 / 0.3705, 2.90e-5). The
    // trajectories are checked far more tightly against an independent model in
    // trajectories.rs; this test keeps the documented figures true.
    println!("θ_tip {tip_lo} … {tip_hi}, i {i_lo} … {i_hi}, shares {split:?}");
    assert!(
        (tip_lo + 5.0).abs() < 0.05 && (tip_hi - 5.8).abs() < 0.05,
        "{tip_lo} {tip_hi}"
    );
    assert!(
        (i_hi - 3.3e-3).abs() < 0.05e-3 && (i_lo + 7.4e-3).abs() < 0.05e-3,
        "{i_lo} {i_hi}"
    );
    let (stored, dissipated, mechanical) = split.unwrap();
    assert!(
        (stored - 0.63).abs() < 0.005 && (dissipated - 0.37).abs() < 0.005,
        "{split:?}"
    );
    assert!((mechanical - 3e-5).abs() < 0.5e-5, "{split:?}");
}
