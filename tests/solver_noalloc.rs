//! No heap allocation per step: a counting global allocator (this test binary only)
//! sees zero allocations during `advance_to` after set-up.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use nalgebra::DMatrix;
use trilayer_fmu::model::Params;
use trilayer_fmu::simulation::Simulation;
use trilayer_fmu::solver::{DenseSystem, Rodas4, Tolerances};
use trilayer_fmu::variables::InputVar;

struct Counting;

thread_local! {
    // Count only on the thread under test (the harness allocates on its own threads).
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<u64> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(|c| c.get()) {
            COUNT.with(|n| n.set(n.get() + 1));
        }
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if COUNTING.with(|c| c.get()) {
            COUNT.with(|n| n.set(n.get() + 1));
        }
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn advance_to_allocates_nothing_after_set_up() {
    let mut sys = DenseSystem::new(
        2,
        |_t: f64, y: &[f64], f: &mut [f64]| {
            f[0] = y[1];
            f[1] = ((1.0 - y[0] * y[0]) * y[1] - y[0]) / 1e-3;
        },
        |_t: f64, y: &[f64], j: &mut DMatrix<f64>| {
            j[(0, 1)] = 1.0;
            j[(1, 0)] = (-2.0 * y[0] * y[1] - 1.0) / 1e-3;
            j[(1, 1)] = (1.0 - y[0] * y[0]) / 1e-3;
        },
    );
    let mut s = Rodas4::new(
        2,
        Tolerances {
            rtol: 1e-6,
            atol: vec![1e-8; 2],
        },
    );
    s.reset(0.0, &[2.0, 0.0]);
    s.advance_to(&mut sys, 0.01, 100_000).unwrap(); // warm-up

    COUNTING.with(|c| c.set(true));
    let mut ok = true;
    for k in 2..=300 {
        ok &= s.advance_to(&mut sys, k as f64 * 0.01, 100_000).is_ok();
        if k % 50 == 0 {
            s.notify_discontinuity();
        }
    }
    COUNTING.with(|c| c.set(false));
    let allocations = COUNT.with(|n| n.get());
    assert!(ok);
    assert!(s.stats().steps > 300, "{:?}", s.stats());
    assert!(
        s.stats().rejected > 0,
        "exercise the rejection path too: {:?}",
        s.stats()
    );
    assert_eq!(allocations, 0);
}

#[test]
fn do_step_of_the_trilayer_allocates_nothing() {
    // The 1 kHz control loop case: Simulation::do_step with input changes, on the real
    // model (Actuator's structured linear algebra) — after the first steps.
    for n in [1, 5, 20] {
        let params = Params {
            n,
            ..Params::default()
        };
        let mut sim = Simulation::new(params, 1e-6, 0.0).unwrap();
        sim.set_input(InputVar::U, 1.1);
        sim.do_step(0.01).unwrap();
        COUNT.with(|c| c.set(0));
        COUNTING.with(|c| c.set(true));
        let mut ok = true;
        for k in 0..400 {
            let u = if (k / 100) % 2 == 0 { 1.1 } else { -1.1 };
            sim.set_input(InputVar::U, u);
            sim.set_input_derivative(InputVar::FTipY, 1e-6);
            ok &= sim.do_step(0.001).is_ok();
        }
        COUNTING.with(|c| c.set(false));
        let allocations = COUNT.with(|c| c.get());
        assert!(ok);
        assert_eq!(allocations, 0, "n = {n}");
    }
}
