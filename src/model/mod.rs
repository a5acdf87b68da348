//! The physics of the trilayer actuator (MODEL.md): safe Rust, no FFI types, no FMI.
//!
//! Public contract used by `src/simulation.rs` (do not change without updating it):
//! - [`Params`] (params.rs) with `Default` = MODEL.md's defaults;
//! - `Actuator::new(Params) -> Result<Actuator, ParamError>` validates (MODEL.md §2 rules)
//!   and precomputes; `ParamError { parameter, message }` names the parameter;
//! - `Actuator: OdeSystem` (src/solver), the state layout documented in system.rs;
//! - `Actuator::set_input(Input)`, `initial_state(&mut [f64])`, `tolerances(rtol)`,
//!   `outputs(t, y, &mut Outputs)`, `constants() -> &Constants`,
//!   `take_clamp_events() -> ClampEvents` (laws driven beyond their characterized range).

pub mod outputs;
pub mod params;

pub use outputs::{Constants, Outputs, STATIONS};
pub use params::Params;
