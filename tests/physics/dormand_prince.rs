//! The explicit Dormand–Prince 5(4) method with step-size control, for the independent
//! model (`independent.rs`): the textbook tableau, no dense output, steps ending exactly
//! at `t1`.

/// Integrates the autonomous y' = f(y) from `t0` to `t1`; the error of each component is
/// measured against `tol` × (`scale` + |y|).
pub fn dormand_prince(
    f: impl Fn(&[f64]) -> Vec<f64>,
    y: &mut [f64],
    t0: f64,
    t1: f64,
    tol: f64,
    scale: &[f64],
) {
    // Autonomous between input changes: the nodes c_s are not needed.
    const A: [[f64; 6]; 7] = [
        [0.0; 6],
        [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
        [
            19372.0 / 6561.0,
            -25360.0 / 2187.0,
            64448.0 / 6561.0,
            -212.0 / 729.0,
            0.0,
            0.0,
        ],
        [
            9017.0 / 3168.0,
            -355.0 / 33.0,
            46732.0 / 5247.0,
            49.0 / 176.0,
            -5103.0 / 18656.0,
            0.0,
        ],
        [
            35.0 / 384.0,
            0.0,
            500.0 / 1113.0,
            125.0 / 192.0,
            -2187.0 / 6784.0,
            11.0 / 84.0,
        ],
    ];
    const E: [f64; 7] = [
        71.0 / 57600.0,
        0.0,
        -71.0 / 16695.0,
        71.0 / 1920.0,
        -17253.0 / 339200.0,
        22.0 / 525.0,
        -1.0 / 40.0,
    ];
    let dim = y.len();
    let mut t = t0;
    let mut h = (t1 - t0).min(1e-5);
    let mut k = vec![vec![0.0; dim]; 7];
    k[0] = f(y);
    let mut stage = vec![0.0; dim];
    while t < t1 {
        let last = t + h >= t1;
        if last {
            h = t1 - t;
        }
        for s in 1..7 {
            for c in 0..dim {
                stage[c] = y[c] + h * (0..s).map(|j| A[s][j] * k[j][c]).sum::<f64>();
            }
            k[s] = f(&stage);
        }
        // stage now holds the 5th-order solution (row 7 = weights, FSAL).
        let mut err = 0.0f64;
        for c in 0..dim {
            let e = h * (0..7).map(|j| E[j] * k[j][c]).sum::<f64>();
            let sc = tol * (scale[c] + y[c].abs().max(stage[c].abs()));
            err = err.max((e / sc).abs());
        }
        if err <= 1.0 {
            t = if last { t1 } else { t + h };
            y.copy_from_slice(&stage);
            k[0] = k[6].clone();
        }
        let factor = if err == 0.0 {
            5.0
        } else {
            (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
        };
        h *= factor;
    }
}
