//! The FMU's trajectories against the independent implementation of docs/model.md in
//! `independent.rs`: every communication point of a few short experiments, each output
//! within 1e-6 of its range over the run. A 1 % error in any coefficient of the model
//! (conductivity, capacitance, moment, stiffness, damping, mass) moves some output by far
//! more than that (docs/testing.md lists which test catches which).

use trilayer_fmu::model::Params;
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

const NAMES: [&str; 10] = [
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
];

fn fields(s: &Sample) -> [f64; 10] {
    [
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
    ]
}

/// Runs both implementations, sampling after each step (before the input changes there);
/// returns, per output, the largest deviation over the run divided by the output's range.
fn worst_deviation(e: &Experiment) -> [f64; 10] {
    let mut sim = Simulation::new(e.params.clone(), 1e-10, 0.0).expect("valid parameters");
    sim.set_input(InputVar::FTipX, e.f_tip[0]);
    sim.set_input(InputVar::FTipY, e.f_tip[1]);
    let mut reference = Model::new(e.params.clone());
    reference.f_tip = e.f_tip;
    let mut y = reference.initial_state();
    let (mut ours, mut theirs) = (Vec::new(), Vec::new());
    let mut next = 0;
    for k in 0..=e.steps {
        let t = k as f64 * e.h;
        if k > 0 {
            sim.do_step(e.h).expect("step");
            reference.advance(&mut y, t - e.h, t, 1e-11);
            let o = sim.outputs();
            ours.push([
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
            ]);
            theirs.push(fields(&reference.sample(&y)));
        }
        while next < e.inputs.len() && (e.inputs[next].0 - t).abs() < 1e-9 {
            sim.set_input(InputVar::U, e.inputs[next].1);
            reference.u_in = e.inputs[next].1;
            next += 1;
        }
    }
    let mut worst = [0.0; 10];
    for c in 0..10 {
        let lo = theirs.iter().map(|s| s[c]).fold(f64::INFINITY, f64::min);
        let hi = theirs
            .iter()
            .map(|s| s[c])
            .fold(f64::NEG_INFINITY, f64::max);
        let range = (hi - lo).max(f64::MIN_POSITIVE);
        for (a, b) in ours.iter().zip(&theirs) {
            worst[c] = f64::max(worst[c], (a[c] - b[c]).abs() / range);
        }
    }
    worst
}

fn check(name: &str, e: Experiment) {
    let worst = worst_deviation(&e);
    let table: Vec<String> = NAMES
        .iter()
        .zip(&worst)
        .map(|(n, w)| format!("{n} {w:.1e}"))
        .collect();
    println!("{name}: deviation / range: {}", table.join(", "));
    for (c, w) in worst.iter().enumerate() {
        assert!(
            *w < TOL,
            "{name}: {} deviates by {w:e} of its range",
            NAMES[c]
        );
    }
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
