//! The cost of a 1 kHz control-loop step through the C ABI (fmi2SetReal U, fmi2DoStep
//! 1 ms, fmi2GetReal of all outputs) next to the same step on the safe `Simulation`:
//! medians of wall time, a measurement, nothing asserted.
//!
//! `cargo bench --bench abi_overhead`.

use trilayer_fmu::model::Params;
use trilayer_fmu::simulation::Simulation;
use trilayer_fmu::variables::InputVar;
use trilayer_testkit::abi2::fmi2GetReal;
use trilayer_testkit::fmi::*;

fn drive(t: f64) -> f64 {
    (2.0 * std::f64::consts::PI * t).sin()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    const STEPS: usize = 20_000;
    let (mut via_fmi, mut direct) = (Vec::new(), Vec::new());
    for _ in 0..5 {
        let fmu = Fmu::new("overhead");
        fmu.init();
        let outs = output_vrs();
        let mut buf = vec![0.0; outs.len()];
        let start = std::time::Instant::now();
        let mut t = 0.0;
        for _ in 0..STEPS {
            assert_eq!(fmu.set_real(&[vr("U")], &[drive(t)]), fmi2OK);
            assert!(fmu.do_step(t, 1e-3) <= fmi2Warning);
            t += 1e-3;
            // SAFETY: both arrays hold outs.len() elements.
            let s = unsafe { fmi2GetReal(fmu.c, outs.as_ptr(), outs.len(), buf.as_mut_ptr()) };
            assert_eq!(s, fmi2OK);
        }
        via_fmi.push(start.elapsed().as_secs_f64() / STEPS as f64);

        let mut sim = Simulation::new(Params::default(), 1e-6, 0.0).expect("valid");
        let start = std::time::Instant::now();
        let mut t = 0.0;
        for _ in 0..STEPS {
            sim.set_input(InputVar::U, drive(t));
            sim.do_step(1e-3).expect("step");
            t += 1e-3;
            std::hint::black_box(sim.outputs());
        }
        direct.push(start.elapsed().as_secs_f64() / STEPS as f64);
    }
    println!(
        "per 1 ms step, median of 5 x {STEPS}: C ABI {:.2} us, Simulation {:.2} us",
        median(via_fmi) * 1e6,
        median(direct) * 1e6
    );
}
