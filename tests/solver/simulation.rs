//! The Simulation glue (Actuator + Rodas4 + inputs): exact communication points, input
//! ramps, failure keeping the last accepted state, clamp warnings once per run, and the
//! serialized state (bit-for-bit continuation; refusal of any corrupt byte string).

use trilayer_fmu::model::Params;
use trilayer_fmu::simulation::{SimError, Simulation};
use trilayer_fmu::variables::InputVar;

/// The default experiment's drive.
fn square(t: f64) -> f64 {
    trilayer_fmu::interface::DEFAULT_EXPERIMENT.u_at(t)
}

fn out_bits(sim: &Simulation) -> Vec<u64> {
    let o = sim.outputs();
    let mut v = vec![
        o.i,
        o.theta_tip,
        o.x_tip,
        o.y_tip,
        o.q,
        o.w_in,
        o.e_kin,
        o.w_mod,
    ];
    v.extend_from_slice(&o.v);
    v.extend_from_slice(&o.shape_y);
    v.extend_from_slice(sim.state_vector());
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn restored_simulation_continues_bit_for_bit() {
    let mut a = Simulation::new(Params::default(), 1e-6, 0.0).unwrap();
    let mut t = 0.0;
    for k in 0..420 {
        a.set_input(InputVar::U, square(t + 1e-9));
        if k == 300 {
            a.set_input_derivative(InputVar::FTipY, -1e-6);
        }
        a.do_step(0.0125).unwrap();
        t = a.time();
    }
    a.set_input_derivative(InputVar::U, 0.3);
    let mut bytes = Vec::new();
    a.serialize(&mut bytes);
    assert_eq!(&bytes[..8], b"TRLYCORE");
    let mut b = Simulation::deserialize(&bytes).unwrap();
    assert_eq!(out_bits(&a), out_bits(&b));
    assert_eq!(a.stats(), b.stats());
    for sim in [&mut a, &mut b] {
        let mut t = sim.time();
        for _ in 0..500 {
            sim.do_step(0.0125).unwrap();
            t += 0.0125;
            sim.set_input(InputVar::U, square(t + 1e-9));
        }
    }
    assert_eq!(a.time().to_bits(), b.time().to_bits());
    assert_eq!(out_bits(&a), out_bits(&b));
    assert_eq!(a.stats(), b.stats());
    let (mut x, mut y) = (Vec::new(), Vec::new());
    a.serialize(&mut x);
    b.serialize(&mut y);
    assert_eq!(x, y);
}

#[test]
fn deserialize_never_panics_and_refuses_corrupt_bytes() {
    let mut a = Simulation::new(Params::default(), 1e-6, 0.0).unwrap();
    a.set_input(InputVar::U, 1.1);
    a.do_step(0.5).unwrap();
    let mut bytes = Vec::new();
    a.serialize(&mut bytes);
    for len in 0..bytes.len() {
        match Simulation::deserialize(&bytes[..len]) {
            Err(SimError::State(m)) => assert!(!m.is_empty()),
            other => panic!("truncated to {len}: {other:?}"),
        }
    }
    let mut longer = bytes.clone();
    longer.push(0);
    assert!(matches!(
        Simulation::deserialize(&longer),
        Err(SimError::State(_))
    ));
    let mut wrong_version = bytes.clone();
    wrong_version[8] = 9;
    assert!(matches!(
        Simulation::deserialize(&wrong_version),
        Err(SimError::State(_))
    ));
    // Random flips of 1–4 bits: never a panic; an accepted state is usable.
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    for _ in 0..800 {
        let mut b = bytes.clone();
        for _ in 0..=(next() % 4) {
            let bit = (next() % (8 * b.len() as u64)) as usize;
            b[bit / 8] ^= 1 << (bit % 8);
        }
        if let Ok(mut s) = Simulation::deserialize(&b) {
            s.set_max_steps(2000);
            let _ = s.do_step(0.01);
        }
    }
    // Random garbage behind a valid magic and version.
    for len in [16usize, 64, 300, 1000] {
        let mut b = bytes[..16].to_vec();
        b.extend((0..len).map(|_| next() as u8));
        assert!(Simulation::deserialize(&b).is_err());
    }
}

#[test]
fn ramped_input_ends_at_its_value_and_the_slope_resets() {
    let mut s = Simulation::new(Params::default(), 1e-8, 2.0).unwrap();
    s.set_input_derivative(InputVar::U, 0.5);
    s.do_step(0.4).unwrap();
    assert_eq!(s.time(), 2.4);
    assert!((s.input(InputVar::U) - 0.2).abs() < 1e-15);
    // The outputs see the held end value: v(0) = U.
    assert_eq!(s.outputs().v[0], s.input(InputVar::U));
    // A ramp over one step equals, to tolerance, the same ramp split in many steps.
    let mut r = Simulation::new(Params::default(), 1e-8, 2.0).unwrap();
    for _ in 0..40 {
        r.set_input_derivative(InputVar::U, 0.5);
        r.do_step(0.01).unwrap();
    }
    let (qa, qb) = (s.outputs().q, r.outputs().q);
    assert!((qa - qb).abs() < 1e-6 * qa.abs(), "{qa} vs {qb}");
}

#[test]
fn bad_arguments_and_exhausted_budgets_are_typed_errors() {
    let mut s = Simulation::new(Params::default(), 1e-6, 0.0).unwrap();
    for h in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(
            matches!(s.do_step(h), Err(SimError::Argument(_))),
            "h = {h}"
        );
    }
    s.set_input(InputVar::U, f64::NAN);
    assert!(matches!(s.do_step(0.1), Err(SimError::Argument(_))));
    s.set_input(InputVar::U, 1.1);
    s.set_max_steps(3);
    match s.do_step(1.0) {
        Err(SimError::Solver {
            last_successful_time,
            message,
        }) => {
            assert!((0.0..1.0).contains(&last_successful_time));
            assert_eq!(s.time(), last_successful_time);
            assert!(message.contains("more than 3"), "{message}");
        }
        other => panic!("expected a solver error, got {other:?}"),
    }
    // It goes on from the kept state with a larger budget.
    s.set_max_steps(100_000);
    let t = s.time();
    s.do_step(1.0).unwrap();
    assert_eq!(s.time(), t + 1.0);
    assert!(matches!(
        Simulation::new(
            Params {
                n: 0,
                ..Params::default()
            },
            1e-6,
            0.0
        ),
        Err(SimError::Param { parameter: "n", .. })
    ));
    assert!(matches!(
        Simulation::new(Params::default(), 0.0, 0.0),
        Err(SimError::Argument(_))
    ));
}

#[test]
fn clamp_warnings_come_once_per_law_and_run() {
    let mut s = Simulation::new(Params::default(), 1e-6, 0.0).unwrap();
    s.set_input(InputVar::U, 1.1);
    s.do_step(1.0).unwrap();
    assert!(s.take_warnings().is_empty(), "1.1 V stays in range");
    s.set_input(InputVar::U, 2.0);
    s.do_step(2.0).unwrap();
    let w = s.take_warnings();
    assert!(w.iter().any(|m| m.contains("sigma_top")), "{w:?}");
    assert!(
        w.iter().any(|m| m.contains("C_V") && m.contains("3.3 V")),
        "{w:?}"
    );
    assert!(w.iter().any(|m| m.contains("E_P")), "{w:?}");
    s.do_step(1.0).unwrap();
    s.set_input(InputVar::U, -2.0);
    s.do_step(2.0).unwrap();
    let again = s.take_warnings();
    assert!(again.iter().all(|m| !w.contains(m)), "repeated: {again:?}");
    // The warned flags survive serialization.
    let mut bytes = Vec::new();
    s.serialize(&mut bytes);
    let mut r = Simulation::deserialize(&bytes).unwrap();
    r.do_step(1.0).unwrap();
    let after = r.take_warnings();
    assert!(
        after.iter().all(|m| !w.contains(m) && !again.contains(m)),
        "{after:?}"
    );
}
