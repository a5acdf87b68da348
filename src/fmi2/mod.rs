//! The FMI 2.0 Co-Simulation C ABI: the only module with `unsafe`. Knows no physics.
//!
//! - [`types`]: the C types of the standard's headers, transcribed once;
//! - [`exports`] (+ [`exports_state`]): the 34 `#[no_mangle]` functions, each a few lines
//!   handing off to safe code, each checked against its `fmi2XxxTYPE` at compile time;
//! - [`boundary`]: handles, NULL/length helpers, the panic boundary;
//! - [`state_machine`]: the Co-Simulation call-order table and its one check;
//! - [`instance`] and [`dispatch`] (safe): the instance (logger, call-order state and the
//!   core, `crate::simulation::Simulation`), its life cycle, `fmi2DoStep`, and the get/set
//!   dispatch through `crate::variables`;
//! - [`fmu_state`] (safe): FMU states: the call-order state and a copy of the core; bytes in
//!   the core's one format (src/simulation/state_codec.rs) under this layer's magic and GUID;
//! - [`capabilities`] (safe): the calls the declared capability flags switch off, refused;
//! - [`logger`]: the importer's logger, called with "%s"; [`categories`] (safe): the log
//!   categories, also used by the packager for `<LogCategories>` ([`categories::LOG_CATEGORIES`], re-exported by `crate::interface`).
//!
//! # Behaviour where the standard leaves room (chosen here)
//! - **Status after fmi2Error.** Every fmi2Error this FMU returns means "the call was
//!   refused and had no effect": illegal call order, bad argument, unknown or wrong-type
//!   value reference, invalid parameter at fmi2ExitInitializationMode (the instance stays
//!   in initializationMode, so the parameter can be corrected). The instance is never put
//!   into the `error` state; only a caught panic makes it unusable (`fatal`).
//! - **Warnings.** A material law driven beyond its fitted range is logged once per law
//!   and run (category logStatusWarning) and the call that saw it (fmi2DoStep or
//!   fmi2ExitInitializationMode) returns fmi2Warning: honest, and FMPy, the FMI Library
//!   and the compliance checker all treat fmi2Warning as success.
//! - **Input derivatives.** fmi2SetRealInputDerivatives (order 1 only) sets a slope that
//!   applies to the next fmi2DoStep only, then is 0 again; fmi2SetReal of the same input
//!   does not clear it (importers call the two in either order). After a ramped step the
//!   input holds its value at the end of the step (readable with fmi2GetReal).
//! - **Output derivatives** are not provided (`maxOutputDerivativeOrder="0"` in the
//!   modelDescription): fmi2GetRealOutputDerivatives logs that and returns fmi2Error, as
//!   does fmi2GetDirectionalDerivative (`providesDirectionalDerivative="false"`).
//! - **FMU states across instances.** An FMU state holds the whole instance state,
//!   parameters included, so SetFMUstate of a state taken from any instance of this FMU
//!   (any `n`) works: the instance takes over those parameters. Serialized bytes carry no
//!   addresses, so they work in another instance and another process.
//! - **Getters before initialization** (instantiated, initializationMode) return the
//!   initial outputs and calculated parameters computed from the current parameters and
//!   inputs; **setters of inputs** are accepted in instantiated too (docs/importers.md, items 1 and 7).
//! - **Communication points** within 1e-12 relative of the FMU's time are accepted and the
//!   step ends at `currentCommunicationPoint + h`; a step ending past a defined stopTime by
//!   more than that is refused, one numerically equal to it accepted.
//! - **Logging.** Errors are always logged; warnings and discards unless switched off with
//!   fmi2SetDebugLogging; solver statistics (logSolver) only when switched on.
//!   fmi2Reset keeps the logging settings.
//! - **Things that cannot be logged**: a NULL instance or a foreign pointer (no logger to
//!   reach) and fmi2Instantiate with NULL callbacks return fmi2Error / NULL silently.

pub mod boundary;
pub mod capabilities;
pub mod categories;
pub mod dispatch;
pub mod exports;
pub mod exports_state;
pub mod fmu_state;
pub mod handle;
pub mod instance;
pub mod logger;
pub mod state_machine;
pub mod types;
