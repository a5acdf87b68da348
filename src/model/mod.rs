//! The physics of the trilayer actuator (docs/model.md): safe Rust, no FFI types, no FMI.
//!
//! Public contract used by `src/simulation/` (do not change without updating it):
//! - [`Params`] (params.rs) with `Default` = the defaults of docs/model.md;
//! - `Actuator::new(Params) -> Result<Actuator, ParamError>` validates (docs/model.md §2 rules)
//!   and precomputes; `ParamError { parameter, message }` names the parameter;
//! - `Actuator: OdeSystem` (src/solver), the state layout documented in system.rs;
//! - `Actuator::set_input(Input)`, `initial_state(&mut [f64])`, `tolerances(rtol)`,
//!   `outputs(t, y, &mut Outputs)`, `constants() -> &Constants`,
//!   `take_clamp_events() -> ClampEvents` (laws driven beyond their characterized range),
//!   `dense_jacobian(t, y, &mut DMatrix)`.
//!
//! Files: laws.rs (Table 3 laws), electrical.rs (transmission line, §3), secant_law.rs
//! (inverting Q = C_cell(u)·u), electrical_jacobian.rs (the line's Jacobian, shifted LU), mechanics.rs and
//! mechanics_jacobian.rs (the chain, §5), system.rs (the ODE, outputs, energies),
//! system_jacobian.rs (analytic Jacobian, structured W solve), mechanics_block.rs (the
//! chain's block of W, O(n)), linalg.rs (small kernels), trig.rs (sin and cos together).

#![forbid(unsafe_code)]
// Numerical kernels index several arrays with one loop variable: index loops read like
// the equations. `!(x > 0.0)` is deliberate throughout: unlike `x <= 0.0` it also catches NaN.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

mod electrical;
mod electrical_jacobian;
mod input;
mod laws;
mod linalg;
mod linearization;
mod mechanics;
mod mechanics_block;
mod mechanics_jacobian;
mod outputs;
mod params;
pub(crate) mod scale;
mod secant_law;
mod system;
mod system_jacobian;
mod trig;

#[cfg(test)]
mod tests;

pub use input::{Input, InputVar, SquareWave};
pub use laws::ClampEvents;
pub use linearization::{output_row, Linearization, Pattern, N_OUTPUTS, OUTPUT_IDS};
pub use outputs::{ConstantId, Constants, OutputId, Outputs, STATIONS};
pub use params::{ParamError, Params, N_MAX};
pub use scale::FORCE_FAR;
pub use system::{Actuator, ENERGIES};
