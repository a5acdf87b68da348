//! TrilayerActuator: an FMI 2.0 / FMI 3.0 Co-Simulation and Model Exchange FMU of an ultrathin
//! conducting-polymer trilayer actuator (PEDOT / NBR-PEO / PEDOT), after Nguyen et al.,
//! "Non-linear dynamic modeling of ultrathin conducting polymer actuators including
//! inertial effects".
//!
//! The library is the FMU's shared library (its C symbols `fmi2…` and `fmi3…`) and, as an
//! rlib, the same model for Rust:
//! - [`simulation`]: [`simulation::Simulation`], the FMI-neutral core of one instance:
//!   parameters, experiment, inputs, numerics (model + solver, outputs computed when read)
//!   and the one FMU-state codec; its errors are [`simulation::SimError`];
//! - [`model`]: the physics (docs/model.md), usable without FMI: [`model::Params`],
//!   [`model::Outputs`], the inputs ([`model::InputVar`], [`model::Input`],
//!   [`model::SquareWave`]) and [`model::Actuator`], the model as an [`solver::OdeSystem`];
//! - [`solver`]: the stiff Rosenbrock integrator [`solver::Rodas4`], which knows no physics,
//!   for any [`solver::OdeSystem`] (also one of your own, e.g. a [`solver::DenseSystem`]);
//! - [`variables`]: every FMI variable, written once (with the GUID, each version's type
//!   names and FMI 3.0's `time`); [`interface`]: the other interface facts (model
//!   identifier, version, capabilities, the default experiment, the log categories, the
//!   instantiation token, the exported C functions of both versions);
//! - [`fnv`]: the FNV-1a hash (GUID, FMU-state checksum).
//!
//! The C ABIs of FMI 2.0 and FMI 3.0 (one library exports both) have no Rust API: an
//! importer, and the tests, reach them through the exported symbols only. `src/fmi/` is
//! their FMI-neutral core, written once (status, handles, argument helpers, the guard,
//! log filter, instance life cycle, get/set rules, capabilities, FMU-state envelope);
//! `src/fmi2/` and `src/fmi3/` hold only what differs (C types, exports, call-order tables,
//! status casts) and neither names the other (ARCHITECTURE.md). These three are the only
//! modules allowed raw-pointer code and know no physics; the safe parts of them, and every
//! other module, carry `#![forbid(unsafe_code)]`.

#![warn(missing_docs)]

pub mod fnv;
pub mod interface;
pub mod model;
pub mod simulation;
pub mod solver;
pub mod variables;

mod fmi;
mod fmi2;
mod fmi3;

/// The C types of the FMI 2.0 and 3.0 headers (`fmi2TypesPlatform.h`,
/// `fmi2FunctionTypes.h`, `fmi3PlatformTypes.h`, `fmi3FunctionTypes.h`) exactly as this
/// FMU's exports use them, for Rust code that calls the C ABI (the tests, a Rust
/// importer). The transcription lives with the FMI layers; this re-exports it.
pub mod abi {
    pub use crate::fmi2::types as fmi2;
    pub use crate::fmi3::types as fmi3;
}
