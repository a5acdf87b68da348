//! The electrochemical subsystem (MODEL.md §3): an RC transmission line of n cells with
//! the secant charge law Q = C_cell(u)·u, solved exactly for the cell voltages, and the
//! tridiagonal Kirchhoff node solve for the rail voltages and all currents.

use super::laws::{LawValues, Laws};
use super::linalg::{tridiag_factor, tridiag_solve};
use super::params::Params;

/// Points of the table that seeds the secant-law inversion (deterministic, so a result
/// never depends on the history of calls: restored runs continue bit for bit).
const TABLE: usize = 64;

/// The transmission line with its per-evaluation workspace (allocated once in `new`).
#[derive(Clone, Debug)]
pub struct Line {
    pub n: usize,
    /// C_cell(u) = cap · C_V(u): cap = b·h_P·(L/n)/2 (two electrode capacitors in series).
    pub cap: f64,
    /// SPE conductance of one cell, 1/R_S,i = σ_S·b·(L/n)/h_S.
    pub g_s: f64,
    /// h_P·b/d_i of rail piece i: conductance = rail_geom_i / (1/σ_top + 1/σ_bot).
    pub rail_geom: Vec<f64>,
    table_u: Vec<f64>,
    table_q: Vec<f64>,
    /// Window end values of C_V: the law below window_fit_min and above window_fit_max.
    c_lo: f64,
    c_hi: f64,
    // --- state of the last `eval` ---
    /// Cell voltages u_i, du_i/dQ_i, d²u_i/dQ_i².
    pub u: Vec<f64>,
    pub du_dq: Vec<f64>,
    pub d2u_dq2: Vec<f64>,
    /// The laws at u_i.
    pub lv: Vec<LawValues>,
    /// Rail conductances G_i = 1/R_rail,i and dG_i/du_i.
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
        let table_u: Vec<f64> = (0..=TABLE)
            .map(|k| u_lo + (u_hi - u_lo) * k as f64 / TABLE as f64)
            .collect();
        let table_q = table_u
            .iter()
            .map(|&u| cap * laws.c_v.raw(2.0 * u).0 * u)
            .collect();
        let z = vec![0.0; n];
        Line {
            n,
            cap,
            g_s,
            rail_geom,
            table_u,
            table_q,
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
            col: z,
        }
    }

    /// The charge of one cell at voltage `u`: Q(u) = C_cell(u)·u (odd in u).
    pub fn charge(&self, laws: &Laws, u: f64) -> f64 {
        self.cap * laws.c_v.eval(2.0 * u.abs()).0 * u
    }

    /// Exact inversion of the secant law: the u with Q(u) = q, and du/dQ, d²u/dQ².
    ///
    /// Q is odd, so we solve for |q|. Below the window (|u| < window_fit_min/2) and above
    /// it (|u| > window_fit_max/2) C_V is constant and Q linear: u follows by one division.
    /// In between, a Newton iteration safeguarded by a bracket from a 64-point table of
    /// Q(u), with a bisection step whenever Newton would leave the bracket, run until
    /// the step is below rounding (Q is strictly increasing: checked in `Laws::new`).
    pub fn cell_voltage(&self, laws: &Laws, q: f64) -> (f64, f64, f64) {
        let aq = q.abs();
        let sign = if q < 0.0 { -1.0 } else { 1.0 };
        let q_first = self.table_q[0];
        let q_last = self.table_q[TABLE];
        if !(aq > q_first) || !aq.is_finite() {
            let s = 1.0 / (self.cap * self.c_lo);
            return (q * s, s, 0.0);
        }
        if aq >= q_last {
            let s = 1.0 / (self.cap * self.c_hi);
            return (q * s, s, 0.0);
        }
        // Bracket from the table: table_q[k] <= aq < table_q[k+1].
        let (mut lo_k, mut hi_k) = (0usize, TABLE);
        while hi_k - lo_k > 1 {
            let mid = (lo_k + hi_k) / 2;
            if self.table_q[mid] <= aq {
                lo_k = mid;
            } else {
                hi_k = mid;
            }
        }
        let (mut lo, mut hi) = (self.table_u[lo_k], self.table_u[hi_k]);
        let (ql, qh) = (self.table_q[lo_k], self.table_q[hi_k]);
        let mut u = lo + (hi - lo) * (aq - ql) / (qh - ql);
        let cv = &laws.c_v;
        for _ in 0..100 {
            let (c, dc, _) = cv.raw(2.0 * u);
            let f = self.cap * c * u - aq;
            let slope = self.cap * (c + 2.0 * u * dc);
            if f < 0.0 {
                lo = u;
            } else if f > 0.0 {
                hi = u;
            } else {
                break;
            }
            let mut next = u - f / slope;
            if !(next > lo && next < hi) {
                next = 0.5 * (lo + hi);
            }
            let done = (next - u).abs() <= 2.0 * f64::EPSILON * u;
            u = next;
            if done || hi - lo <= 2.0 * f64::EPSILON * u {
                break;
            }
        }
        let (c, dc, d2c) = cv.raw(2.0 * u);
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
        for i in 0..n {
            let (u, du, d2u) = self.cell_voltage(laws, q[i]);
            self.u[i] = u;
            self.du_dq[i] = du;
            self.d2u_dq2[i] = d2u;
            let lv = laws.at(u);
            self.lv[i] = lv;
            // R_rail,i = d_i/(h_P b)·(1/σ_top + 1/σ_bot), both electrodes in series.
            let rho = 1.0 / lv.sigma_top + 1.0 / lv.sigma_bot;
            let g = self.rail_geom[i] / rho;
            self.g_rail[i] = g;
            let drho = -lv.dsigma_top / (lv.sigma_top * lv.sigma_top)
                - lv.dsigma_bot / (lv.sigma_bot * lv.sigma_bot);
            self.dg_rail[i] = -g * drho / rho;
        }
        // KCL at node i: −G_i v_{i−1} + (G_i + g_s + G_{i+1}) v_i − G_{i+1} v_{i+1} = g_s u_i.
        for i in 0..n {
            let next = if i + 1 < n { self.g_rail[i + 1] } else { 0.0 };
            self.diag[i] = self.g_rail[i] + self.g_s + next;
            self.off[i] = -next;
            self.v[i] = self.g_s * self.u[i];
        }
        self.v[0] += self.g_rail[0] * u_in;
        tridiag_factor(&self.diag, &self.off, &mut self.cp, &mut self.inv_piv);
        tridiag_solve(&self.off, &self.cp, &self.inv_piv, &mut self.v);
        let mut prev = u_in;
        for i in 0..n {
            self.i_cell[i] = self.g_s * (self.v[i] - self.u[i]);
            self.i_rail[i] = self.g_rail[i] * (prev - self.v[i]);
            prev = self.v[i];
        }
    }

    /// Terminal current (U − v_1)/R_rail,1 of the last `eval`.
    pub fn terminal_current(&self) -> f64 {
        self.i_rail[0]
    }

    /// Joule power Σ R_S i_i² + Σ R_rail,i I_i² of the last `eval`.
    pub fn joule_power(&self) -> f64 {
        let mut p = 0.0;
        for i in 0..self.n {
            p += self.i_cell[i] * self.i_cell[i] / self.g_s
                + self.i_rail[i] * self.i_rail[i] / self.g_rail[i];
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

    /// `di_du[i] ← ∂i_i/∂U` at the last `eval` (A ∂v/∂U = G_1 e_1).
    pub fn cell_current_input_derivative(&mut self, di_du: &mut [f64]) {
        self.col.iter_mut().for_each(|c| *c = 0.0);
        self.col[0] = self.g_rail[0];
        tridiag_solve(&self.off, &self.cp, &self.inv_piv, &mut self.col);
        for i in 0..self.n {
            di_du[i] = self.g_s * self.col[i];
        }
    }

    /// The KCL residual of node i at the last `eval` (for tests): inflow minus outflow.
    pub fn kcl_residual(&self, i: usize) -> f64 {
        let out_next = if i + 1 < self.n {
            self.i_rail[i + 1]
        } else {
            0.0
        };
        self.i_rail[i] - self.i_cell[i] - out_next
    }
}
