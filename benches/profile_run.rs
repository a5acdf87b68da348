//! Profiling driver (not a benchmark table): the default experiment, n from the first
//! argument (default 5), repeated `reps` times (second argument, default 50), one
//! communication step of 0.01 s as an importer would. Run under perf or callgrind:
//! `cargo bench --bench profile_run --no-run` then `perf record <binary> 5 50`.

use trilayer_fmu::model::Params;
use trilayer_fmu::simulation::Simulation;
use trilayer_fmu::variables::InputVar;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(5);
    let reps: usize = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(50);
    let mut acc = 0.0;
    for _ in 0..reps {
        let params = Params {
            n,
            ..Params::default()
        };
        let mut sim = Simulation::new(params, 1e-6, 0.0).expect("valid defaults");
        for k in 0..2000 {
            let t = k as f64 * 0.01;
            let u = if (t / 5.0 + 1e-9).floor() as i64 % 2 == 0 {
                1.1
            } else {
                -1.1
            };
            sim.set_input(InputVar::U, u);
            sim.do_step(0.01).expect("runs");
        }
        acc += sim.outputs().theta_tip;
    }
    println!("{acc}");
}
