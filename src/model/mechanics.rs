//! The rigid-finite-element chain (MODEL.md §5, eqs. 6–14 of the paper), exact for large
//! deflections, written in the absolute angles φ_j = θ_1 + … + θ_j.
//!
//! Kinetic energy. With ṗ_i = Σ_{k<i} L_k φ̇_k ê⊥(φ_k) the T_i of MODEL.md §5 sum to
//!   T = ½ Σ_jk a_jk cos(φ_j − φ_k) φ̇_j φ̇_k,
//!   a_jk = L_j L_k (Σ_{i>k} m_i + ½ m_k)              (j < k, and a_kj = a_jk),
//!   a_jj = L_j² Σ_{i>j} m_i + m_j (L_j²/3 + h²/12),
//! (the |ṗ_i|² terms give L_j L_k Σ_{i>max(j,k)} m_i, the cross term ½ m_i L_i ṗ_i·ê⊥_i φ̇_i
//! gives ½ m_k L_k L_j, the last term the diagonal). Lagrange's equations in φ are
//!   A(φ) φ̈ + c(φ, φ̇) = Q_φ,   A_jk = a_jk cos(φ_j − φ_k),   c_j = Σ_k a_jk sin(φ_j − φ_k) φ̇_k²,
//! with Q_φ,j = τ_j − τ_{j+1} for joint torques τ (virtual work Σ τ_j δθ_j) plus
//! L_j (−F_x sin φ_j + F_y cos φ_j) for a tip force F fixed in the clamp frame.
//! In θ (φ = Sθ, S lower triangular of ones): M̂ = SᵀAS, e = Sᵀc, θ̈_j = φ̈_j − φ̈_{j−1}.

use super::linalg::{cholesky_factor, cholesky_solve};
use super::params::Params;

/// The chain's constants and per-evaluation workspace.
#[derive(Clone, Debug)]
pub struct Chain {
    pub n: usize,
    /// Lengths L_1..L_n of the moving RFEs (index 0 = RFE_1) and L_0 of the clamped one.
    pub len: Vec<f64>,
    pub l0: f64,
    /// Masses m_1..m_n.
    pub mass: Vec<f64>,
    /// Constant inertia coefficients a_jk (row-major n×n).
    pub a: Vec<f64>,
    // --- configuration of the last `configure` ---
    pub phi: Vec<f64>,
    pub sin: Vec<f64>,
    pub cos: Vec<f64>,
    pub phid: Vec<f64>,
    /// A(φ), then its Cholesky factor after `factor_mass`.
    pub amat: Vec<f64>,
    /// Coriolis/centrifugal vector c(φ, φ̇) in φ.
    pub cvec: Vec<f64>,
    /// φ̈ of the last `acceleration`.
    pub psi: Vec<f64>,
    work: Vec<f64>,
}

impl Chain {
    pub fn new(p: &Params) -> Chain {
        let n = p.n;
        let seg = p.l / n as f64;
        let len: Vec<f64> = (0..n)
            .map(|j| if j + 1 == n { seg / 2.0 } else { seg })
            .collect();
        let h = 2.0 * p.h_p + p.h_s;
        let mass: Vec<f64> = len.iter().map(|l| p.rho * p.b * h * l).collect();
        let mut a = vec![0.0; n * n];
        for j in 0..n {
            let outboard: f64 = mass[j + 1..].iter().sum();
            a[j * n + j] =
                len[j] * len[j] * outboard + mass[j] * (len[j] * len[j] / 3.0 + h * h / 12.0);
            for k in j + 1..n {
                let beyond: f64 = mass[k + 1..].iter().sum();
                let v = len[j] * len[k] * (beyond + 0.5 * mass[k]);
                a[j * n + k] = v;
                a[k * n + j] = v;
            }
        }
        let z = vec![0.0; n];
        Chain {
            n,
            len,
            l0: seg / 2.0,
            mass,
            a,
            phi: z.clone(),
            sin: z.clone(),
            cos: z.clone(),
            phid: z.clone(),
            amat: vec![0.0; n * n],
            cvec: z.clone(),
            psi: z.clone(),
            work: z,
        }
    }

    /// Sets φ = Sθ (and φ̇ = Sθ̇ if given, else 0) and their sines and cosines.
    pub fn configure(&mut self, theta: &[f64], omega: Option<&[f64]>) {
        let (mut p, mut pd) = (0.0, 0.0);
        for j in 0..self.n {
            p += theta[j];
            if let Some(w) = omega {
                pd += w[j];
            }
            self.phi[j] = p;
            self.phid[j] = pd;
            let (s, c) = p.sin_cos();
            self.sin[j] = s;
            self.cos[j] = c;
        }
    }

    /// sin(φ_j − φ_k) and cos(φ_j − φ_k) from the stored sines and cosines.
    #[inline]
    pub fn sc(&self, j: usize, k: usize) -> (f64, f64) {
        (
            self.sin[j] * self.cos[k] - self.cos[j] * self.sin[k],
            self.cos[j] * self.cos[k] + self.sin[j] * self.sin[k],
        )
    }

    /// Assembles A(φ) and c(φ, φ̇) for the configured state. With the angle-difference
    /// formulas, c_j = sin φ_j Σ_k a_jk cos φ_k φ̇_k² − cos φ_j Σ_k a_jk sin φ_k φ̇_k²:
    /// two products with the constant a, one pass over each row.
    pub fn assemble(&mut self) {
        let n = self.n;
        for (w, pd) in self.work.iter_mut().zip(&self.phid) {
            *w = pd * pd;
        }
        for j in 0..n {
            let (sj, cj) = (self.sin[j], self.cos[j]);
            let row = &self.a[j * n..(j + 1) * n];
            let out = &mut self.amat[j * n..(j + 1) * n];
            let (mut sc, mut ss) = (0.0, 0.0);
            for ((((o, &a), &ck), &sk), &w) in out
                .iter_mut()
                .zip(row)
                .zip(&self.cos)
                .zip(&self.sin)
                .zip(&self.work)
            {
                *o = a * (cj * ck + sj * sk);
                sc += a * ck * w;
                ss += a * sk * w;
            }
            self.cvec[j] = sj * sc - cj * ss;
        }
    }

    /// Kinetic energy ½ φ̇ᵀ A φ̇ of the configured state (call before `factor_mass`).
    pub fn kinetic_energy(&self) -> f64 {
        let n = self.n;
        let mut t = 0.0;
        for j in 0..n {
            for k in 0..n {
                t += self.a[j * n + k] * self.sc(j, k).1 * self.phid[j] * self.phid[k];
            }
        }
        0.5 * t
    }

    /// Cholesky factorization of the assembled A (SPD). `false` if that failed.
    pub fn factor_mass(&mut self) -> bool {
        cholesky_factor(&mut self.amat, self.n)
    }

    /// Tip force in φ: `out[j] ← ∂r_tip/∂φ_j · F = L_j (−F_x sin φ_j + F_y cos φ_j)`.
    pub fn tip_force_phi(&self, f: [f64; 2], out: &mut [f64]) {
        for j in 0..self.n {
            out[j] = self.len[j] * (-f[0] * self.sin[j] + f[1] * self.cos[j]);
        }
    }

    /// Tip force in θ: `out ← J_tipᵀ F`, `out[j] = Σ_{k≥j} L_k (−F_x sin φ_k + F_y cos φ_k)`.
    pub fn tip_force_theta(&self, f: [f64; 2], out: &mut [f64]) {
        let mut acc = 0.0;
        for j in (0..self.n).rev() {
            acc += self.len[j] * (-f[0] * self.sin[j] + f[1] * self.cos[j]);
            out[j] = acc;
        }
    }

    /// `out[j·n + m] ← ∂(J_tipᵀF)_j/∂θ_m = Σ_{l≥max(j,m)} L_l (−F_x cos φ_l − F_y sin φ_l)`.
    pub fn tip_force_theta_jacobian(&self, f: [f64; 2], out: &mut [f64]) {
        let n = self.n;
        let mut acc = 0.0;
        for l in (0..n).rev() {
            acc += self.len[l] * (-f[0] * self.cos[l] - f[1] * self.sin[l]);
            // Entries with max(j, m) = l.
            for k in 0..=l {
                out[l * n + k] = acc;
                out[k * n + l] = acc;
            }
        }
    }

    /// `r ← M̂⁻¹ Sᵀ... ` in the form needed: solves A y = r (factored A) in place, then
    /// turns φ-accelerations into θ-accelerations (y_j − y_{j−1}).
    pub fn solve_phi_to_theta(&self, r: &mut [f64]) {
        cholesky_solve(&self.amat, self.n, r);
        for j in (1..self.n).rev() {
            r[j] -= r[j - 1];
        }
    }

    /// θ̈ for joint torques `tau` and tip force `f` (after `assemble` and `factor_mass`);
    /// keeps φ̈ in `psi`.
    pub fn acceleration(&mut self, tau: &[f64], f: [f64; 2], thdd: &mut [f64]) {
        let n = self.n;
        for j in 0..n {
            let next = if j + 1 < n { tau[j + 1] } else { 0.0 };
            self.work[j] = tau[j] - next + self.len[j] * (-f[0] * self.sin[j] + f[1] * self.cos[j])
                - self.cvec[j];
        }
        cholesky_solve(&self.amat, n, &mut self.work);
        self.psi.copy_from_slice(&self.work);
        thdd[0] = self.work[0];
        for j in 1..n {
            thdd[j] = self.work[j] - self.work[j - 1];
        }
    }

    /// Tip position r_tip of the configured state.
    pub fn tip(&self) -> [f64; 2] {
        let mut p = [self.l0, 0.0];
        for j in 0..self.n {
            p[0] += self.len[j] * self.cos[j];
            p[1] += self.len[j] * self.sin[j];
        }
        p
    }

    /// The centreline point at arc length `s` (exact on the chain): RFE_0 covers
    /// [0, L_0] along +x, RFE_j the next L_j.
    pub fn point_at(&self, s: f64) -> [f64; 2] {
        if s <= self.l0 {
            return [s, 0.0];
        }
        let mut p = [self.l0, 0.0];
        let mut start = self.l0;
        for j in 0..self.n {
            let d = s - start;
            if d <= self.len[j] || j + 1 == self.n {
                return [p[0] + d * self.cos[j], p[1] + d * self.sin[j]];
            }
            p[0] += self.len[j] * self.cos[j];
            p[1] += self.len[j] * self.sin[j];
            start += self.len[j];
        }
        p
    }

    /// Mass matrix in θ, M̂(θ) = SᵀA(φ)S (row-major), for tests and the eigenproblem.
    pub fn mass_matrix_theta(&mut self, theta: &[f64], out: &mut [f64]) {
        let n = self.n;
        self.configure(theta, None);
        self.assemble();
        // M̂_ij = Σ_{k≥i, l≥j} A_kl: suffix sums in both indices.
        for i in (0..n).rev() {
            for j in (0..n).rev() {
                let mut v = self.amat[i * n + j];
                if i + 1 < n {
                    v += out[(i + 1) * n + j];
                }
                if j + 1 < n {
                    v += out[i * n + j + 1];
                }
                if i + 1 < n && j + 1 < n {
                    v -= out[(i + 1) * n + j + 1];
                }
                out[i * n + j] = v;
            }
        }
    }

    /// Coriolis and centrifugal terms in θ, e(θ, θ̇) = Sᵀ c(φ, φ̇), for tests.
    pub fn coriolis_theta(&mut self, theta: &[f64], omega: &[f64], out: &mut [f64]) {
        self.configure(theta, Some(omega));
        self.assemble();
        let mut acc = 0.0;
        for j in (0..self.n).rev() {
            acc += self.cvec[j];
            out[j] = acc;
        }
    }

    /// Natural angular frequencies (rad/s, ascending) of the undamped chain linearized at
    /// θ = 0 with joint stiffnesses `k`: the generalized eigenproblem K x = ω² M̂(0) x,
    /// reduced with the Cholesky factor M̂ = L Lᵀ to the symmetric L⁻¹ K L⁻ᵀ (eq. 15).
    /// `None` if M̂(0) is not positive definite (cannot happen for valid parameters).
    pub fn natural_frequencies(&self, k: &[f64]) -> Option<Vec<f64>> {
        let n = self.n;
        let mut chain = self.clone();
        let mut mhat = vec![0.0; n * n];
        chain.mass_matrix_theta(&vec![0.0; n], &mut mhat);
        let m = nalgebra::DMatrix::from_row_slice(n, n, &mhat);
        let l = m.cholesky()?.l();
        let linv = l.try_inverse()?;
        let kd = nalgebra::DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(k));
        let c = &linv * kd * linv.transpose();
        let c = 0.5 * (&c + c.transpose());
        let eig = nalgebra::SymmetricEigen::new(c);
        let mut w: Vec<f64> = eig.eigenvalues.iter().map(|&l| l.max(0.0).sqrt()).collect();
        w.sort_by(|a, b| a.total_cmp(b));
        Some(w)
    }
}
