//! Nothing is allocated per evaluation: rhs, time_derivative, jacobian, factorize, solve,
//! outputs and take_clamp_events run on the workspace that `Actuator::new` allocated.
//! A counting global allocator (this test binary only) proves it.

#![allow(clippy::needless_range_loop)] // index loops mirror the equations

use trilayer_fmu::model::{Actuator, Input, Outputs, Params};
use trilayer_fmu::solver::OdeSystem;

#[test]
fn evaluations_do_not_allocate() {
    for massless in [false, true] {
        for n in [1, 5, 30] {
            let mut a = Actuator::new(Params {
                n,
                massless,
                kappa0: 10.0,
                ..Params::default()
            })
            .unwrap();
            a.set_input(Input {
                u: 1.1,
                du: 0.5,
                f_tip: [1e-6, 2e-6],
                df_tip: [1e-6, 0.0],
                t0: 0.0,
            });
            let dim = a.dim();
            let mut y = vec![0.0; dim];
            a.initial_state(&mut y);
            for i in 0..n {
                y[i] = a.cell_charge(0.2 + 1.5 * i as f64 / n as f64);
                y[n + i] += 0.2;
            }
            let mut f = vec![0.0; dim];
            let mut out = Outputs::default();
            let before = trilayer_testkit::alloc::allocations();
            for _ in 0..3 {
                a.rhs(0.1, &y, &mut f);
                a.time_derivative(0.1, &y, &mut f);
                a.jacobian(0.1, &y);
                assert!(a.factorize(1e3));
                a.solve(&mut f);
                a.outputs(0.1, &y, &mut out);
                let _ = a.take_clamp_events();
            }
            assert_eq!(
                trilayer_testkit::alloc::allocations(),
                before,
                "n = {n}, massless = {massless}"
            );
        }
    }
}
