//! Reported constants (docs/model.md §7): EI, natural frequencies, time constants, and the
//! chain's convergence to Euler–Bernoulli as 1/n².

#![allow(clippy::needless_range_loop)] // index loops mirror the equations

use crate::model::{Actuator, Params};

fn actuator(n: usize) -> Actuator {
    Actuator::new(Params {
        n,
        ..Params::default()
    })
    .expect("default parameters are valid")
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

#[test]
fn bending_stiffness_and_time_constants_match_model_md() {
    let a = actuator(5);
    let c = a.constants();
    assert!(rel(c.ei, 7.4295e-12) < 1e-4, "EI = {:e}", c.ei);
    assert!(rel(c.tau_d, 19.7e-3) < 3e-3, "tau_D = {}", c.tau_d);
    assert!(rel(c.tau_s, 18.6e-3) < 3e-3, "tau_S = {}", c.tau_s);
    assert!(rel(c.tau_l, 0.758) < 1e-3, "tau_L = {}", c.tau_l);
    // β = 2ζ/ω₁.
    let w1 = 2.0 * std::f64::consts::PI * c.f[0];
    assert!(rel(c.beta, 2.0 * 0.39 / w1) < 1e-14);
}

#[test]
fn natural_frequencies_of_the_chain() {
    for (n, f1) in [(3, 10.737), (5, 10.560), (20, 10.469)] {
        let f = actuator(n).constants().f;
        // docs/model.md quotes 5 significant digits: 1e-4 relative is what they resolve.
        assert!(rel(f[0], f1) < 1e-4, "n = {n}: f1 = {}", f[0]);
        assert!(f[0] < f[1] && f[1] < f[2]);
    }
    // Missing modes are reported as 0.
    let f = actuator(1).constants().f;
    assert!(f[0] > 0.0 && f[1] == 0.0 && f[2] == 0.0);
    let f = actuator(2).constants().f;
    assert!(f[1] > 0.0 && f[2] == 0.0);
}

#[test]
fn first_frequency_converges_to_euler_bernoulli_as_one_over_n_squared() {
    let p = Params::default();
    let h = 2.0 * p.h_p + p.h_s;
    let ei = actuator(5).constants().ei;
    let eb = 1.875_104_068_711_961_f64.powi(2) / (2.0 * std::f64::consts::PI)
        * (ei / (p.rho * p.b * h * p.l.powi(4))).sqrt();
    assert!(rel(eb, 10.463) < 1e-4, "Euler-Bernoulli f1 = {eb}");
    for n in [4, 8, 16, 32] {
        let e1 = actuator(n).constants().f[0] - eb;
        let e2 = actuator(2 * n).constants().f[0] - eb;
        let ratio = e1 / e2;
        assert!(e1 > 0.0 && e2 > 0.0);
        assert!((ratio - 4.0).abs() < 0.25, "n = {n}: error ratio {ratio}");
    }
}
