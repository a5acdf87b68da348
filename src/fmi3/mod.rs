//! The FMI 3.0 Co-Simulation C ABI, beside `fmi2/` in the same library: the second module
//! with `unsafe`. Knows no physics. Each instance holds the FMI-neutral core
//! ([`crate::simulation::Simulation`]: parameters, experiment, inputs, numerics, the
//! FMU-state codec), the same as FMI 2.0's, and shares with `fmi2/` what is not
//! FMI-version specific: the `Failure`/`FmiResult` of the safe code, the argument helpers
//! and panic text (`fmi2/boundary.rs`), the log categories and their filter.
//!
//! - [`types`]: the C types of fmi3PlatformTypes.h / fmi3FunctionTypes.h, transcribed once;
//! - [`exports`] (+ [`exports_other`]): the 75 `#[no_mangle]` functions of fmi3Functions.h,
//!   each checked against its `fmi3XxxTYPE` at compile time;
//! - [`boundary`]: handles, the panic boundary and the FMI 3.0 error rule;
//! - [`state_machine`]: the Co-Simulation call-order table and its one check;
//! - [`instance`] and [`dispatch`] (safe): life cycle, fmi3DoStep, get/set with `nValues`;
//! - [`fmu_state`] (safe): the byte format of FMI 3.0 FMU states;
//! - [`logger`]: the importer's `logMessage` (not variadic in FMI 3.0).
//!
//! # Behaviour (where it differs from the FMI 2.0 FMU, docs/importers.md)
//! - **fmi3Error ends in Terminated** (FMI 3.0 §2.3): any call that returns fmi3Error —
//!   a bad argument, an illegal call, an invalid parameter at fmi3ExitInitializationMode —
//!   leaves the instance in Terminated, from where fmi3Reset (or fmi3SetFMUState) recovers.
//!   The FMI 2.0 FMU instead treats fmi2Error as "refused, no effect".
//! - **Logging** is off entirely with `loggingOn = fmi3False` (errors included), as FMI 3.0
//!   requires; fmi3SetDebugLogging switches categories on.
//! - **Inputs are held** over every step: FMI 3.0 has no input derivatives.
//! - **No events**: eventModeUsed is refused; fmi3DoStep never reports an event, an early
//!   return or a request to terminate; `lastSuccessfulTime` is `t + h` (after fmi3Discard
//!   the last time the solver reached, as fmi2GetRealStatus gives in FMI 2.0).
//! - **Independent variable** `time` (Float64, value reference after the table's last).
//!
//! Everything else — start values, parameters, get before initialization, tolerance
//! handling, communication-point tolerance, warnings — is the FMI 2.0 FMU's behaviour.

pub mod boundary;
pub mod dispatch;
pub mod exports;
pub mod exports_other;
pub mod fmu_state;
pub mod instance;
pub mod logger;
pub mod state_machine;
pub mod types;
