//! A second, deliberately plain implementation of docs/model.md, written from the equations
//! and sharing no code with src/model: the laws as power sums, the cell voltage by Newton
//! safeguarded with bisection, the Kirchhoff system and the equations of motion as dense
//! matrices solved by LU (nalgebra), the mass matrix and the velocity terms from the
//! Jacobians of the bar centres (d'Alembert / Kane form instead of the model's Lagrangian
//! in absolute angles), ω₁ from a Cholesky-reduced symmetric eigenproblem, and an explicit
//! Dormand–Prince 5(4) integrator (`dormand_prince.rs`) at tight tolerance. Slow, and meant
//! to be: it is what the tests compare the FMU's trajectories with.

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use trilayer_fmu::model::Params;

use crate::dormand_prince::dormand_prince;

/// Σ c_k a^k with explicit powers.
fn power_sum(c: &[f64], a: f64) -> f64 {
    c.iter()
        .enumerate()
        .map(|(k, ck)| ck * a.powi(k as i32))
        .sum()
}

/// d/da of [`power_sum`].
fn power_sum_slope(c: &[f64], a: f64) -> f64 {
    c.iter()
        .enumerate()
        .skip(1)
        .map(|(k, ck)| k as f64 * ck * a.powi(k as i32 - 1))
        .sum()
}

/// The four laws of docs/model.md §2 at cell voltage `u`, each argument clamped to its
/// fitted range.
#[derive(Clone, Copy, Debug)]
pub struct LawValues {
    pub sigma_top: f64,
    pub sigma_bot: f64,
    pub c_v: f64,
    pub e_p: f64,
}

pub fn laws(p: &Params, u: f64) -> LawValues {
    let a = u.clamp(p.u_fit_min, p.u_fit_max);
    let b = (-u).clamp(p.u_fit_min, p.u_fit_max);
    let w = (2.0 * u.abs()).clamp(p.window_fit_min, p.window_fit_max);
    LawValues {
        sigma_top: power_sum(&p.c_sigma_top, a),
        sigma_bot: power_sum(&p.c_sigma_bot, b),
        c_v: power_sum(&p.c_c_v, w),
        e_p: power_sum(&p.c_e_p, a),
    }
}

/// Segment length L/n.
pub fn segment(p: &Params) -> f64 {
    p.l / p.n as f64
}

/// Cell capacitance C_i(u) = C_V(u)·b·h_P·(L/n)/2 (§3).
pub fn cell_capacitance(p: &Params, u: f64) -> f64 {
    laws(p, u).c_v * p.b * p.h_p * segment(p) / 2.0
}

/// The charge Q = C_i(u)·u of a cell at voltage `u` (the secant law, §3).
pub fn cell_charge(p: &Params, u: f64) -> f64 {
    cell_capacitance(p, u) * u
}

/// dQ/du, with the clamped law's slope zero outside its range.
fn cell_charge_slope(p: &Params, u: f64) -> f64 {
    let w = 2.0 * u.abs();
    let cap = p.b * p.h_p * segment(p) / 2.0;
    let c = power_sum(&p.c_c_v, w.clamp(p.window_fit_min, p.window_fit_max));
    let dc = if w > p.window_fit_min && w < p.window_fit_max {
        2.0 * u.signum() * power_sum_slope(&p.c_c_v, w)
    } else {
        0.0
    };
    cap * (c + u * dc)
}

/// u with Q = C(u)·u: Newton, kept inside a bracket that bisection shrinks.
pub fn cell_voltage(p: &Params, q: f64) -> f64 {
    if q == 0.0 {
        return 0.0;
    }
    let (mut lo, mut hi) = (-1.0, 1.0);
    while cell_charge(p, lo) > q {
        lo *= 2.0;
    }
    while cell_charge(p, hi) < q {
        hi *= 2.0;
    }
    let mut u = 0.5 * (lo + hi);
    for _ in 0..200 {
        let r = cell_charge(p, u) - q;
        if r == 0.0 {
            return u;
        }
        if r > 0.0 {
            hi = u;
        } else {
            lo = u;
        }
        let newton = u - r / cell_charge_slope(p, u);
        let next = if newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if (next - u).abs() <= 1e-16 * u.abs() || hi - lo <= 4.0 * f64::EPSILON * u.abs() {
            return next;
        }
        u = next;
    }
    u
}

/// dE_P/du, zero where the law is held.
fn young_modulus_slope(p: &Params, u: f64) -> f64 {
    if u > p.u_fit_min && u < p.u_fit_max {
        power_sum_slope(&p.c_e_p, u)
    } else {
        0.0
    }
}

/// EI(u) of the composite trilayer (§5).
pub fn bending_stiffness(p: &Params, u: f64) -> f64 {
    let e_p = laws(p, u).e_p;
    (2.0 * p.b / 3.0)
        * e_p
        * (p.h_s / 2.0).powi(3)
        * ((1.0 + 2.0 * p.h_p / p.h_s).powi(3) - 1.0 + p.e_s / e_p)
}

/// Joint stiffness k_i = EI(u_i)/(L/n).
pub fn joint_stiffness(p: &Params, u: f64) -> f64 {
    bending_stiffness(p, u) / segment(p)
}

/// Actuation moment M_i = α·E_P(u)·(h_S + h_P)·Q/(2·L/n) (§4) of a cell at voltage `u`.
pub fn actuation_moment(p: &Params, u: f64) -> f64 {
    p.alpha * laws(p, u).e_p * (p.h_s + p.h_p) * cell_charge(p, u) / (2.0 * segment(p))
}

/// Joint angle at rest under a constant voltage `u` (every cell at u): θ⁰ + M/k.
pub fn static_joint_angle(p: &Params, u: f64) -> f64 {
    p.kappa0 * segment(p) + actuation_moment(p, u) / joint_stiffness(p, u)
}

/// Lengths of RFE_1 … RFE_n (RFE_0, clamped, is L/(2n)).
fn bar_lengths(p: &Params) -> Vec<f64> {
    let seg = segment(p);
    (1..=p.n)
        .map(|i| if i == p.n { seg / 2.0 } else { seg })
        .collect()
}

/// The chain's geometry at joint angles θ: joints p_i, bar centres, absolute angles and
/// the tip.
struct Pose {
    joints: Vec<[f64; 2]>,
    centres: Vec<[f64; 2]>,
    phi: Vec<f64>,
    tip: [f64; 2],
}

fn pose(p: &Params, theta: &[f64]) -> Pose {
    let lens = bar_lengths(p);
    let mut at = [segment(p) / 2.0, 0.0];
    let mut phi = 0.0;
    let mut pose = Pose {
        joints: Vec::new(),
        centres: Vec::new(),
        phi: Vec::new(),
        tip: [0.0; 2],
    };
    for (th, l) in theta.iter().zip(&lens) {
        phi += th;
        let e = [phi.cos(), phi.sin()];
        pose.joints.push(at);
        pose.centres
            .push([at[0] + 0.5 * l * e[0], at[1] + 0.5 * l * e[1]]);
        pose.phi.push(phi);
        at = [at[0] + l * e[0], at[1] + l * e[1]];
    }
    pose.tip = at;
    pose
}

/// ∂x/∂θ_k = ẑ × (x − p_k) for k ≤ `last`, zero beyond: the columns of a point's Jacobian.
fn point_jacobian(pose: &Pose, x: [f64; 2], last: usize, n: usize) -> DMatrix<f64> {
    let mut j = DMatrix::zeros(2, n);
    for k in 0..=last {
        let r = [x[0] - pose.joints[k][0], x[1] - pose.joints[k][1]];
        j[(0, k)] = -r[1];
        j[(1, k)] = r[0];
    }
    j
}

/// Mass matrix M̂(θ) = Σ m_i J_cᵀJ_c + I_i J_φᵀJ_φ, and the velocity terms
/// e = Σ m_i J_cᵀ ä_c with ä_c the centre's acceleration at θ̈ = 0.
fn mass_matrix_and_velocity_terms(
    p: &Params,
    theta: &[f64],
    omega: &[f64],
) -> (DMatrix<f64>, DVector<f64>) {
    let n = p.n;
    let h = 2.0 * p.h_p + p.h_s;
    let lens = bar_lengths(p);
    let ps = pose(p, theta);
    let mut phi_dot = vec![0.0; n];
    let mut acc = 0.0;
    for i in 0..n {
        acc += omega[i];
        phi_dot[i] = acc;
    }
    let mut m = DMatrix::zeros(n, n);
    let mut e = DVector::zeros(n);
    let mut centripetal = [0.0, 0.0]; // −Σ_{j<i} L_j φ̇_j² e_j
    for i in 0..n {
        let mass = p.rho * p.b * h * lens[i];
        let inertia = mass * (lens[i] * lens[i] + h * h) / 12.0;
        let jc = point_jacobian(&ps, ps.centres[i], i, n);
        m += mass * jc.transpose() * &jc;
        for a in 0..=i {
            for b in 0..=i {
                m[(a, b)] += inertia;
            }
        }
        let ei = [ps.phi[i].cos(), ps.phi[i].sin()];
        let w2 = phi_dot[i] * phi_dot[i];
        let a_c = DVector::from_vec(vec![
            centripetal[0] - 0.5 * lens[i] * w2 * ei[0],
            centripetal[1] - 0.5 * lens[i] * w2 * ei[1],
        ]);
        e += mass * jc.transpose() * a_c;
        centripetal[0] -= lens[i] * w2 * ei[0];
        centripetal[1] -= lens[i] * w2 * ei[1];
    }
    (m, e)
}

/// ω₁ of the undamped chain linearized at θ = 0, u = 0: with M̂ = LLᵀ the eigenvalues of
/// L⁻¹ K L⁻ᵀ are ω².
pub fn natural_frequencies(p: &Params) -> Vec<f64> {
    let n = p.n;
    let (m, _) = mass_matrix_and_velocity_terms(p, &vec![0.0; n], &vec![0.0; n]);
    let l = m.cholesky().expect("M̂ positive definite").l();
    let l_inv = l.clone().try_inverse().expect("regular");
    let k = DMatrix::from_diagonal_element(n, n, joint_stiffness(p, 0.0));
    let a = &l_inv * k * l_inv.transpose();
    let mut w: Vec<f64> = SymmetricEigen::new(0.5 * (&a + a.transpose()))
        .eigenvalues
        .iter()
        .map(|x| x.sqrt())
        .collect();
    w.sort_by(f64::total_cmp);
    w
}

/// Tip position of the chain at joint angles θ.
pub fn tip(p: &Params, theta: &[f64]) -> [f64; 2] {
    pose(p, theta).tip
}

/// Joint angles at rest under a tip force `f` fixed in space and no charge: Newton on
/// k (θ − θ⁰) = J_tip(θ)ᵀ f, the load raised in 20 steps from zero, Jacobian by central
/// differences.
pub fn static_angles_under_tip_force(p: &Params, f: [f64; 2]) -> Vec<f64> {
    let n = p.n;
    let k = joint_stiffness(p, 0.0);
    let theta0 = p.kappa0 * segment(p);
    let residual = |theta: &[f64], load: f64| -> DVector<f64> {
        let ps = pose(p, theta);
        let j = point_jacobian(&ps, ps.tip, n - 1, n);
        let g = j.transpose() * DVector::from_vec(vec![load * f[0], load * f[1]]);
        DVector::from_fn(n, |i, _| k * (theta[i] - theta0) - g[i])
    };
    let mut theta = vec![theta0; n];
    for step in 1..=20 {
        let load = step as f64 / 20.0;
        for _ in 0..50 {
            let r = residual(&theta, load);
            let mut jac = DMatrix::zeros(n, n);
            for c in 0..n {
                let d = 1e-7;
                let (mut a, mut b) = (theta.clone(), theta.clone());
                a[c] += d;
                b[c] -= d;
                jac.set_column(c, &((residual(&a, load) - residual(&b, load)) / (2.0 * d)));
            }
            let dx = jac.lu().solve(&r).expect("regular");
            for (t, d) in theta.iter_mut().zip(dx.iter()) {
                *t -= d;
            }
            if dx.amax() < 1e-15 {
                break;
            }
        }
    }
    theta
}

/// The quantities the tests compare: outputs of docs/model.md §6.
#[derive(Clone, Copy, Debug, Default)]
pub struct Sample {
    pub i: f64,
    pub q: f64,
    pub theta_tip: f64,
    pub x_tip: f64,
    pub y_tip: f64,
    pub w_in: f64,
    pub w_joule: f64,
    pub e_el: f64,
    pub w_act: f64,
    pub w_damp: f64,
    pub w_ext: f64,
    pub w_mod: f64,
    pub e_kin: f64,
    pub e_pot: f64,
    pub v: [f64; 11],
    pub shape_x: [f64; 11],
    pub shape_y: [f64; 11],
}

/// The model as y' = f(t, y): y = (Q, θ, θ̇ unless massless, W_in, W_joule, E_el, W_act,
/// W_damp, W_ext, W_mod), inputs held.
pub struct Model {
    pub p: Params,
    beta: f64,
    pub u_in: f64,
    pub f_tip: [f64; 2],
}

/// What one evaluation computes besides the derivative.
struct Eval {
    i: f64,
    /// Node voltages v_1 … v_n.
    v: Vec<f64>,
    dy: Vec<f64>,
}

/// Number of energy quadratures at the end of the state.
const QUADRATURES: usize = 7;

impl Model {
    pub fn new(p: Params) -> Model {
        let beta = 2.0 * p.zeta / natural_frequencies(&p)[0];
        Model {
            p,
            beta,
            u_in: 0.0,
            f_tip: [0.0; 2],
        }
    }

    pub fn dim(&self) -> usize {
        let n = self.p.n;
        if self.p.massless {
            2 * n + QUADRATURES
        } else {
            3 * n + QUADRATURES
        }
    }

    /// At rest: Q = 0, θ = θ⁰, θ̇ = 0, energies 0.
    pub fn initial_state(&self) -> Vec<f64> {
        let n = self.p.n;
        let mut y = vec![0.0; self.dim()];
        y[n..2 * n].fill(self.p.kappa0 * segment(&self.p));
        y
    }

    fn eval(&self, y: &[f64]) -> Eval {
        let p = &self.p;
        let n = p.n;
        let seg = segment(p);
        let (q, theta) = (&y[..n], &y[n..2 * n]);
        let u: Vec<f64> = q.iter().map(|&qi| cell_voltage(p, qi)).collect();
        // Kirchhoff at nodes 1..n with conductances G_i = 1/R_rail,i, g = 1/R_S.
        let g_s = p.sigma_s * p.b * seg / p.h_s;
        let g: Vec<f64> = (0..n)
            .map(|i| {
                let d = if i == 0 { seg / 2.0 } else { seg };
                let lv = laws(p, u[i]);
                1.0 / (d / (p.h_p * p.b) * (1.0 / lv.sigma_top + 1.0 / lv.sigma_bot))
            })
            .collect();
        let mut a = DMatrix::zeros(n, n);
        let mut rhs = DVector::zeros(n);
        for i in 0..n {
            a[(i, i)] += g[i] + g_s;
            rhs[i] += g_s * u[i];
            if i == 0 {
                rhs[0] += g[0] * self.u_in;
            } else {
                a[(i, i - 1)] -= g[i];
            }
            if i + 1 < n {
                a[(i, i)] += g[i + 1];
                a[(i, i + 1)] -= g[i + 1];
            }
        }
        let v = a.lu().solve(&rhs).expect("Kirchhoff system regular");
        let cell: Vec<f64> = (0..n).map(|i| g_s * (v[i] - u[i])).collect();
        let terminal = g[0] * (self.u_in - v[0]);
        let mut joule: f64 = cell.iter().map(|c| c * c / g_s).sum();
        for i in 0..n {
            let before = if i == 0 { self.u_in } else { v[i - 1] };
            let rail = g[i] * (before - v[i]);
            joule += rail * rail / g[i];
        }

        let k: Vec<f64> = u.iter().map(|&ui| joint_stiffness(p, ui)).collect();
        let moment: Vec<f64> = u.iter().map(|&ui| actuation_moment(p, ui)).collect();
        let theta0 = p.kappa0 * seg;
        let ps = pose(p, theta);
        let j_tip = point_jacobian(&ps, ps.tip, n - 1, n);
        let f_tip = j_tip.transpose() * DVector::from_vec(self.f_tip.to_vec());
        let mut dy = vec![0.0; self.dim()];
        dy[..n].copy_from_slice(&cell);
        let omega: Vec<f64> = if p.massless {
            (0..n)
                .map(|i| (moment[i] + f_tip[i] - k[i] * (theta[i] - theta0)) / (self.beta * k[i]))
                .collect()
        } else {
            let omega = &y[2 * n..3 * n];
            let (m, e) = mass_matrix_and_velocity_terms(p, theta, omega);
            let force = DVector::from_fn(n, |i, _| {
                moment[i] + f_tip[i]
                    - self.beta * k[i] * omega[i]
                    - k[i] * (theta[i] - theta0)
                    - e[i]
            });
            let acc = m.lu().solve(&force).expect("M̂ regular");
            dy[2 * n..3 * n].copy_from_slice(acc.as_slice());
            omega.to_vec()
        };
        dy[n..2 * n].copy_from_slice(&omega);
        let w = self.dim() - QUADRATURES;
        let tip_velocity = &j_tip * DVector::from_vec(omega.clone());
        dy[w] = self.u_in * terminal;
        dy[w + 1] = joule;
        dy[w + 2] = (0..n).map(|i| u[i] * cell[i]).sum();
        dy[w + 3] = (0..n).map(|i| moment[i] * omega[i]).sum();
        dy[w + 4] = (0..n).map(|i| self.beta * k[i] * omega[i] * omega[i]).sum();
        dy[w + 5] = self.f_tip[0] * tip_velocity[0] + self.f_tip[1] * tip_velocity[1];
        // W_mod: ½ Σ k̇_i (θ_i − θ⁰)², k̇_i = (dk/dE_P)(dE_P/du)(du/dQ) i_i.
        let dk_de =
            (2.0 * p.b / 3.0) * (p.h_s / 2.0).powi(3) * ((1.0 + 2.0 * p.h_p / p.h_s).powi(3) - 1.0)
                / seg;
        dy[w + 6] = (0..n)
            .map(|i| {
                let k_dot =
                    dk_de * young_modulus_slope(p, u[i]) * cell[i] / cell_charge_slope(p, u[i]);
                0.5 * k_dot * (theta[i] - theta0).powi(2)
            })
            .sum();
        Eval {
            i: terminal,
            v: v.as_slice().to_vec(),
            dy,
        }
    }

    /// The outputs at state `y`.
    pub fn sample(&self, y: &[f64]) -> Sample {
        let p = &self.p;
        let n = p.n;
        let seg = segment(p);
        let theta = &y[n..2 * n];
        let ps = pose(p, theta);
        let w = self.dim() - QUADRATURES;
        let ev = self.eval(y);
        let u: Vec<f64> = y[..n].iter().map(|&q| cell_voltage(p, q)).collect();
        let theta0 = p.kappa0 * seg;
        let e_pot = (0..n)
            .map(|i| 0.5 * joint_stiffness(p, u[i]) * (theta[i] - theta0).powi(2))
            .sum();
        let e_kin = if p.massless {
            0.0
        } else {
            let omega = DVector::from_column_slice(&y[2 * n..3 * n]);
            let (m, _) = mass_matrix_and_velocity_terms(p, theta, omega.as_slice());
            0.5 * omega.dot(&(m * &omega))
        };
        // v(x): linear through (0, U), (x_i, v_i), held beyond x_n.
        let mut v = [0.0; 11];
        let mut shape_x = [0.0; 11];
        let mut shape_y = [0.0; 11];
        let lens = bar_lengths(p);
        for k in 0..11 {
            let x = k as f64 * p.l / 10.0;
            let mut at = (0.0, self.u_in);
            v[k] = ev.v[n - 1];
            for i in 0..n {
                let xi = (i as f64 + 0.5) * seg;
                if x <= xi {
                    v[k] = at.1 + (x - at.0) / (xi - at.0) * (ev.v[i] - at.1);
                    break;
                }
                at = (xi, ev.v[i]);
            }
            // The centreline point at arc length s = x: on RFE_0 (along +x) or on bar i.
            let (mut s0, mut pt) = (seg / 2.0, [x, 0.0]);
            for (i, len) in lens.iter().enumerate() {
                if x > s0 {
                    let d = (x - s0).min(*len);
                    let e = [ps.phi[i].cos(), ps.phi[i].sin()];
                    pt = [ps.joints[i][0] + d * e[0], ps.joints[i][1] + d * e[1]];
                }
                s0 += len;
            }
            shape_x[k] = pt[0];
            shape_y[k] = pt[1];
        }
        Sample {
            i: ev.i,
            q: y[..n].iter().sum(),
            theta_tip: ps.phi[n - 1],
            x_tip: ps.tip[0],
            y_tip: ps.tip[1],
            w_in: y[w],
            w_joule: y[w + 1],
            e_el: y[w + 2],
            w_act: y[w + 3],
            w_damp: y[w + 4],
            w_ext: y[w + 5],
            w_mod: y[w + 6],
            e_kin,
            e_pot,
            v,
            shape_x,
            shape_y,
        }
    }

    /// Per-component absolute error scales: charges, angles, rates, energies.
    fn scales(&self) -> Vec<f64> {
        let n = self.p.n;
        let q = cell_charge(&self.p, 1.0);
        let mut s = vec![q; n];
        s.extend(vec![1.0; n]);
        if !self.p.massless {
            s.extend(vec![100.0; n]);
        }
        // W_mod is some 1e-12 J: its own, smaller scale.
        s.extend([1e-4, 1e-4, 1e-4, 1e-9, 1e-9, 1e-9, 1e-14]);
        s
    }

    /// Integrates `y` from `t0` to `t1` (inputs held) by Dormand–Prince 5(4), error per
    /// component against `tol` × (scale + |y|).
    pub fn advance(&self, y: &mut [f64], t0: f64, t1: f64, tol: f64) {
        dormand_prince(|y| self.eval(y).dy, y, t0, t1, tol, &self.scales());
    }
}
