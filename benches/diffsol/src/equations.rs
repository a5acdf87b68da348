//! The trilayer model as diffsol equations: the very right-hand side and analytic Jacobian
//! the FMU's Rodas4 integrates.
//!
//! The FMU's model is an explicit ODE `y' = f(t, y)`: the chain's state-dependent mass matrix
//! M(θ) is factorized inside `f` (θ̈ = M(θ)⁻¹ τ), and there are no algebraic states. diffsol's
//! mass matrix may depend on t only, so the equivalent formulation for it is the same explicit
//! one: no mass matrix, `f` = [`OdeSystem::rhs`], and the Jacobian matrix filled directly from
//! [`Actuator::dense_jacobian`] (the analytic ∂f/∂y in dense form; diffsol would otherwise
//! build it column by column from Jacobian-vector products).
//!
//! ```text
//!          Q    θ    θ̇    W
//!   Q   [ J_QQ  0    0    0 ]      J_QQ: the RC line (tridiagonal inverse, dense)
//!   θ   [ 0     0    I    0 ]
//!   θ̇   [ J_ωQ J_ωθ J_ωθ̇  0 ]      M(θ)⁻¹ times the torque derivatives
//!   W   [ J_EQ J_Eθ J_Eθ̇  0 ]      energy integrands (quadratures)
//! ```

use std::cell::{Cell, RefCell};

use diffsol::{
    ConstantOp, Matrix, NalgebraContext, NalgebraMat, NalgebraVec, NonLinearOp,
    NonLinearOpJacobian, OdeEquations, OdeEquationsRef, Op, UnitCallable, Vector, VectorCommon,
};
use trilayer_fmu::model::{Actuator, Input};
use trilayer_fmu::solver::OdeSystem;

type T = f64;
type V = NalgebraVec<f64>;
type M = NalgebraMat<f64>;
type C = NalgebraContext;

/// Calls diffsol made into the model.
#[derive(Clone, Copy, Debug, Default)]
pub struct Counts {
    pub rhs: u64,
    pub jacobians: u64,
    /// Jacobian-vector products (diffsol uses the matrix; counted to show it).
    pub jac_mul: u64,
}

/// The actuator with the input of the current segment and the state to start it from.
pub struct Trilayer {
    actuator: RefCell<Actuator>,
    jac: RefCell<nalgebra::DMatrix<f64>>,
    start: RefCell<Vec<f64>>,
    counts: Cell<Counts>,
    p: V,
    dim: usize,
}

impl Trilayer {
    /// The actuator, started from its initial state.
    pub fn new(actuator: Actuator) -> Trilayer {
        let dim = actuator.dim();
        let mut start = vec![0.0; dim];
        actuator.initial_state(&mut start);
        Trilayer {
            actuator: RefCell::new(actuator),
            jac: RefCell::new(nalgebra::DMatrix::zeros(dim, dim)),
            start: RefCell::new(start),
            counts: Cell::new(Counts::default()),
            p: V::zeros(0, C::default()),
            dim,
        }
    }

    /// The next segment starts from `y` with the input `input` held.
    pub fn restart(&self, y: &[f64], input: Input) {
        self.start.borrow_mut().copy_from_slice(y);
        self.actuator.borrow_mut().set_input(input);
    }

    pub fn actuator(&self) -> std::cell::RefMut<'_, Actuator> {
        self.actuator.borrow_mut()
    }

    pub fn counts(&self) -> Counts {
        self.counts.get()
    }

    fn count(&self, f: impl FnOnce(&mut Counts)) {
        let mut c = self.counts.get();
        f(&mut c);
        self.counts.set(c);
    }
}

macro_rules! op_for {
    ($ty:ty, $nparams:expr) => {
        impl Op for $ty {
            type T = T;
            type V = V;
            type M = M;
            type C = C;
            fn nstates(&self) -> usize {
                self.eqn().dim
            }
            fn nout(&self) -> usize {
                self.eqn().dim
            }
            fn nparams(&self) -> usize {
                $nparams
            }
            fn context(&self) -> &C {
                self.eqn().p.context()
            }
        }
    };
}

/// `f(t, y)`.
pub struct Rhs<'a> {
    eqn: &'a Trilayer,
}

/// The state the current segment starts from.
pub struct Init<'a> {
    eqn: &'a Trilayer,
}

impl Trilayer {
    fn eqn(&self) -> &Trilayer {
        self
    }
}
impl Rhs<'_> {
    fn eqn(&self) -> &Trilayer {
        self.eqn
    }
}
impl Init<'_> {
    fn eqn(&self) -> &Trilayer {
        self.eqn
    }
}

op_for!(Trilayer, 0);
op_for!(Rhs<'_>, 0);
op_for!(Init<'_>, 0);

impl NonLinearOp for Rhs<'_> {
    fn call_inplace(&self, x: &V, t: T, y: &mut V) {
        self.eqn.count(|c| c.rhs += 1);
        self.eqn
            .actuator
            .borrow_mut()
            .rhs(t, x.inner().as_slice(), y.inner_mut().as_mut_slice());
    }
}

impl Rhs<'_> {
    fn fill_jacobian(&self, x: &V, t: T) {
        self.eqn.actuator.borrow_mut().dense_jacobian(
            t,
            x.inner().as_slice(),
            &mut self.eqn.jac.borrow_mut(),
        );
    }
}

impl NonLinearOpJacobian for Rhs<'_> {
    fn jac_mul_inplace(&self, x: &V, t: T, v: &V, y: &mut V) {
        self.eqn.count(|c| c.jac_mul += 1);
        self.fill_jacobian(x, t);
        let jac = self.eqn.jac.borrow();
        let v = v.inner().as_slice();
        let y = y.inner_mut().as_mut_slice();
        for (i, yi) in y.iter_mut().enumerate() {
            *yi = (0..self.eqn.dim).map(|j| jac[(i, j)] * v[j]).sum();
        }
    }

    fn jacobian_inplace(&self, x: &V, t: T, y: &mut M) {
        self.eqn.count(|c| c.jacobians += 1);
        self.fill_jacobian(x, t);
        // Both column-major dim × dim.
        y.inner_mut()
            .as_mut_slice()
            .copy_from_slice(self.eqn.jac.borrow().as_slice());
    }
}

impl ConstantOp for Init<'_> {
    fn call_inplace(&self, _t: T, y: &mut V) {
        y.inner_mut()
            .as_mut_slice()
            .copy_from_slice(&self.eqn.start.borrow());
    }
}

impl<'a> OdeEquationsRef<'a> for Trilayer {
    type Mass = UnitCallable<M>;
    type Rhs = Rhs<'a>;
    type Root = UnitCallable<M>;
    type Init = Init<'a>;
    type Out = UnitCallable<M>;
    type Reset = UnitCallable<M>;
}

impl OdeEquations for Trilayer {
    fn rhs(&self) -> Rhs<'_> {
        Rhs { eqn: self }
    }
    fn mass(&self) -> Option<UnitCallable<M>> {
        None
    }
    fn init(&self) -> Init<'_> {
        Init { eqn: self }
    }
    fn set_params(&mut self, _p: &V) {}
    fn get_params(&self, _p: &mut V) {}
}
