//! TrilayerActuator: an FMI 2.0 Co-Simulation FMU of an ultrathin conducting-polymer
//! trilayer actuator (PEDOT / NBR-PEO / PEDOT), after Nguyen et al., "Non-linear dynamic
//! modeling of ultrathin conducting polymer actuators including inertial effects".
//!
//! Module map:
//! - [`model`]: the physics (docs/model.md), safe Rust, usable without FMI;
//! - [`solver`]: the stiff Rosenbrock integrator, safe Rust, knows no physics;
//! - [`simulation`]: the FMI-neutral core of one instance: parameters, experiment, inputs,
//!   numerics (model + solver, outputs computed when read) and the one FMU-state codec;
//! - [`variables`]: the single source of truth for every FMI variable;
//! - [`interface`]: the rest of the interface: model identifier, version, capabilities,
//!   the default experiment and its drive;
//! - [`fnv`]: the FNV-1a hash (GUID, FMU-state checksum);
//! - `fmi2`, `fmi3`: the C ABIs of FMI 2.0 and FMI 3.0 (one library exports both), the
//!   modules allowed raw-pointer code, knowing no physics. Every other
//!   module carries `#![forbid(unsafe_code)]`.

#![warn(missing_docs)]

pub mod fnv;
pub mod interface;
pub mod model;
pub mod simulation;
pub mod solver;
pub mod variables;

mod fmi2;
mod fmi3;
