//! The FMU's trajectories against the independent implementation of docs/model.md in
//! `independent.rs`: every communication point of a few short experiments, each output
//! within 1e-6 of its range over the run. A 1 % error in any coefficient of the model
//! (conductivity, capacitance, moment, stiffness, damping, mass) moves some output by far
//! more than that (docs/testing.md lists which test catches which).

use trilayer_fmu::model::{Outputs, Params, STATIONS};
use trilayer_fmu::simulation::Simulation;
use trilayer_fmu::variables::InputVar;

use crate::independent::{Model, Sample};

/// Allowed deviation, as a fraction of each output's range over the run.
const TOL: f64 = 1e-7;

/// One experiment: parameters, a held tip force, `(t, U)` input changes at communication
/// points, `steps` communication steps of `h`.
struct Experiment {
    params: Params,
    f_tip: [f64; 2],
    inputs: &'static [(f64, f64)],
    h: f64,
    steps: usize,
}

/// The compared outputs, by their FMI names.
fn names() -> Vec<String> {
    let mut names: Vec<String> = [
        "i",
        "Q",
        "theta_tip",
        "x_tip",
        "y_tip",
        "W_in",
        "W_joule",
        "E_el",
        "W_act",
        "W_damp",
        "W_ext",
        "W_mod",
        "E_kin",
        "E_pot",
    ]
    .map(String::from)
    .to_vec();
    for array in ["v", "shape_x", "shape_y"] {
        names.extend((0..STATIONS).map(|k| format!("{array}[{k}]")));
    }
    names
}

fn ours(o: &Outputs) -> Vec<f64> {
    let mut x = vec![
        o.i,
        o.q,
        o.theta_tip,
        o.x_tip,
        o.y_tip,
        o.w_in,
        o.w_joule,
        o.e_el,
        o.w_act,
        o.w_damp,
        o.w_ext,
        o.w_mod,
        o.e_kin,
        o.e_pot,
    ];
    x.extend(o.v.iter().chain(&o.shape_x).chain(&o.shape_y));
    x
}

fn theirs(s: &Sample) -> Vec<f64> {
    let mut x = vec![
        s.i,
        s.q,
        s.theta_tip,
        s.x_tip,
        s.y_tip,
        s.w_in,
        s.w_joule,
        s.e_el,
        s.w_act,
        s.w_damp,
        s.w_ext,
        s.w_mod,
        s.e_kin,
        s.e_pot,
    ];
    x.extend(s.v.iter().chain(&s.shape_x).chain(&s.shape_y));
    x
}

/// Runs both implementations, sampling after each step (before the input changes there);
/// returns, per output, the largest deviation over the run divided by the output's range.
fn worst_deviation(e: &Experiment) -> Vec<f64> {
    let mut sim = Simulation::new(e.params.clone(), 1e-10, 0.0).expect("valid parameters");
    sim.set_input(InputVar::FTipX, e.f_tip[0]);
    sim.set_input(InputVar::FTipY, e.f_tip[1]);
    let mut reference = Model::new(e.params.clone());
    reference.f_tip = e.f_tip;
    let mut y = reference.initial_state();
    let (mut a, mut b) = (Vec::new(), Vec::new());
    let mut next = 0;
    for k in 0..=e.steps {
        let t = k as f64 * e.h;
        if k > 0 {
            sim.do_step(e.h).expect("step");
            reference.advance(&mut y, t - e.h, t, 1e-11);
            a.push(ours(sim.outputs()));
            b.push(theirs(&reference.sample(&y)));
        }
        while next < e.inputs.len() && (e.inputs[next].0 - t).abs() < 1e-9 {
            sim.set_input(InputVar::U, e.inputs[next].1);
            reference.u_in = e.inputs[next].1;
            next += 1;
        }
    }
    let mut worst = vec![0.0; b[0].len()];
    for (c, worst) in worst.iter_mut().enumerate() {
        let lo = b.iter().map(|s| s[c]).fold(f64::INFINITY, f64::min);
        let hi = b.iter().map(|s| s[c]).fold(f64::NEG_INFINITY, f64::max);
        let range = (hi - lo).max(f64::MIN_POSITIVE);
        for (x, y) in a.iter().zip(&b) {
            *worst = f64::max(*worst, (x[c] - y[c]).abs() / range);
        }
    }
    worst
}

/// Runs `e` and asserts every output within [`TOL`] of its range; prints the deviations.
fn check(name: &str, e: Experiment) {
    let worst = worst_deviation(&e);
    let names = names();
    let table: Vec<String> = names
        .iter()
        .zip(&worst)
        .map(|(n, w)| format!("{n} {w:.1e}"))
        .collect();
    println!("{name}: deviation / range: {}", table.join(", "));
    let (c, w) = worst
        .iter()
        .enumerate()
        .fold((0, 0.0), |m, (c, &w)| if w > m.1 { (c, w) } else { m });
    println!("{name}: largest {} {w:.1e}", names[c]);
    assert!(
        w < TOL,
        "{name}: {} deviates by {w:e} of its range",
        names[c]
    );
}

fn base(n: usize) -> Params {
    Params {
        n,
        ..Params::default()
    }
}

#[test]
fn square_wave_n3_matches_the_independent_model() {
    let e = Experiment {
        params: base(3),
        f_tip: [0.0, 0.0],
        inputs: &[(0.0, 1.1), (0.3, -1.1)],
        h: 0.01,
        steps: 60,
    };
    check("square_n3", e);
}

#[test]
fn default_beam_n5_matches_the_independent_model() {
    // The default beam and drive, over the first switch of a faster square wave.
    let e = Experiment {
        params: base(5),
        f_tip: [0.0, 0.0],
        inputs: &[(0.0, 1.1), (0.2, -1.1)],
        h: 0.01,
        steps: 40,
    };
    check("default_n5", e);
}

#[test]
fn tip_force_step_n2_matches_the_independent_model() {
    // Purely mechanical: the overshoot and ring-down of the chain's inertia, no charge.
    let e = Experiment {
        params: base(2),
        f_tip: [0.0, -1e-6],
        inputs: &[(0.0, 0.0)],
        h: 0.002,
        steps: 100,
    };
    check("tipforce_n2", e);
}

#[test]
fn massless_n3_matches_the_independent_model() {
    let e = Experiment {
        params: Params {
            massless: true,
            ..base(3)
        },
        f_tip: [0.0, 0.0],
        inputs: &[(0.0, 1.1)],
        h: 0.01,
        steps: 50,
    };
    check("massless_n3", e);
}

#[test]
fn curved_beam_with_a_tip_force_n3_matches_the_independent_model() {
    let e = Experiment {
        params: Params {
            kappa0: 100.0,
            zeta: 0.039,
            ..base(3)
        },
        f_tip: [1e-7, 2e-7],
        inputs: &[(0.0, -1.1), (0.25, 1.1)],
        h: 0.01,
        steps: 50,
    };
    check("curved_n3", e);
}

#[test]
fn drive_beyond_the_fitted_ranges_n1_matches_the_independent_model() {
    // ±6 V: u passes the ends of every fitted range, where the laws are held.
    let e = Experiment {
        params: base(1),
        f_tip: [0.0, 0.0],
        inputs: &[(0.0, 6.0), (0.8, -6.0)],
        h: 0.02,
        steps: 80,
    };
    check("clamped_n1", e);
}
