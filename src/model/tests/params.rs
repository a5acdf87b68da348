//! Bad parameters are rejected at construction with an error naming the parameter
//! (docs/model.md §2, §5), and clamp events are reported once and cleared.

#![allow(clippy::needless_range_loop)] // index loops mirror the equations

use crate::model::{Actuator, ClampEvents, Input, Params, N_MAX};
use crate::solver::OdeSystem;

fn rejects(p: Params, name: &str) -> String {
    match Actuator::new(p) {
        Ok(_) => panic!("parameters accepted, expected an error naming {name}"),
        Err(e) => {
            assert_eq!(e.parameter, name, "{e}");
            let text = e.to_string();
            assert!(text.contains(name), "{text}");
            text
        }
    }
}

#[test]
fn defaults_and_the_full_range_of_n_are_accepted() {
    for n in [1, 2, 3, 50, N_MAX] {
        assert!(Actuator::new(Params {
            n,
            ..Params::default()
        })
        .is_ok());
    }
    assert!(Actuator::new(Params {
        massless: true,
        ..Params::default()
    })
    .is_ok());
    assert!(Actuator::new(Params {
        zeta: 0.0,
        ..Params::default()
    })
    .is_ok());
}

#[test]
fn bad_geometry_and_constants_are_rejected() {
    let d = Params::default;
    rejects(Params { l: -5e-3, ..d() }, "L");
    rejects(Params { l: f64::NAN, ..d() }, "L");
    rejects(Params { l: 0.0, ..d() }, "L");
    rejects(
        Params {
            b: f64::INFINITY,
            ..d()
        },
        "b",
    );
    rejects(Params { h_p: -1.0, ..d() }, "h_P");
    rejects(
        Params {
            h_s: f64::NAN,
            ..d()
        },
        "h_S",
    );
    rejects(Params { rho: 0.0, ..d() }, "rho");
    rejects(Params { e_s: -3.0, ..d() }, "E_S");
    rejects(
        Params {
            sigma_s: f64::NAN,
            ..d()
        },
        "sigma_S",
    );
    rejects(
        Params {
            alpha: f64::NAN,
            ..d()
        },
        "alpha",
    );
    rejects(
        Params {
            alpha: -1e-10,
            ..d()
        },
        "alpha",
    );
    rejects(Params { n: 0, ..d() }, "n");
    rejects(
        Params {
            n: N_MAX + 1,
            ..d()
        },
        "n",
    );
    rejects(Params { zeta: -0.1, ..d() }, "zeta");
    rejects(
        Params {
            zeta: f64::NAN,
            ..d()
        },
        "zeta",
    );
    rejects(
        Params {
            kappa0: f64::NAN,
            ..d()
        },
        "kappa0",
    );
    rejects(Params { rtol: 0.0, ..d() }, "rtol");
    rejects(Params { rtol: 0.5, ..d() }, "rtol");
    rejects(
        Params {
            u_fit_min: 2.0,
            ..d()
        },
        "u_fit_max",
    );
    rejects(
        Params {
            window_fit_min: 0.0,
            ..d()
        },
        "window_fit_min",
    );
    rejects(
        Params {
            window_fit_max: 0.4,
            ..d()
        },
        "window_fit_max",
    );
    rejects(
        Params {
            window_fit_max: f64::NAN,
            ..d()
        },
        "window_fit_max",
    );
}

#[test]
fn massless_without_damping_is_rejected_naming_both() {
    let text = rejects(
        Params {
            massless: true,
            zeta: 0.0,
            ..Params::default()
        },
        "zeta",
    );
    assert!(text.contains("massless"), "{text}");
}

#[test]
fn laws_not_positive_in_their_range_are_rejected() {
    let d = Params::default;
    rejects(
        Params {
            c_sigma_top: [-1.0, 0.0, 0.0, 0.0],
            ..d()
        },
        "c_sigma_top",
    );
    // Shift σ_top down so its minimum over [−1.5, 1.5] V (found here by sampling
    // 10⁶ points) is −0.01 S/m: rejected; +0.01 S/m: accepted. The minimum of the
    // default law is interior (a local minimum of the cubic), not at an end.
    let c = d().c_sigma_top;
    let p = |u: f64| c[0] + c[1] * u + c[2] * u * u + c[3] * u * u * u;
    let sampled_min = (0..=1_000_000)
        .map(|k| p(-1.5 + 3.0 * k as f64 / 1e6))
        .fold(f64::INFINITY, f64::min);
    for (shift, ok) in [(0.01, false), (-0.01, true)] {
        let mut cs = c;
        cs[0] -= sampled_min + shift;
        let r = Actuator::new(Params {
            c_sigma_top: cs,
            ..d()
        });
        assert_eq!(r.is_ok(), ok, "shift {shift}: {r:?}");
        if let Err(e) = r {
            assert_eq!(e.parameter, "c_sigma_top");
        }
    }
    rejects(
        Params {
            c_sigma_bot: [10.0, 0.0, -10.0, 0.0],
            ..d()
        },
        "c_sigma_bot",
    );
    rejects(
        Params {
            c_e_p: [1e6, -1e6, 0.0, 0.0],
            ..d()
        },
        "c_E_P",
    );
    rejects(
        Params {
            c_e_p: [f64::NAN, 0.0, 0.0, 0.0],
            ..d()
        },
        "c_E_P",
    );
    // A C_V that touches zero inside the window: (a − 2)²·1e7.
    rejects(
        Params {
            c_c_v: [4e7, -4e7, 1e7, 0.0, 0.0, 0.0, 0.0],
            ..d()
        },
        "c_C_V",
    );
    // Positive just outside the window but zero inside at one point.
    rejects(
        Params {
            c_c_v: [1e7 * 1.21, -1e7 * 2.2, 1e7, 0.0, 0.0, 0.0, 0.0],
            ..d()
        },
        "c_C_V",
    );
}

#[test]
fn a_non_increasing_charge_law_is_rejected() {
    // C_V(a) = 1e8/a² · … falls so fast that Q ∝ a·C_V(a) decreases: C_V = 1e8(3.5 − a),
    // positive on [0.5, 3.3], d(a·C_V)/da = 1e8(3.5 − 2a) < 0 for a > 1.75.
    let text = rejects(
        Params {
            c_c_v: [3.5e8, -1e8, 0.0, 0.0, 0.0, 0.0, 0.0],
            ..Params::default()
        },
        "c_C_V",
    );
    assert!(text.contains("increasing"), "{text}");
}

#[test]
fn clamp_events_are_reported_once_then_cleared() {
    let mut a = Actuator::new(Params::default()).unwrap();
    let mut y = vec![0.0; a.dim()];
    a.initial_state(&mut y);
    let mut f = vec![0.0; a.dim()];
    a.set_input(Input {
        u: 3.0,
        ..Input::default()
    });
    a.rhs(0.0, &y, &mut f);
    // Q = 0: u = 0 everywhere, no event even at U = 3 V (the law argument is u_i).
    assert_eq!(a.take_clamp_events(), ClampEvents::default());
    y[2] = a.line().charge(a.laws(), 1.6);
    a.rhs(0.0, &y, &mut f);
    let e = a.take_clamp_events();
    assert!(e.sigma_top && e.sigma_bot && e.e_p && !e.c_v, "{e:?}");
    assert_eq!(a.take_clamp_events(), ClampEvents::default());
    y[2] = a.line().charge(a.laws(), -1.7);
    a.rhs(0.0, &y, &mut f);
    assert!(a.take_clamp_events().c_v);
}
