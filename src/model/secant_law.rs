//! The inversion of the secant charge law Q = C_cell(u)·u (docs/model.md §2–§3): the cell
//! voltage u of a charge Q, exactly (to the rounding of evaluating Q), with du/dQ and d²u/dQ².

use super::laws::{ClampedPoly, Laws};

/// Intervals of the table that seeds the secant-law inversion (deterministic, so a result
/// never depends on the history of calls: restored runs continue bit for bit).
const TABLE: usize = 256;

/// The seed table of the inversion and the law's window in charge.
#[derive(Clone, Debug)]
pub struct SecantLaw {
    /// C_cell(u) = cap · C_V(u) (see `Line::cap`), and 1/cap.
    cap: f64,
    inv_cap: f64,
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
    pub(super) fast: bool,
    /// Window end values of C_V: the law below window_fit_min and above window_fit_max.
    c_lo: f64,
    c_hi: f64,
}

impl SecantLaw {
    pub fn new(laws: &Laws, cap: f64) -> SecantLaw {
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
        SecantLaw {
            cap,
            inv_cap: 1.0 / cap,
            table_u,
            table_du,
            q_first,
            q_last,
            dq,
            fast,
            c_lo: laws.c_v.raw(laws.c_v.lo()).0,
            c_hi: laws.c_v.raw(laws.c_v.hi()).0,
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

    /// `voltage` and `curvature` together (unit tests).
    #[cfg(test)]
    pub fn cell_voltage(&self, laws: &Laws, q: f64) -> (f64, f64, f64) {
        let (u, du) = self.voltage(laws, q);
        (u, du, self.curvature(laws, u, du))
    }

    /// Exact inversion of the secant law: the u with Q(u) = q, and du/dQ (d²u/dQ², which
    /// only the Jacobian needs, is `curvature`).
    ///
    /// Q is odd, so we solve for |q|. Below the window (|u| < window_fit_min/2) and above
    /// it (|u| > window_fit_max/2) C_V is constant and Q linear: u follows by one division.
    /// In between: a cubic Hermite seed from a 256-interval table uniform in Q (error ≤ 1e-6, verified in `new`; ~1e-9 typically), then
    /// Newton safeguarded by the bracket of the two table nodes (bisection whenever Newton
    /// would leave it), stopped once the residual is at the rounding level of evaluating
    /// Q (Horner's bound 2·deg·ε·Σ|c_k|a^k: the polynomial's alternating terms cancel, so
    /// Q itself is known no better), with a last Newton correction. Typically 2 Newton
    /// evaluations. Deterministic: the result depends on q only, never on earlier calls.
    pub fn voltage(&self, laws: &Laws, q: f64) -> (f64, f64) {
        let aq = q.abs();
        let sign = if q < 0.0 { -1.0 } else { 1.0 };
        if !(aq > self.q_first) || !aq.is_finite() {
            let s = 1.0 / (self.cap * self.c_lo);
            return (q * s, s);
        }
        if aq >= self.q_last {
            let s = 1.0 / (self.cap * self.c_hi);
            return (q * s, s);
        }
        let x = (aq - self.q_first) / self.dq;
        let k = (x as usize).min(TABLE - 1);
        let t = (x - k as f64).clamp(0.0, 1.0);
        let (lo, hi) = (self.table_u[k], self.table_u[k + 1]);
        let (d0, d1) = (self.table_du[k] * self.dq, self.table_du[k + 1] * self.dq);
        let u = hermite(t, lo, hi, d0, d1).clamp(lo, hi);
        let cv = &laws.c_v;
        if self.fast {
            // Two Newton corrections on Q(u)/cap = p(2u)·u = aq/cap (see the `fast` field).
            let aq_c = aq * self.inv_cap;
            let (c, dc) = cv.raw1(2.0 * u);
            let u1 = (u - (c * u - aq_c) / (c + 2.0 * u * dc)).clamp(lo, hi);
            let (c, dc) = cv.raw1(2.0 * u1);
            let inv_slope = 1.0 / (c + 2.0 * u1 * dc);
            let u2 = (u1 - (c * u1 - aq_c) * inv_slope).clamp(lo, hi);
            return (sign * u2, inv_slope * self.inv_cap);
        }
        let (u, c, dc, _) = newton_bracketed(cv, self.cap, aq, lo, hi, u);
        (sign * u, 1.0 / (self.cap * (c + 2.0 * u * dc)))
    }

    /// d²u/dQ² at the cell voltage `u` with du/dQ = `du` (the Jacobian's): with
    /// C(u) = cap·p(2|u|), Q'' = sign(u)·cap·(4p' + 4|u| p'') and u'' = −Q'' u'³.
    pub fn curvature(&self, laws: &Laws, u: f64, du: f64) -> f64 {
        let (a, sign) = (u.abs(), if u < 0.0 { -1.0 } else { 1.0 });
        let cv = &laws.c_v;
        let q2 = self.cap * (4.0 * cv.slope(2.0 * a) + 4.0 * a * cv.curvature(2.0 * a));
        -sign * q2 * du * du * du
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
