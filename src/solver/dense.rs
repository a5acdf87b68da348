//! [`DenseSystem`]: any right-hand side with a dense Jacobian as an [`OdeSystem`], with a
//! preallocated in-place LU of `W = c·I − J` (partial pivoting). For tests and small
//! systems; the trilayer model brings its own structured linear algebra.

use nalgebra::DMatrix;

use super::OdeSystem;

/// The signature of a time-derivative closure `∂f/∂t (t, y) → dfdt`.
pub type TimeDerivativeFn = fn(f64, &[f64], &mut [f64]);

fn autonomous(_t: f64, _y: &[f64], dfdt: &mut [f64]) {
    dfdt.fill(0.0);
}

/// A system given by closures: `rhs(t, y, f)`, `jac(t, y, J)` and optionally
/// `dfdt(t, y, dfdt)` (zero when built with [`DenseSystem::new`]).
pub struct DenseSystem<F, J, T = TimeDerivativeFn> {
    dim: usize,
    rhs: F,
    jac_fn: J,
    dfdt_fn: T,
    jac: DMatrix<f64>,
    lu: DMatrix<f64>,
    piv: Vec<usize>,
}

impl<F, J> DenseSystem<F, J, TimeDerivativeFn>
where
    F: FnMut(f64, &[f64], &mut [f64]),
    J: FnMut(f64, &[f64], &mut DMatrix<f64>),
{
    /// An autonomous system (`∂f/∂t = 0`).
    pub fn new(dim: usize, rhs: F, jac: J) -> Self {
        DenseSystem::with_time_derivative(dim, rhs, jac, autonomous)
    }
}

impl<F, J, T> DenseSystem<F, J, T>
where
    F: FnMut(f64, &[f64], &mut [f64]),
    J: FnMut(f64, &[f64], &mut DMatrix<f64>),
    T: FnMut(f64, &[f64], &mut [f64]),
{
    /// A non-autonomous system with its time derivative `∂f/∂t`.
    pub fn with_time_derivative(dim: usize, rhs: F, jac: J, dfdt: T) -> Self {
        Self {
            dim,
            rhs,
            jac_fn: jac,
            dfdt_fn: dfdt,
            jac: DMatrix::zeros(dim, dim),
            lu: DMatrix::zeros(dim, dim),
            piv: vec![0; dim],
        }
    }
}

impl<F, J, T> OdeSystem for DenseSystem<F, J, T>
where
    F: FnMut(f64, &[f64], &mut [f64]),
    J: FnMut(f64, &[f64], &mut DMatrix<f64>),
    T: FnMut(f64, &[f64], &mut [f64]),
{
    fn dim(&self) -> usize {
        self.dim
    }
    fn rhs(&mut self, t: f64, y: &[f64], f: &mut [f64]) {
        (self.rhs)(t, y, f);
    }
    fn time_derivative(&mut self, t: f64, y: &[f64], dfdt: &mut [f64]) {
        (self.dfdt_fn)(t, y, dfdt);
    }
    fn jacobian(&mut self, t: f64, y: &[f64]) {
        self.jac.fill(0.0);
        (self.jac_fn)(t, y, &mut self.jac);
    }
    fn factorize(&mut self, c: f64) -> bool {
        let n = self.dim;
        for j in 0..n {
            for i in 0..n {
                let d = if i == j { c } else { 0.0 };
                self.lu[(i, j)] = d - self.jac[(i, j)];
            }
        }
        lu_in_place(&mut self.lu, &mut self.piv)
    }
    fn solve(&mut self, b: &mut [f64]) {
        lu_solve(&self.lu, &self.piv, b);
    }
}

/// Doolittle LU with partial pivoting, in place: `P·A = L·U`, unit L below the diagonal,
/// U on and above it; `piv[k]` is the row swapped with row k at step k. Returns `false`
/// for a zero or non-finite pivot (singular or not finite).
pub fn lu_in_place(a: &mut DMatrix<f64>, piv: &mut [usize]) -> bool {
    let n = a.nrows();
    for k in 0..n {
        let mut p = k;
        let mut best = a[(k, k)].abs();
        for i in k + 1..n {
            let v = a[(i, k)].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        if !(best.is_finite() && best > 0.0) {
            return false;
        }
        piv[k] = p;
        if p != k {
            a.swap_rows(k, p);
        }
        let inv = 1.0 / a[(k, k)];
        for i in k + 1..n {
            a[(i, k)] *= inv;
        }
        for j in k + 1..n {
            let akj = a[(k, j)];
            if akj != 0.0 {
                for i in k + 1..n {
                    let lik = a[(i, k)];
                    a[(i, j)] -= lik * akj;
                }
            }
        }
    }
    true
}

/// Solve `A x = b` in place with the factors of [`lu_in_place`].
pub fn lu_solve(lu: &DMatrix<f64>, piv: &[usize], b: &mut [f64]) {
    let n = lu.nrows();
    for (k, &p) in piv.iter().enumerate().take(n) {
        b.swap(k, p);
    }
    for j in 0..n {
        let bj = b[j];
        if bj != 0.0 {
            for i in j + 1..n {
                b[i] -= lu[(i, j)] * bj;
            }
        }
    }
    for j in (0..n).rev() {
        b[j] /= lu[(j, j)];
        let bj = b[j];
        for i in 0..j {
            b[i] -= lu[(i, j)] * bj;
        }
    }
}
