//! The integrator state as plain data: a restored run continues bit for bit, and
//! `IntegratorState::check` refuses states no integrator can continue from (the byte
//! format is the simulation's, tested in tests/solver/simulation.rs).

use trilayer_fmu::solver::{IntegratorState, Rodas4, Tolerances};

use trilayer_testkit::ode::van_der_pol;

fn solver() -> Rodas4 {
    let mut s = Rodas4::new(
        2,
        Tolerances {
            rtol: 1e-6,
            atol: vec![1e-8, 1e-6],
        },
    );
    s.reset(0.0, &[2.0, 0.0]);
    s
}

fn bits(y: &[f64]) -> Vec<u64> {
    y.iter().map(|v| v.to_bits()).collect()
}

#[test]
fn restored_run_continues_bit_for_bit() {
    let mut sys = van_der_pol();
    let mut a = solver();
    // Run A to t1 in communication steps, with a discontinuity notice on the way and one
    // right before the snapshot (the first step after a jump is tried differently, so that
    // is part of the state).
    for k in 1..=37 {
        a.advance_to(&mut sys, k as f64 * 0.0271, 100_000).unwrap();
        if k == 20 || k == 37 {
            a.notify_discontinuity();
        }
    }
    let saved = a.state();
    assert_eq!(saved.check(), Ok(()));
    for k in 38..=80 {
        a.advance_to(&mut sys, k as f64 * 0.0271, 100_000).unwrap();
    }

    // Restore into a fresh integrator (and a fresh system) and run on to t2.
    let restored: IntegratorState = saved.clone();
    let mut sys_b = van_der_pol();
    let mut b = Rodas4::new(
        2,
        Tolerances {
            rtol: 1.0,
            atol: vec![1.0],
        },
    );
    b.set_state(&restored);
    assert_eq!(b.state(), saved);
    for k in 38..=80 {
        b.advance_to(&mut sys_b, k as f64 * 0.0271, 100_000)
            .unwrap();
    }
    assert_eq!(a.t().to_bits(), b.t().to_bits());
    assert_eq!(bits(a.y()), bits(b.y()));
    assert_eq!(a.stats(), b.stats());
    assert_eq!(a.state(), b.state());
    // The plain-data copy works the same way (Clone of the whole integrator too).
    let mut c = a.clone();
    c.advance_to(&mut sys, 2.5, 100_000).unwrap();
    a.advance_to(&mut sys_b, 2.5, 100_000).unwrap();
    assert_eq!(bits(a.y()), bits(c.y()));
}

#[test]
fn states_no_integrator_can_continue_from_are_refused() {
    let mut sys = van_der_pol();
    let mut a = solver();
    a.advance_to(&mut sys, 0.3, 100_000).unwrap();
    let good = a.state();
    assert_eq!(good.check(), Ok(()));
    type Spoil = fn(&mut IntegratorState);
    let cases: [(&str, Spoil); 9] = [
        ("NaN time", |s| s.t = f64::NAN),
        ("negative h", |s| s.h = -1.0),
        ("infinite h_acc", |s| s.h_acc = f64::INFINITY),
        ("negative error memory", |s| s.err_acc = -1.0),
        ("unknown flags", |s| s.flags = 0x100),
        ("zero rtol", |s| s.tol.rtol = 0.0),
        ("NaN atol", |s| s.tol.atol[0] = f64::NAN),
        ("atol of another length", |s| s.tol.atol.push(1.0)),
        ("infinite y", |s| s.y[1] = f64::INFINITY),
    ];
    for (what, spoil) in cases {
        let mut bad = good.clone();
        spoil(&mut bad);
        assert!(bad.check().is_err(), "{what}");
    }
}
