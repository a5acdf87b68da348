//! The electrochemical subsystem (docs/model.md §3): an RC transmission line of n cells with
//! the secant charge law Q = C_cell(u)·u, solved exactly for the cell voltages, and the
//! tridiagonal Kirchhoff node solve for the rail voltages and all currents.

use super::laws::{ClampedPoly, LawValues, Laws};
use super::linalg::{tridiag_factor, tridiag_solve};
use super::params::Params;

/// Intervals of the table that seeds the secant-law inversion (deterministic, so a result
/// never depends on the history of calls: restored runs continue bit for bit).
const TABLE: usize = 256;

/// The transmission line with its per-evaluation workspace (allocated once in `new`).
#[derive(Clone, Debug)]
pub struct Line {
    pub n: usize,
    /// C_cell(u) = cap · C_V(u): cap = b·h_P·(L/n)/2 (two electrode capacitors in series).
    pub cap: f64,
    /// SPE conductance of one cell, 1/R_S,i = σ_S·b·(L/n)/h_S.
    pub g_s: f64,
    /// h_P·b/d_i of rail piece i: conductance = rail_geom_i · σ_top σ_bot/(σ_top + σ_bot).
    pub rail_geom: Vec<f64>,
    /// Seed table of the inversion, uniform in Q over the window [q_first, q_last]:
    /// nodes u_k = u(q_first + k·dq) and slopes du/dQ there (cubic Hermite seed).
    table_u: Vec<f64>,
    table_du: Vec<f64>,
    q_first: f64,
    q_last: f64,
    dq: f64,
    /// The seed is verified (in `new`) to be within 1e-6 relative of the root, with a
    /// Newton constant |Q''·u/(2Q')| ≤ 100: two Newton corrections then reach rounding
    /// (1e-6 → 1e-10 → 1e-18), so the iteration needs no convergence test.
    fast: bool,
    /// Window end values of C_V: the law below window_fit_min and above window_fit_max.
    c_lo: f64,
    c_hi: f64,
    // --- state of the last `eval` ---
    /// Cell voltages u_i, du_i/dQ_i, d²u_i/dQ_i².
    pub u: Vec<f64>,
    pub du_dq: Vec<f64>,
    pub d2u_dq2: Vec<f64>,
    /// The laws at u_i: σ, E_P and E_P' from `eval` (`Laws::at_cell`), dσ/du and d²E_P/du²
    /// from `prepare_jacobian`.
    pub lv: Vec<LawValues>,
    /// Rail conductances G_i = 1/R_rail,i, and dG_i/du_i (by `prepare_jacobian`).
    pub g_rail: Vec<f64>,
    pub dg_rail: Vec<f64>,
    /// Node voltages v_1..v_n.
    pub v: Vec<f64>,
    /// Cell currents i_i = dQ_i/dt and rail currents I_i (from node i−1 to node i).
    pub i_cell: Vec<f64>,
    pub i_rail: Vec<f64>,
    /// Input voltage of the last evaluation.
    pub u_in: f64,
    diag: Vec<f64>,
    off: Vec<f64>,
    cp: Vec<f64>,
    inv_piv: Vec<f64>,
    col: Vec<f64>,
    /// di_m = G'_m (v_{m−1} − v_m), the rail term of ∂(A v)/∂u_m (see `jacobian_qq`).
    di: Vec<f64>,
    /// A (diagonal, off-diagonal) and D at the Jacobian's state, kept by
    /// `prepare_jacobian`: the stage evaluations overwrite `diag`, `off` and `du_dq`
    /// before `factor_shifted` and `solve_shifted` need them.
    j_diag: Vec<f64>,
    j_off: Vec<f64>,
    j_du: Vec<f64>,
    /// LU factors of the tridiagonal T = A (cI − J_QQ) (see `factor_shifted`): multipliers
    /// of the sub-diagonal, reciprocal pivots, super-diagonal.
    t_low: Vec<f64>,
    t_inv_piv: Vec<f64>,
    t_sup: Vec<f64>,
}

impl Line {
    pub fn new(p: &Params, laws: &Laws) -> Line {
        let n = p.n;
        let seg = p.l / n as f64;
        let cap = p.b * p.h_p * seg / 2.0;
        let g_s = p.sigma_s * p.b * seg / p.h_s;
        let rail_geom = (0..n)
            .map(|i| {
                let d = if i == 0 { seg / 2.0 } else { seg };
                p.h_p * p.b / d
            })
            .collect();
        let (u_lo, u_hi) = (laws.c_v.lo() / 2.0, laws.c_v.hi() / 2.0);
        let charge = |u: f64| cap * laws.c_v.raw(2.0 * u).0 * u;
        let slope = |u: f64| {
            let (c, dc, _) = laws.c_v.raw(2.0 * u);
            cap * (c + 2.0 * u * dc)
        };
        let (q_first, q_last) = (charge(u_lo), charge(u_hi));
        let dq = (q_last - q_first) / TABLE as f64;
        // Nodes by safeguarded Newton on the whole window (Q strictly increasing, checked
        // in `Laws::new`), started from the linear interpolation.
        let table_u: Vec<f64> = (0..=TABLE)
            .map(|k| match k {
                0 => u_lo,
                TABLE => u_hi,
                _ => {
                    let target = q_first + dq * k as f64;
                    let u0 = u_lo + (u_hi - u_lo) * k as f64 / TABLE as f64;
                    newton_bracketed(&laws.c_v, cap, target, u_lo, u_hi, u0).0
                }
            })
            .collect();
        let table_du: Vec<f64> = table_u.iter().map(|&u| 1.0 / slope(u)).collect();
        let fast = Self::seed_is_accurate(&table_u, &table_du, q_first, dq, laws, cap);
        let z = vec![0.0; n];
        Line {
            n,
            cap,
            g_s,
            rail_geom,
            table_u,
            table_du,
            q_first,
            q_last,
            dq,
            fast,
            c_lo: laws.c_v.raw(laws.c_v.lo()).0,
            c_hi: laws.c_v.raw(laws.c_v.hi()).0,
            u: z.clone(),
            du_dq: z.clone(),
            d2u_dq2: z.clone(),
            lv: vec![LawValues::default(); n],
            g_rail: z.clone(),
            dg_rail: z.clone(),
            v: z.clone(),
            i_cell: z.clone(),
            i_rail: z.clone(),
            u_in: 0.0,
            diag: z.clone(),
            off: z.clone(),
            cp: z.clone(),
            inv_piv: z.clone(),
            col: z.clone(),
            di: z.clone(),
            j_diag: z.clone(),
            j_off: z.clone(),
            j_du: z.clone(),
            t_low: z.clone(),
            t_inv_piv: z.clone(),
            t_sup: z,
        }
    }

    /// Checks the cubic Hermite seed against bisection at 3 points per table interval,
    /// and the Newton constant at the nodes (see the `fast` field).
    fn seed_is_accurate(
        table_u: &[f64],
        table_du: &[f64],
        q_first: f64,
        dq: f64,
        laws: &Laws,
        cap: f64,
    ) -> bool {
        for (k, &u) in table_u.iter().enumerate() {
            let (c, dc, d2c) = laws.c_v.raw(2.0 * u);
            let q1 = cap * (c + 2.0 * u * dc);
            let q2 = cap * (4.0 * dc + 4.0 * u * d2c);
            if !(q1 > 0.0) || (q2 * u / (2.0 * q1)).abs() > 100.0 {
                return false;
            }
            if k + 1 == table_u.len() {
                break;
            }
            // The Hermite error is a smooth bump over each interval: three points see it.
            for t in [0.25, 0.5, 0.75] {
                let target = q_first + dq * (k as f64 + t);
                // Reference from the linear seed (independent of the Hermite one).
                let (lo, hi) = (table_u[k], table_u[k + 1]);
                let exact = newton_bracketed(&laws.c_v, cap, target, lo, hi, lo + t * (hi - lo)).0;
                let seed = hermite(
                    t,
                    table_u[k],
                    table_u[k + 1],
                    table_du[k] * dq,
                    table_du[k + 1] * dq,
                );
                if !((seed - exact).abs() <= 1e-6 * exact) {
                    return false;
                }
            }
        }
        true
    }

    /// The smallest s ∈ (0, 1) at which a charge q0 + s (q1 − q0) of some cell crosses
    /// ±q_first or ±q_last, where C_V reaches its clamps and dQ/du jumps.
    pub fn kink_fraction(&self, q0: &[f64], q1: &[f64]) -> Option<f64> {
        let mut best: Option<f64> = None;
        let (a, b) = (self.q_first, self.q_last);
        for (&x0, &x1) in q0.iter().zip(q1) {
            for c in [-b, -a, a, b] {
                if (x0 < c) != (x1 < c) && x0 != c {
                    let s = (c - x0) / (x1 - x0);
                    let smaller = match best {
                        Some(m) => s < m,
                        None => true,
                    };
                    if s > 0.0 && s < 1.0 && smaller {
                        best = Some(s);
                    }
                }
            }
        }
        best
    }

    /// Whether the inversion uses the verified two-step Newton path (see `fast`).
    #[cfg(test)]
    pub(crate) fn fast_inversion(&self) -> bool {
        self.fast
    }

    /// The charge of one cell at voltage `u`: Q(u) = C_cell(u)·u (odd in u).
    pub fn charge(&self, laws: &Laws, u: f64) -> f64 {
        self.cap * laws.c_v.eval(2.0 * u.abs()).0 * u
    }

    /// Exact inversion of the secant law: the u with Q(u) = q, and du/dQ, d²u/dQ².
    ///
    /// Q is odd, so we solve for |q|. Below the window (|u| < window_fit_min/2) and above
    /// it (|u| > window_fit_max/2) C_V is constant and Q linear: u follows by one division.
    /// In between: a cubic Hermite seed from a 256-interval table uniform in Q (error ≤ 1e-6, verified in `new`; ~1e-9 typically), then
    /// Newton safeguarded by the bracket of the two table nodes (bisection whenever Newton
    /// would leave it), stopped once the residual is at the rounding level of evaluating
    /// Q (Horner's bound 2·deg·ε·Σ|c_k|a^k: the polynomial's alternating terms cancel, so
    /// Q itself is known no better), with a last Newton correction. Typically 2 Newton
    /// evaluations. Deterministic: the result depends on q only, never on earlier calls.
    pub fn cell_voltage(&self, laws: &Laws, q: f64) -> (f64, f64, f64) {
        let aq = q.abs();
        let sign = if q < 0.0 { -1.0 } else { 1.0 };
        if !(aq > self.q_first) || !aq.is_finite() {
            let s = 1.0 / (self.cap * self.c_lo);
            return (q * s, s, 0.0);
        }
        if aq >= self.q_last {
            let s = 1.0 / (self.cap * self.c_hi);
            return (q * s, s, 0.0);
        }
        let x = (aq - self.q_first) / self.dq;
        let k = (x as usize).min(TABLE - 1);
        let t = (x - k as f64).clamp(0.0, 1.0);
        let (lo, hi) = (self.table_u[k], self.table_u[k + 1]);
        let (d0, d1) = (self.table_du[k] * self.dq, self.table_du[k + 1] * self.dq);
        let u = hermite(t, lo, hi, d0, d1).clamp(lo, hi);
        let cv = &laws.c_v;
        if self.fast {
            let (c, dc, _) = cv.raw(2.0 * u);
            let u1 = (u - (self.cap * c * u - aq) / (self.cap * (c + 2.0 * u * dc))).clamp(lo, hi);
            let (c, dc, d2c) = cv.raw(2.0 * u1);
            let u2 = u1 - (self.cap * c * u1 - aq) / (self.cap * (c + 2.0 * u1 * dc));
            let u2 = u2.clamp(lo, hi);
            let q1 = self.cap * (c + 2.0 * u1 * dc);
            let q2 = self.cap * (4.0 * dc + 4.0 * u1 * d2c);
            let du = 1.0 / q1;
            return (sign * u2, du, -sign * q2 * du * du * du);
        }
        let (u, c, dc, d2c) = newton_bracketed(cv, self.cap, aq, lo, hi, u);
        // Derivatives in u of C(u) = p(2u): C_u = 2p', C_uu = 4p''.
        let q1 = self.cap * (c + 2.0 * u * dc);
        let q2 = self.cap * (4.0 * dc + 4.0 * u * d2c);
        let du = 1.0 / q1;
        (sign * u, du, -sign * q2 * du * du * du)
    }

    /// Solves the line at charges `q` and input voltage `u_in`: cell voltages, laws, rail
    /// conductances, node voltages (Thomas algorithm; factors kept for the Jacobian) and
    /// all currents.
    pub fn eval(&mut self, laws: &Laws, q: &[f64], u_in: f64) {
        let n = self.n;
        self.u_in = u_in;
        let q = &q[..n];
        for i in 0..n {
            let (u, du, d2u) = self.cell_voltage(laws, q[i]);
            let lv = laws.at_cell(u);
            // R_rail,i = d_i/(h_P b)·(1/σ_top + 1/σ_bot), both electrodes in series:
            // G = geom σ_t σ_b/(σ_t + σ_b), one division instead of three.
            let (st, sb) = (lv.sigma_top, lv.sigma_bot);
            (self.u[i], self.du_dq[i], self.d2u_dq2[i]) = (u, du, d2u);
            self.lv[i] = lv;
            self.g_rail[i] = self.rail_geom[i] * (st * sb) / (st + sb);
        }
        // KCL at node i: −G_i v_{i−1} + (G_i + g_s + G_{i+1}) v_i − G_{i+1} v_{i+1} = g_s u_i.
        let gs = self.g_s;
        let (g_rail, u) = (&self.g_rail[..n], &self.u[..n]);
        let (diag, off, v) = (&mut self.diag[..n], &mut self.off[..n], &mut self.v[..n]);
        for i in 0..n {
            let next = if i + 1 < n { g_rail[i + 1] } else { 0.0 };
            diag[i] = g_rail[i] + gs + next;
            off[i] = -next;
            v[i] = gs * u[i];
        }
        v[0] += g_rail[0] * u_in;
        tridiag_factor(diag, off, &mut self.cp, &mut self.inv_piv);
        tridiag_solve(off, &self.cp, &self.inv_piv, v);
        let (i_cell, i_rail) = (&mut self.i_cell[..n], &mut self.i_rail[..n]);
        let mut prev = u_in;
        for i in 0..n {
            i_cell[i] = gs * (v[i] - u[i]);
            i_rail[i] = g_rail[i] * (prev - v[i]);
            prev = v[i];
        }
    }

    /// Terminal current (U − v_1)/R_rail,1 of the last `eval`.
    pub fn terminal_current(&self) -> f64 {
        self.i_rail[0]
    }

    /// Joule power Σ R_S i_i² + Σ R_rail,i I_i² of the last `eval`, each R I² written as
    /// current times voltage drop (i_i (v_i − u_i), I_i (v_{i−1} − v_i)): no division.
    pub fn joule_power(&self) -> f64 {
        let mut p = 0.0;
        let mut prev = self.u_in;
        for i in 0..self.n {
            p += self.i_cell[i] * (self.v[i] - self.u[i]) + self.i_rail[i] * (prev - self.v[i]);
            prev = self.v[i];
        }
        p
    }

    /// `jqq[i·n + m] ← ∂i_i/∂Q_m` at the last `eval` (row-major n×n).
    ///
    /// Implicit differentiation of the node equations A(G(u)) v = b(u): for each m,
    /// A ∂v/∂u_m = g_s e_m + G'_m (v_{m−1} − v_m)(e_m − e_{m−1}), one tridiagonal solve with
    /// the kept factors, so the whole block costs O(n²).
    pub fn jacobian_qq(&mut self, jqq: &mut [f64]) {
        let n = self.n;
        for m in 0..n {
            self.col.iter_mut().for_each(|c| *c = 0.0);
            let prev = if m == 0 { self.u_in } else { self.v[m - 1] };
            let di = self.dg_rail[m] * (prev - self.v[m]);
            self.col[m] = self.g_s + di;
            if m > 0 {
                self.col[m - 1] = -di;
            }
            tridiag_solve(&self.off, &self.cp, &self.inv_piv, &mut self.col);
            for i in 0..n {
                let delta = if i == m { 1.0 } else { 0.0 };
                jqq[i * n + m] = self.g_s * (self.col[i] - delta) * self.du_dq[m];
            }
        }
    }

    /// The structure behind `jacobian_qq`: with the node matrix A (tridiagonal), R the
    /// upper bidiagonal matrix of the right-hand sides (R_mm = g_s + di_m, R_{m−1,m} = −di_m)
    /// and D = diag(du_m/dQ_m), J_QQ = g_s (A⁻¹R − I) D. Fills `dg_rail`, `di` and the
    /// Jacobian-only fields of `lv` (dσ/du, d²E_P/du²) at the last `eval`: they enter
    /// only here, once per Jacobian.
    pub fn prepare_jacobian(&mut self, laws: &Laws) {
        let mut prev = self.u_in;
        for m in 0..self.n {
            let lv = &mut self.lv[m];
            let (dst, dsb, d2ep) = laws.cell_jacobian(self.u[m]);
            (lv.dsigma_top, lv.dsigma_bot, lv.d2e_p) = (dst, dsb, d2ep);
            // G = geom σ_t σ_b/(σ_t + σ_b): G' = geom (σ_t' σ_b² + σ_b' σ_t²)/(σ_t + σ_b)².
            let (st, sb) = (lv.sigma_top, lv.sigma_bot);
            let sum = st + sb;
            self.dg_rail[m] = self.rail_geom[m] * (dst * sb * sb + dsb * st * st) / (sum * sum);
            self.di[m] = self.dg_rail[m] * (prev - self.v[m]);
            prev = self.v[m];
        }
        self.j_diag.copy_from_slice(&self.diag);
        self.j_off.copy_from_slice(&self.off);
        self.j_du.copy_from_slice(&self.du_dq);
    }

    /// `out[m] ← Σ_i w_i ∂i_i/∂Q_m` in O(n) (after `prepare_jacobian`, at the same `eval`,
    /// whose node factors it uses): with z = A⁻¹w
    /// (A symmetric), wᵀJ_QQ e_m = g_s (zᵀR e_m − w_m) D_m.
    pub fn weighted_column_sums(&mut self, w: &[f64], out: &mut [f64]) {
        let n = self.n;
        self.col.copy_from_slice(&w[..n]);
        tridiag_solve(&self.off, &self.cp, &self.inv_piv, &mut self.col);
        for m in 0..n {
            let mut r = self.col[m] * (self.g_s + self.di[m]);
            if m > 0 {
                r -= self.col[m - 1] * self.di[m];
            }
            out[m] = self.g_s * (r - w[m]) * self.du_dq[m];
        }
    }

    /// Factorizes T = A (cI − J_QQ) = cA + g_s (A − R) D, tridiagonal (after
    /// `prepare_jacobian`), by Gaussian elimination without pivoting: W₁x = b ⇔ T x = A b,
    /// O(n) instead of a dense LU. `false` if a pivot is zero or not finite (the solver
    /// then shrinks the step, as for a singular W).
    pub fn factor_shifted(&mut self, c: f64) -> bool {
        let n = self.n;
        let gs = self.g_s;
        let mut prev_low_times_sup = 0.0;
        for i in 0..n {
            let d = self.j_du[i];
            // T_ii = c A_ii + g_s (A_ii − g_s − di_i) D_i.
            let a = self.j_diag[i];
            let t_ii = c * a + gs * (a - gs - self.di[i]) * d;
            let piv = t_ii - prev_low_times_sup;
            if !(piv.abs() > 0.0) || !piv.is_finite() {
                return false;
            }
            self.t_inv_piv[i] = 1.0 / piv;
            if i + 1 < n {
                let off = self.j_off[i];
                // T_{i,i+1} = c A_{i,i+1} + g_s (A_{i,i+1} + di_{i+1}) D_{i+1};
                // T_{i+1,i} = c A_{i+1,i} + g_s A_{i+1,i} D_i.
                let sup = c * off + gs * (off + self.di[i + 1]) * self.j_du[i + 1];
                let sub = c * off + gs * off * d;
                let l = sub * self.t_inv_piv[i];
                self.t_sup[i] = sup;
                self.t_low[i] = l;
                prev_low_times_sup = l * sup;
            }
        }
        true
    }

    /// `b ← (cI − J_QQ)⁻¹ b` with the factors of `factor_shifted`: b ← A b, then T⁻¹.
    pub fn solve_shifted(&mut self, b: &mut [f64]) {
        let n = self.n;
        // A b into col.
        for i in 0..n {
            let mut s = self.j_diag[i] * b[i];
            if i > 0 {
                s += self.j_off[i - 1] * b[i - 1];
            }
            if i + 1 < n {
                s += self.j_off[i] * b[i + 1];
            }
            self.col[i] = s;
        }
        for i in 1..n {
            self.col[i] -= self.t_low[i - 1] * self.col[i - 1];
        }
        for i in (0..n).rev() {
            let mut s = self.col[i];
            if i + 1 < n {
                s -= self.t_sup[i] * b[i + 1];
            }
            b[i] = s * self.t_inv_piv[i];
        }
    }

    /// `di_du[i] ← ∂i_i/∂U` at the last `eval` (A ∂v/∂U = G_1 e_1).
    pub fn cell_current_input_derivative(&mut self, di_du: &mut [f64]) {
        self.col.iter_mut().for_each(|c| *c = 0.0);
        self.col[0] = self.g_rail[0];
        tridiag_solve(&self.off, &self.cp, &self.inv_piv, &mut self.col);
        for i in 0..self.n {
            di_du[i] = self.g_s * self.col[i];
        }
    }

    /// The KCL residual of node i at the last `eval` (unit tests): inflow minus outflow.
    #[cfg(test)]
    pub(crate) fn kcl_residual(&self, i: usize) -> f64 {
        let out_next = if i + 1 < self.n {
            self.i_rail[i + 1]
        } else {
            0.0
        };
        self.i_rail[i] - self.i_cell[i] - out_next
    }
}

/// Cubic Hermite interpolation on [0, 1] between (0, y0) and (1, y1) with end slopes
/// d0, d1 (already scaled by the interval length).
#[inline]
fn hermite(t: f64, y0: f64, y1: f64, d0: f64, d1: f64) -> f64 {
    let (t2, t3) = (t * t, t * t * t);
    (2.0 * t3 - 3.0 * t2 + 1.0) * y0
        + (t3 - 2.0 * t2 + t) * d0
        + (-2.0 * t3 + 3.0 * t2) * y1
        + (t3 - t2) * d1
}

/// Newton's method for cap·p(2u)·u = aq on the bracket [lo, hi] from `u`, with a
/// bisection step whenever Newton would leave the bracket; stopped when the step is at
/// the rounding level of u, or when the residual stops shrinking within the rounding of
/// evaluating Q (Horner's bound 2·deg·ε·Σ|c_k|a^k). Returns u and p, p', p'' at it.
fn newton_bracketed(
    cv: &ClampedPoly,
    cap: f64,
    aq: f64,
    mut lo: f64,
    mut hi: f64,
    mut u: f64,
) -> (f64, f64, f64, f64) {
    let deg = 2.0 * cv.degree() as f64;
    // The best iterate so far: (u, |residual|, p, p', p'').
    let mut best = (u, f64::INFINITY, 0.0, 0.0, 0.0);
    for _ in 0..100 {
        let (c, dc, d2c) = cv.raw(2.0 * u);
        let f = cap * c * u - aq;
        if f.abs() < best.1 {
            best = (u, f.abs(), c, dc, d2c);
        } else if f.abs() <= f64::EPSILON * (4.0 * aq + 2.0 * deg * cap * u * cv.abs_sum(2.0 * u)) {
            // No further progress, and the residual is within the rounding of Q itself.
            break;
        }
        if f == 0.0 {
            break;
        }
        if f < 0.0 {
            lo = u;
        } else {
            hi = u;
        }
        let slope = cap * (c + 2.0 * u * dc);
        let mut next = u - f / slope;
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        // A step at the rounding level of u: converged (Newton is quadratic, so the
        // previous step was ~1e-9 and this one is noise).
        if (next - u).abs() <= 8.0 * f64::EPSILON * u || hi - lo <= 2.0 * f64::EPSILON * u {
            // Take the last correction (derivatives of the evaluation just made).
            best = (next, f.abs(), c, dc, d2c);
            break;
        }
        u = next;
    }
    (best.0, best.2, best.3, best.4)
}

#[cfg(test)]
mod tests {
    use super::super::linalg::{lu_factor, lu_solve};
    use super::*;

    /// The O(n) paths (`solve_shifted`, `weighted_column_sums`) against the dense J_QQ of
    /// `jacobian_qq`, at charges across the C_V window and polarities, over the range of
    /// c = 1/(γh) the solver uses.
    #[test]
    fn structured_shifted_solve_and_column_sums_match_the_dense_jacobian() {
        for n in [1, 2, 5, 13] {
            let p = Params {
                n,
                ..Params::default()
            };
            let laws = Laws::new(&p).unwrap();
            let mut line = Line::new(&p, &laws);
            let q: Vec<f64> = (0..n)
                .map(|i| line.charge(&laws, 1.4 * (1.0 - 2.0 * i as f64 / n.max(2) as f64)))
                .collect();
            for u_in in [1.1, -0.4] {
                line.eval(&laws, &q, u_in);
                line.prepare_jacobian(&laws);
                let mut jqq = vec![0.0; n * n];
                line.jacobian_qq(&mut jqq);
                let w: Vec<f64> = (0..n).map(|i| 0.3 + i as f64).collect();
                let mut sums = vec![0.0; n];
                line.weighted_column_sums(&w, &mut sums);
                for m in 0..n {
                    let dense: f64 = (0..n).map(|i| w[i] * jqq[i * n + m]).sum();
                    let scale: f64 = (0..n).map(|i| (w[i] * jqq[i * n + m]).abs()).sum();
                    assert!((sums[m] - dense).abs() <= 1e-12 * scale, "{n} {m}");
                }
                for c in [1e-3, 1.0, 1e3, 1e6, 1e9] {
                    let mut wm = jqq.iter().map(|v| -v).collect::<Vec<_>>();
                    for i in 0..n {
                        wm[i * n + i] += c;
                    }
                    let b: Vec<f64> = (0..n).map(|i| (i as f64 - 1.7) * 1e-6).collect();
                    let mut x_dense = b.clone();
                    let mut piv = vec![0; n];
                    assert!(lu_factor(&mut wm, &mut piv, n));
                    lu_solve(&wm, &piv, n, &mut x_dense);
                    // Other stage evaluations come between factorization and solves.
                    assert!(line.factor_shifted(c));
                    line.eval(&laws, &vec![0.0; n], 0.3);
                    let mut x = b.clone();
                    line.solve_shifted(&mut x);
                    let norm = x_dense.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                    for i in 0..n {
                        assert!((x[i] - x_dense[i]).abs() <= 1e-11 * norm, "{n} {c} {i}");
                    }
                    line.eval(&laws, &q, u_in);
                }
            }
        }
    }
}
