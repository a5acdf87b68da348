//! Coefficients of the 6-stage, stiffly accurate Rosenbrock methods the integrator runs, in
//! the W-transformed form of Hairer & Wanner's RODAS (the stage unknowns u_i = Σ_j γ_ij k_j):
//!
//! ```text
//!   (I/(γh) − J) u_i = f(t + α_i h, y + Σ_{j<i} a_ij u_j) + Σ_{j<i} (c_ij / h) u_j + h d_i ∂f/∂t
//!   y_new = y + Σ_j a_6j u_j + u_6,  error estimate u_6,
//!   dense output  y(t0 + θh) = (1 − θ) y0 + θ (y_new + (1 − θ)(Σ h1_j u_j + θ Σ h2_j u_j))
//! ```
//!
//! Stage 5 sits at α = 1 and stage 6 evaluates at the embedded solution y + Σ a_5j u_j + u_5
//! (a_6j = a_5j, a_65 = 1), as in RODAS; d_5 = d_6 = 0. `tests` checks the classical order
//! conditions of both methods from these numbers.

/// A method of the shape above.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tableau {
    /// Name for messages and tables.
    pub name: &'static str,
    /// The diagonal γ of the stage matrices.
    pub gamma: f64,
    /// α_2, α_3, α_4 (α_1 = 0, α_5 = α_6 = 1).
    pub alpha: [f64; 3],
    /// d_1..d_4 = γ_i = Σ_j γ_ij.
    pub d: [f64; 4],
    /// a_21; a_31, a_32; a_41..a_43; a_51..a_54 (row by row).
    pub a: [f64; 10],
    /// c_21; c_31, c_32; …; c_61..c_65 (row by row).
    pub c: [f64; 15],
    /// Dense output weights h1_j, h2_j, j = 1..5 (h_6 = 0 for both methods here).
    pub dense: [[f64; 5]; 2],
}

/// Hairer & Wanner's RODAS (rodas.f, ROCOE, METH = 1): order 4(3), L-stable.
pub const RODAS4: Tableau = Tableau {
    name: "Rodas4",
    gamma: 0.25,
    alpha: [0.386, 0.21, 0.63],
    d: [0.25, -0.1043, 0.1035, -0.362_000_000_000_002_3e-1],
    a: [
        0.1544e1,
        0.946_678_528_081_582_6,
        0.255_701_169_898_328_4,
        0.331_482_518_706_852_1e1,
        0.289_612_401_597_220_1e1,
        0.998_641_913_997_781_7,
        0.122_122_450_922_664_1e1,
        0.601_913_448_128_862_9e1,
        0.125_370_833_293_208_7e2,
        -0.687_886_036_105_895,
    ],
    c: [
        -0.56688e1,
        -0.243_009_335_683_387_5e1,
        -0.206_359_915_709_191_5,
        -0.107_352_905_815_137_5,
        -0.959_456_225_102_335_5e1,
        -0.204_702_861_480_961_6e2,
        0.749_644_331_396_764_7e1,
        -0.102_468_043_146_435_2e2,
        -0.339_999_035_281_990_5e2,
        0.117_089_089_320_616e2,
        0.808_324_679_592_152_2e1,
        -0.798_113_298_806_489_3e1,
        -0.315_215_943_287_437_1e2,
        0.163_193_054_312_313_6e2,
        -0.605_881_823_883_405_4e1,
    ],
    dense: [
        [
            0.101_262_350_834_458_6e2,
            -0.748_799_587_761_016_7e1,
            -0.348_009_186_155_574_7e2,
            -0.799_277_170_756_882_3e1,
            0.102_513_772_329_566_2e1,
        ],
        [
            -0.676_280_339_280_125_3,
            0.608_771_465_168_001_5e1,
            0.164_308_432_089_247_8e2,
            0.247_672_251_141_838_6e2,
            -0.659_438_912_571_687_2e1,
        ],
    ],
};

/// Steinebach's Rodas4P2 (2020, "Improvement of Rosenbrock-Wanner method RODASP"): the
/// same shape, order 4(3), with conditions that keep the order on Prothero–Robinson-type
/// stiff problems and a dense output that keeps it on stiff components.
pub const RODAS4P2: Tableau = Tableau {
    name: "Rodas4P2",
    gamma: 0.25,
    alpha: [0.75, 0.321_448_134_013_046, 0.519_745_732_277_726],
    d: [0.25, -0.5, -0.189_532_918_363_016, 0.085_612_108_792_769],
    a: [
        3.0,
        0.906_377_755_268_814,
        -0.189_707_390_391_685,
        3.758_617_027_739_064,
        1.161_741_776_019_525,
        -0.849_258_085_312_803,
        7.089_566_927_282_776,
        4.573_591_406_461_604,
        -8.423_496_976_860_259,
        -0.959_280_113_459_775,
    ],
    c: [
        -12.0,
        -6.354_581_592_719_008,
        0.338_972_550_544_623,
        -8.575_016_317_114_033,
        -7.606_483_992_117_508,
        12.224_997_650_124_82,
        -5.888_975_457_523_102,
        -8.157_396_617_841_82,
        24.805_546_872_612_922,
        12.790_401_512_796_98,
        -4.408_651_676_063_871,
        -6.692_003_137_674_639,
        24.625_568_527_593_117,
        16.627_521_966_636_085,
        -5.714_285_714_285_718,
    ],
    dense: [
        [
            -5.323_528_268_423_303,
            -10.042_123_754_867_493,
            17.175_254_928_256_965,
            -5.079_931_171_878_093,
            -0.016_185_991_706_112,
        ],
        [
            6.984_505_741_529_879,
            6.914_061_169_603_662,
            -0.849_178_943_070_653,
            18.104_410_789_349_338,
            -3.516_963_011_559_032,
        ],
    ],
};

/// The methods the integrator can run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Method {
    /// Hairer & Wanner's RODAS ([`RODAS4`]).
    #[default]
    Rodas4,
    /// Steinebach's Rodas4P2 ([`RODAS4P2`]).
    Rodas4P2,
}

impl Method {
    /// The method's coefficients.
    pub fn tableau(self) -> &'static Tableau {
        match self {
            Method::Rodas4 => &RODAS4,
            Method::Rodas4P2 => &RODAS4P2,
        }
    }
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)] // index loops mirror the matrix formulas
mod tests {
    use super::*;

    /// The classical form of a tableau: α (strictly lower), Γ (lower, γ on the diagonal),
    /// b and the embedded b̂, from a = αΓ⁻¹, c = diag(1/γ) − Γ⁻¹, m = bΓ⁻¹.
    struct Classical {
        alpha: [[f64; 6]; 6],
        big_gamma: [[f64; 6]; 6],
        b: [f64; 6],
        b_hat: [f64; 6],
    }

    fn lower(v: &[f64]) -> [[f64; 6]; 6] {
        let mut m = [[0.0; 6]; 6];
        let mut k = 0;
        for i in 1..6 {
            for j in 0..i {
                if k < v.len() {
                    m[i][j] = v[k];
                }
                k += 1;
            }
        }
        m
    }

    fn mul(x: &[[f64; 6]; 6], y: &[[f64; 6]; 6]) -> [[f64; 6]; 6] {
        let mut m = [[0.0; 6]; 6];
        for i in 0..6 {
            for j in 0..6 {
                m[i][j] = (0..6).map(|k| x[i][k] * y[k][j]).sum();
            }
        }
        m
    }

    fn vec_mul(v: &[f64; 6], m: &[[f64; 6]; 6]) -> [f64; 6] {
        let mut r = [0.0; 6];
        for j in 0..6 {
            r[j] = (0..6).map(|k| v[k] * m[k][j]).sum();
        }
        r
    }

    fn classical(t: &Tableau) -> Classical {
        let mut a = lower(&t.a);
        a[5] = a[4];
        a[5][4] = 1.0;
        let c = lower(&t.c);
        // G = Γ⁻¹ = I/γ − c (lower triangular): Γ by forward substitution, column by column.
        let mut g = [[0.0; 6]; 6];
        for i in 0..6 {
            for j in 0..6 {
                g[i][j] = if i == j { 1.0 / t.gamma } else { -c[i][j] };
            }
        }
        let mut big_gamma = [[0.0; 6]; 6];
        for j in 0..6 {
            for i in j..6 {
                let rhs = if i == j { 1.0 } else { 0.0 };
                let s: f64 = (j..i).map(|k| g[i][k] * big_gamma[k][j]).sum();
                big_gamma[i][j] = (rhs - s) / g[i][i];
            }
        }
        let alpha = mul(&a, &big_gamma);
        let mut m = a[5];
        m[5] = 1.0;
        let b = vec_mul(&m, &big_gamma);
        let b_hat = vec_mul(&a[5], &big_gamma);
        Classical {
            alpha,
            big_gamma,
            b,
            b_hat,
        }
    }

    /// Residuals of the Rosenbrock order conditions up to order `p` (Hairer & Wanner II,
    /// Table IV.7.1) for weights `b`; β = α + Γ strictly below the diagonal.
    fn order_residuals(k: &Classical, b: &[f64; 6], g: f64, p: usize) -> Vec<f64> {
        let mut beta = [[0.0; 6]; 6];
        for i in 0..6 {
            for j in 0..i {
                beta[i][j] = k.alpha[i][j] + k.big_gamma[i][j];
            }
        }
        let a: Vec<f64> = (0..6).map(|i| k.alpha[i].iter().sum()).collect();
        let bp: Vec<f64> = (0..6).map(|i| beta[i].iter().sum()).collect();
        let dot = |x: &[f64]| -> f64 { (0..6).map(|i| b[i] * x[i]).sum() };
        let apply = |m: &[[f64; 6]; 6], x: &[f64]| -> Vec<f64> {
            (0..6)
                .map(|i| (0..6).map(|j| m[i][j] * x[j]).sum())
                .collect()
        };
        let a2: Vec<f64> = a.iter().map(|x| x * x).collect();
        let mut r = vec![
            b.iter().sum::<f64>() - 1.0,
            dot(&bp) - (0.5 - g),
            dot(&a2) - 1.0 / 3.0,
            dot(&apply(&beta, &bp)) - (1.0 / 6.0 - g + g * g),
        ];
        if p >= 4 {
            let a3: Vec<f64> = a.iter().map(|x| x * x * x).collect();
            let abp: Vec<f64> = apply(&k.alpha, &bp);
            let a_abp: Vec<f64> = (0..6).map(|i| a[i] * abp[i]).collect();
            r.extend([
                dot(&a3) - 0.25,
                dot(&a_abp) - (1.0 / 8.0 - g / 3.0),
                dot(&apply(&beta, &a2)) - (1.0 / 12.0 - g / 3.0),
                dot(&apply(&beta, &apply(&beta, &bp)))
                    - (1.0 / 24.0 - g / 2.0 + 1.5 * g * g - g * g * g),
            ]);
        }
        r
    }

    #[test]
    fn both_tableaus_satisfy_the_order_conditions() {
        for t in [&RODAS4, &RODAS4P2] {
            let k = classical(t);
            for (i, r) in order_residuals(&k, &k.b, t.gamma, 4).iter().enumerate() {
                assert!(
                    r.abs() < 1e-12,
                    "{}: order condition {} residual {r:e}",
                    t.name,
                    i + 1
                );
            }
            for (i, r) in order_residuals(&k, &k.b_hat, t.gamma, 3).iter().enumerate() {
                assert!(
                    r.abs() < 1e-12,
                    "{}: embedded condition {} residual {r:e}",
                    t.name,
                    i + 1
                );
            }
            // The node sums: α_i = Σ_j α_ij and γ_i = Σ_j γ_ij are the stated α and d.
            let alpha_i: Vec<f64> = (0..6).map(|i| k.alpha[i].iter().sum()).collect();
            let gamma_i: Vec<f64> = (0..6).map(|i| k.big_gamma[i].iter().sum()).collect();
            let want_alpha = [0.0, t.alpha[0], t.alpha[1], t.alpha[2], 1.0, 1.0];
            let want_d = [t.d[0], t.d[1], t.d[2], t.d[3], 0.0, 0.0];
            for i in 0..6 {
                assert!(
                    (alpha_i[i] - want_alpha[i]).abs() < 1e-12,
                    "{} α_{}",
                    t.name,
                    i + 1
                );
                assert!(
                    (gamma_i[i] - want_d[i]).abs() < 1e-12,
                    "{} γ_{}",
                    t.name,
                    i + 1
                );
            }
            // Stiffly accurate: b is the last row of α + Γ.
            let mut m = k.alpha;
            for i in 0..6 {
                for j in 0..=i {
                    m[i][j] += k.big_gamma[i][j];
                }
            }
            for j in 0..6 {
                assert!(
                    (m[5][j] - k.b[j]).abs() < 1e-12,
                    "{} stiffly accurate",
                    t.name
                );
            }
        }
    }

    #[test]
    fn a_perturbed_coefficient_fails_the_order_conditions() {
        let mut t = RODAS4P2;
        t.a[3] += 1e-6;
        let k = classical(&t);
        let worst = order_residuals(&k, &k.b, t.gamma, 4)
            .iter()
            .fold(0.0f64, |m, r| m.max(r.abs()));
        assert!(worst > 1e-9, "{worst:e}");
    }
}
