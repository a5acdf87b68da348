//! The FMI-neutral C-ABI core, written once for every FMI version and interface kind (the
//! counterpart of Reference-FMUs' `model.h` + `cosimulation.c`). Knows no physics and no
//! version: each version (`src/fmi2/`, `src/fmi3/`) is an `impl` [`version::Version`]
//! beside its C transcription, its exports, its call-order table and its status cast.
//!
//! - [`status`]: the neutral [`status::Status`], the [`status::Failure`] and
//!   [`status::FmiResult`] the safe code returns;
//! - [`version`]: what a version tells the core (call-order table, state names, logger,
//!   spellings);
//! - [`handle`]: the tagged pointers the importer holds (instances, FMU states);
//! - [`args`]: the NULL/length helpers and C strings of every export;
//! - [`guard`]: the one guard every export runs in: handle check, call-order check, panic
//!   boundary, logging of the failure, the version's rule after an Error;
//! - [`logging`]: the log-category filter and the logger interface;
//! - [`instance`]: the instance of any version and its shared life cycle;
//! - [`access`]: the shared get/set rules through the variable table;
//! - [`capabilities`]: the calls the declared capability flags switch off, refused;
//! - [`fmu_state`]: the FMU-state envelope and its six operations.
//!
//! ARCHITECTURE.md describes how a Model Exchange interface would plug in.

pub mod access;
pub mod args;
pub mod capabilities;
pub mod fmu_state;
pub mod guard;
pub mod handle;
pub mod instance;
pub mod logging;
pub mod status;
pub mod version;
