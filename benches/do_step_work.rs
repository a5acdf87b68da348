//! Solver work per doStep of the safe core (counted step attempts, and wall time only as
//! a rough figure; docs/reliability.md): under inputs far outside the physical scale, for
//! normal runs, and in between. Measurements, not tests: nothing is asserted.
//!
//! `cargo bench --bench do_step_work` runs all three; `cargo bench --bench do_step_work --
//! crawl` (or `work`, `onset`) one of them.

use std::time::Instant;

use trilayer_fmu::model::Params;
use trilayer_fmu::simulation::{Simulation, DEFAULT_MAX_STEPS};
use trilayer_fmu::variables::InputVar;

fn main() {
    let which: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let wants = |name: &str| which.is_empty() || which.iter().any(|w| w == name);
    if wants("crawl") {
        crawl_under_a_newton_tip_force();
    }
    if wants("work") {
        work_per_do_step_of_normal_runs();
    }
    if wants("onset") {
        onset_of_the_crawl();
    }
}

/// `crawl`: internal steps and wall time per 10 ms doStep under a tip force of 1–2 N,
/// n = 5, 20, 100 (each first doStep ends in the work budget's Discard).
fn crawl_under_a_newton_tip_force() {
    for n in [5, 20, 100] {
        for f in [1.0, 2.0] {
            let p = Params {
                n,
                ..Params::default()
            };
            let rtol = p.rtol;
            let mut sim = Simulation::new(p, rtol, 0.0).expect("valid parameters");
            sim.set_input(InputVar::FTipY, f);
            let mut rows = Vec::new();
            for _ in 0..6 {
                let before = sim.stats();
                let t0 = Instant::now();
                let r = sim.do_step(0.01);
                let wall = t0.elapsed().as_secs_f64();
                let after = sim.stats();
                let steps = after.steps + after.rejected - before.steps - before.rejected;
                rows.push((steps, after.rhs_evals - before.rhs_evals, wall, r.is_ok()));
                if let Err(e) = r {
                    println!("  n = {n}, F = {f} N: {e}");
                    break;
                }
            }
            println!(
                "n = {n:2}, F_tip_y = {f} N: per 10 ms doStep (attempted steps, rhs, wall s, ok): {rows:?}"
            );
        }
    }
}

/// The drive of the default experiment: ±1.1 V square wave at 0.1 Hz, from +1.1 V.
fn square(t: f64, amplitude: f64, period: f64) -> f64 {
    if (t / (0.5 * period) + 1e-9).floor() as i64 % 2 == 0 {
        amplitude
    } else {
        -amplitude
    }
}

/// `work`: the most solver step attempts any one doStep of a normal run needs (default
/// experiment at several step sizes, the ±6 V clamp run, n = 100).
fn work_per_do_step_of_normal_runs() {
    let cases: [(&str, usize, f64, f64, f64, f64); 8] = [
        ("default n=5 h=1ms", 5, 1.1, 10.0, 1e-3, 20.0),
        ("default n=5 h=10ms", 5, 1.1, 10.0, 0.01, 20.0),
        ("default n=5 h=1s", 5, 1.1, 10.0, 1.0, 20.0),
        ("default n=5 h=5s", 5, 1.1, 10.0, 5.0, 20.0),
        ("default n=100 h=10ms", 100, 1.1, 10.0, 0.01, 20.0),
        ("default n=100 h=5s", 100, 1.1, 10.0, 5.0, 20.0),
        ("clamp ±6V n=1 h=20ms", 1, 6.0, 1.6, 0.02, 2.0),
        ("clamp ±6V n=5 h=10ms", 5, 6.0, 10.0, 0.01, 20.0),
    ];
    for (name, n, amplitude, period, h, stop) in cases {
        let p = Params {
            n,
            ..Params::default()
        };
        let mut sim = Simulation::new(p, 1e-6, 0.0).expect("valid parameters");
        let (mut worst, mut worst_rhs, mut total) = (0, 0, 0);
        let steps = (stop / h).round() as usize;
        let t0 = Instant::now();
        for k in 0..steps {
            sim.set_input(InputVar::U, square(k as f64 * h, amplitude, period));
            let before = sim.stats();
            sim.do_step(h).expect("a normal run");
            let after = sim.stats();
            let s = after.steps + after.rejected - before.steps - before.rejected;
            worst = worst.max(s);
            worst_rhs = worst_rhs.max(after.rhs_evals - before.rhs_evals);
            total += s;
        }
        println!(
            "{name}: most attempts in one doStep {worst} (rhs {worst_rhs}), {total} in {stop} s, wall {:.2} s",
            t0.elapsed().as_secs_f64()
        );
    }
}

/// `onset`: attempts per 10 ms doStep at tip forces and voltages of 10–1000 times the
/// beam's scale, between the normal runs and the crawl.
fn onset_of_the_crawl() {
    let p = Params::default();
    let sim0 = Simulation::new(p.clone(), 1e-6, 0.0).unwrap();
    let f0 = sim0.constants().ei / (p.l * p.l);
    for (what, x) in [
        ("F", 10.0),
        ("F", 30.0),
        ("F", 100.0),
        ("F", 300.0),
        ("F", 1000.0),
        ("U", 10.0),
        ("U", 30.0),
        ("U", 100.0),
    ] {
        let mut sim = Simulation::new(p.clone(), 1e-6, 0.0).unwrap();
        match what {
            "F" => sim.set_input(InputVar::FTipY, x * f0),
            _ => sim.set_input(InputVar::U, x * 1.5),
        }
        sim.set_max_steps(DEFAULT_MAX_STEPS);
        let mut row = Vec::new();
        for _ in 0..10 {
            let b = sim.stats();
            let r = sim.do_step(0.01);
            let a = sim.stats();
            row.push(a.steps + a.rejected - b.steps - b.rejected);
            if r.is_err() {
                break;
            }
        }
        println!("{what} = {x} × scale: attempts per 10 ms doStep {row:?}");
    }
}
