//! Energy balances of docs/model.md §6 to solver accuracy, and convergence of the outputs
//! with the tolerance.

use trilayer_fmu::interface::DEFAULT_EXPERIMENT;
use trilayer_fmu::model::{Outputs, Params};
use trilayer_fmu::simulation::Simulation;
use trilayer_fmu::variables::InputVar;

/// The default drive.
fn square(t: f64) -> f64 {
    DEFAULT_EXPERIMENT.u_at(t)
}

/// The default experiment's square wave, sampled after every communication step.
fn run(params: Params, rtol: f64, h: f64, t_end: f64, mut sample: impl FnMut(&Outputs)) {
    let mut sim = Simulation::new(params, rtol, 0.0).unwrap();
    let steps = (t_end / h).round() as usize;
    for k in 0..steps {
        sim.set_input(InputVar::U, square(k as f64 * h));
        sim.do_step(h).unwrap();
        sample(sim.outputs());
    }
}

#[test]
fn electrical_and_mechanical_balances_hold_on_a_square_wave() {
    // The default beam, and a short initially curved one (θ⁰ ≠ 0).
    let curved = Params {
        n: 3,
        kappa0: 100.0,
        ..Params::default()
    };
    for params in [Params::default(), curved] {
        let mut rows = Vec::new();
        let mut sim = Simulation::new(params, 1e-10, 0.0).unwrap();
        let e_pot0 = sim.outputs().e_pot;
        for k in 0..1000 {
            sim.set_input(InputVar::U, square(k as f64 * 0.02));
            sim.do_step(0.02).unwrap();
            rows.push(sim.outputs().clone());
        }
        let el_scale = rows.iter().map(|o| o.w_in.abs()).fold(0.0, f64::max);
        let mech_scale = rows
            .iter()
            .map(|o| {
                [
                    o.w_act,
                    o.w_ext,
                    o.e_kin,
                    o.e_pot - e_pot0,
                    o.w_damp,
                    o.w_mod,
                ]
                .iter()
                .fold(0.0f64, |a, v| a.max(v.abs()))
            })
            .fold(0.0, f64::max);
        assert!(
            el_scale > 1e-4 && mech_scale > 1e-9,
            "{el_scale} {mech_scale}"
        );
        let (mut worst_el, mut worst_mech) = (0.0f64, 0.0f64);
        for (k, o) in rows.iter().enumerate() {
            let el = o.w_in - o.w_joule - o.e_el;
            let mech = o.w_act + o.w_ext - (o.e_kin + (o.e_pot - e_pot0) + o.w_damp - o.w_mod);
            worst_el = worst_el.max(el.abs() / el_scale);
            worst_mech = worst_mech.max(mech.abs() / mech_scale);
            assert!(el.abs() < 1e-11 * el_scale, "step {k}: electrical {el:e}");
            assert!(
                mech.abs() < 1e-9 * mech_scale,
                "step {k}: mechanical {mech:e} of {mech_scale:e}"
            );
        }
        println!("balances: electrical {worst_el:.1e}, mechanical {worst_mech:.1e} of scale");
    }
}

#[test]
fn tip_force_work_enters_the_mechanical_balance() {
    let mut sim = Simulation::new(Params::default(), 1e-10, 0.0).unwrap();
    let e_pot0 = sim.outputs().e_pot;
    let (mut scale, mut worst) = (0.0f64, 0.0f64);
    for k in 0..400 {
        let t = k as f64 * 0.01;
        sim.set_input(InputVar::U, square(t));
        sim.set_input(InputVar::FTipX, 1e-6 * (3.0 * t).sin());
        sim.set_input_derivative(InputVar::FTipY, if k % 100 < 50 { 1e-4 } else { -1e-4 });
        sim.do_step(0.01).unwrap();
        let o = sim.outputs();
        scale = scale.max(o.w_ext.abs()).max(o.w_act.abs()).max(o.w_damp);
        let mech = o.w_act + o.w_ext - (o.e_kin + (o.e_pot - e_pot0) + o.w_damp - o.w_mod);
        worst = worst.max(mech.abs() / scale);
        assert!(mech.abs() < 1e-9 * scale, "t = {t}: {mech:e} of {scale:e}");
    }
    println!("balance with tip force: {worst:.1e} of scale");
    assert!(
        sim.outputs().w_ext.abs() > 1e-3 * scale,
        "the force did work"
    );
}

fn picks(o: &Outputs) -> Vec<f64> {
    let mut v = vec![
        o.i,
        o.theta_tip,
        o.x_tip,
        o.y_tip,
        o.q,
        o.strain,
        o.w_in,
        o.w_joule,
        o.e_el,
        o.w_act,
        o.e_kin,
        o.e_pot,
        o.w_damp,
        o.w_mod,
    ];
    v.extend_from_slice(&o.v);
    v.extend_from_slice(&o.shape_x);
    v.extend_from_slice(&o.shape_y);
    v
}

#[test]
fn rtol_1e_6_agrees_with_rtol_1e_11_within_1e_4_of_each_range() {
    let mut fine = Vec::new();
    run(Params::default(), 1e-11, 0.05, 20.0, |o| {
        fine.push(picks(o))
    });
    let mut coarse = Vec::new();
    run(Params::default(), 1e-6, 0.05, 20.0, |o| {
        coarse.push(picks(o))
    });
    let m = fine[0].len();
    for j in 0..m {
        let lo = fine.iter().map(|r| r[j]).fold(f64::INFINITY, f64::min);
        let hi = fine.iter().map(|r| r[j]).fold(f64::NEG_INFINITY, f64::max);
        let range = hi - lo;
        if range == 0.0 {
            continue; // v(0) = U and the clamp point are exact in both runs
        }
        let worst = fine
            .iter()
            .zip(&coarse)
            .map(|(a, b)| (a[j] - b[j]).abs())
            .fold(0.0, f64::max);
        assert!(
            worst < 1e-4 * range,
            "output {j}: {worst:e} of range {range:e}"
        );
    }
}
