//! Small ODEs for the integrator's tests.

use trilayer_fmu::solver::{DenseSystem, OdeSystem, Tolerances};

/// Van der Pol with μ = 1000 (ε = 1e-3), y = (x, ẋ): a stiff limit cycle, the classic test
/// of step-size control. The analytic Jacobian:
///
/// ```text
/// [ 0                     1            ]
/// [ (−2xẋ − 1)/ε     (1 − x²)/ε        ]
/// ```
pub fn van_der_pol() -> impl OdeSystem {
    const EPS: f64 = 1e-3;
    DenseSystem::new(
        2,
        |_t, y: &[f64], f: &mut [f64]| {
            f[0] = y[1];
            f[1] = ((1.0 - y[0] * y[0]) * y[1] - y[0]) / EPS;
        },
        |_t, y: &[f64], j| {
            j[(0, 1)] = 1.0;
            j[(1, 0)] = (-2.0 * y[0] * y[1] - 1.0) / EPS;
            j[(1, 1)] = (1.0 - y[0] * y[0]) / EPS;
        },
    )
}

/// The harmonic oscillator y'' = −y as y = (y, y'): y = sin t, y' = cos t from (0, 1).
pub fn oscillator() -> impl OdeSystem {
    DenseSystem::new(
        2,
        |_t, y: &[f64], f: &mut [f64]| {
            f[0] = y[1];
            f[1] = -y[0];
        },
        |_t, _y: &[f64], j| {
            j[(0, 1)] = 1.0;
            j[(1, 0)] = -1.0;
        },
    )
}

/// Prothero–Robinson: y' = λ(y − sin t) + cos t, exact solution y = sin t, stiff for
/// λ ≪ −1. Non-autonomous, so it also checks a method's ∂f/∂t terms.
pub fn prothero_robinson(lambda: f64) -> impl OdeSystem {
    DenseSystem::with_time_derivative(
        1,
        move |t: f64, y: &[f64], f: &mut [f64]| f[0] = lambda * (y[0] - t.sin()) + t.cos(),
        move |_t, _y: &[f64], j| j[(0, 0)] = lambda,
        move |t: f64, _y: &[f64], d: &mut [f64]| d[0] = -lambda * t.cos() - t.sin(),
    )
}

/// Tolerances `rtol` and the same `atol` for each of `dim` components.
pub fn tolerances(rtol: f64, atol: f64, dim: usize) -> Tolerances {
    Tolerances {
        rtol,
        atol: vec![atol; dim],
    }
}
