//! Analytic derivatives of the chain's accelerations (docs/model.md §5) for the Jacobian.
//!
//! θ̈ = S⁻¹ A(φ)⁻¹ r,  r = S⁻ᵀτ + g(φ) − c(φ, φ̇),  φ = Sθ,  φ̇ = Sθ̇, with ψ = φ̈ = A⁻¹r:
//!   ∂θ̈/∂θ = S⁻¹A⁻¹ [ S⁻ᵀ ∂τ/∂θ + (∂g/∂φ − ∂c/∂φ − D) S ],   D[:, m] = (∂A/∂φ_m) ψ,
//!   ∂θ̈/∂θ̇ = S⁻¹A⁻¹ [ S⁻ᵀ ∂τ/∂θ̇ − (∂c/∂φ̇) S ],
//! with the closed forms (s_jk = sin(φ_j − φ_k), c_jk = cos(φ_j − φ_k)):
//!   D_jm = a_jm s_jm ψ_m (j ≠ m),            D_mm = −Σ_{k≠m} a_mk s_mk ψ_k,
//!   ∂c_j/∂φ_m = −a_jm c_jm φ̇_m² (j ≠ m),     ∂c_m/∂φ_m = Σ_{k≠m} a_mk c_mk φ̇_k²,
//!   ∂c_j/∂φ̇_m = 2 a_jm s_jm φ̇_m,             ∂g_j/∂φ_j = L_j (−F_x cos φ_j − F_y sin φ_j).
//! Right-multiplying by S is a suffix sum over columns; S⁻ᵀ e_m = e_m − e_{m−1}.
//! Premultiplied by M̂ = SᵀAS (no solves): M̂ ∂θ̈/∂θ = X_θ = −K + SᵀBS with
//! B = ∂g/∂φ − ∂c/∂φ − D, and M̂ ∂θ̈/∂θ̇ = X_ω = −C − Sᵀ(∂c/∂φ̇)S (K, C the diagonal joint
//! stiffness and damping); mechanics_block.rs keeps these in generator form for the solver.

use super::mechanics::Chain;

impl Chain {
    /// After `factor_mass` and `acceleration` at the same state: the blocks
    /// `jt[j·n+m] = ∂θ̈_j/∂θ_m` and `jw[j·n+m] = ∂θ̈_j/∂θ̇_m` for joint torques
    /// τ_j = M_j − k_j (θ_j − θ_j⁰) − c_j θ̇_j (diagonal stiffness `k`, damping `c`)
    /// and tip force `f`. `bmat` and `col` are n×n and n workspace.
    #[allow(clippy::too_many_arguments)]
    pub fn acceleration_jacobian(
        &self,
        k: &[f64],
        c: &[f64],
        f: [f64; 2],
        jt: &mut [f64],
        jw: &mut [f64],
        bmat: &mut [f64],
        col: &mut [f64],
    ) {
        let n = self.n;
        // B = ∂g/∂φ − ∂c/∂φ − D (row-major).
        for j in 0..n {
            let mut diag_c = 0.0;
            let mut diag_d = 0.0;
            for m in 0..n {
                if m == j {
                    continue;
                }
                let (s, cc) = self.sc(j, m);
                let a = self.a[j * n + m];
                diag_c += a * cc * self.phid[m] * self.phid[m];
                diag_d -= a * s * self.psi[m];
                // Off-diagonal: −∂c_j/∂φ_m − D_jm.
                bmat[j * n + m] = a * cc * self.phid[m] * self.phid[m] - a * s * self.psi[m];
            }
            let dg = self.len[j] * (-f[0] * self.cos[j] - f[1] * self.sin[j]);
            bmat[j * n + j] = dg - diag_c - diag_d;
        }
        // Columns of B S: suffix sums over columns, in place.
        for j in 0..n {
            for m in (0..n.saturating_sub(1)).rev() {
                bmat[j * n + m] += bmat[j * n + m + 1];
            }
        }
        self.solve_columns(bmat, k, jt, col);
        // −∂c/∂φ̇ S, then the damping torques.
        for j in 0..n {
            for m in 0..n {
                let (s, _) = self.sc(j, m);
                bmat[j * n + m] = -2.0 * self.a[j * n + m] * s * self.phid[m];
            }
            for m in (0..n.saturating_sub(1)).rev() {
                bmat[j * n + m] += bmat[j * n + m + 1];
            }
        }
        self.solve_columns(bmat, c, jw, col);
    }

    /// `out[:, m] ← S⁻¹A⁻¹ (bmat[:, m] − d_m S⁻ᵀ e_m)` for every column m, with
    /// S⁻ᵀ e_m = e_m − e_{m−1}: the solves of `acceleration_jacobian` for a diagonal
    /// torque derivative ∂τ_m/∂x_m = −d_m (stiffness k or damping c).
    fn solve_columns(&self, bmat: &[f64], d: &[f64], out: &mut [f64], col: &mut [f64]) {
        let n = self.n;
        for m in 0..n {
            for j in 0..n {
                col[j] = bmat[j * n + m];
            }
            col[m] -= d[m];
            if m > 0 {
                col[m - 1] += d[m];
            }
            self.solve_phi_to_theta(col);
            for j in 0..n {
                out[j * n + m] = col[j];
            }
        }
    }

    /// `out[j·n+m] ← (M̂⁻¹)_jm · d[m]`: the response of θ̈ to a torque change d_m at joint m
    /// (column m = S⁻¹A⁻¹(e_m − e_{m−1}) d_m).
    pub fn inverse_mass_scaled(&self, d: &[f64], out: &mut [f64], col: &mut [f64]) {
        let n = self.n;
        for m in 0..n {
            col.iter_mut().for_each(|v| *v = 0.0);
            col[m] = d[m];
            if m > 0 {
                col[m - 1] = -d[m];
            }
            self.solve_phi_to_theta(col);
            for j in 0..n {
                out[j * n + m] = col[j];
            }
        }
    }
}

/// `x ← Sᵀ x S` in place for S the lower triangular matrix of ones:
/// (SᵀXS)_ij = Σ_{k≥i, l≥j} X_kl.
pub(super) fn suffix_sums_both(x: &mut [f64], n: usize) {
    if n == 0 {
        return;
    }
    let x = &mut x[..n * n];
    // Within each row (a running sum: the same additions as x_ij += x_i,j+1).
    for row in x.chunks_exact_mut(n) {
        let mut acc = 0.0;
        for v in row.iter_mut().rev() {
            acc += *v;
            *v = acc;
        }
    }
    // Then row i += row i+1, bottom up, on contiguous rows.
    for i in (0..n - 1).rev() {
        let (upper, lower) = x.split_at_mut((i + 1) * n);
        for (p, q) in upper[i * n..].iter_mut().zip(&lower[..n]) {
            *p += q;
        }
    }
}
