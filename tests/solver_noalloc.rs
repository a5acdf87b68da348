//! No heap allocation per step: a counting global allocator (this test binary only)
//! sees zero allocations during `advance_to` after set-up.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use nalgebra::DMatrix;
use trilayer_fmu::solver::{DenseSystem, Rodas4, Tolerances};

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
