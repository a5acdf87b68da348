//! Profiling driver (not a benchmark table): the default experiment, n from the first
//! argument (default 5), repeated `reps` times (second argument, default 50). The third
//! argument picks the mode: `comm` (default; 2000 communication steps of 0.01 s, as an
//! importer would) or `half` (one `do_step` per half period, as the `4 steps` row of the
//! simulation bench). Run under callgrind (instruction counts do not depend on the load):
//! `cargo bench --bench profile_run --no-run`, then
//! `valgrind --tool=callgrind <binary> 5 1 half`.

use trilayer_fmu::model::Params;
use trilayer_fmu::simulation::Simulation;
use trilayer_fmu::variables::InputVar;

/// The default experiment's drive.
fn square(t: f64) -> f64 {
    trilayer_fmu::interface::DEFAULT_EXPERIMENT.u_at(t)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(5);
    let reps: usize = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(50);
    let half = args.get(3).is_some_and(|a| a == "half");
    let mut acc = 0.0;
    let mut stats = None;
    for _ in 0..reps {
        let params = Params {
            n,
            ..Params::default()
        };
        let mut sim = Simulation::new(params, 1e-6, 0.0).expect("valid defaults");
        let (steps, h) = if half { (4, 5.0) } else { (2000, 0.01) };
        for k in 0..steps {
            sim.set_input(InputVar::U, square(k as f64 * h));
            sim.do_step(h).expect("runs");
        }
        acc += sim.outputs().theta_tip;
        stats = Some(sim.stats());
    }
    println!("{acc:.17e} {stats:?}");
}
