//! The FMI 2.0 Co-Simulation C ABI: the only module with `unsafe`. Knows no physics.
//!
//! - [`types`]: the C types of the standard's headers, transcribed once;
//! - [`exports`]: the 34 `#[no_mangle]` functions, each a few lines handing off to safe code;
//! - [`boundary`]: handles, NULL/length helpers, the panic boundary;
//! - [`state_machine`]: the Co-Simulation call-order table and its one check;
//! - [`instance`] and [`dispatch`] (safe): the instance, its life cycle, `fmi2DoStep`,
//!   and the get/set dispatch through `crate::variables`;
//! - [`fmu_state`] (safe): the versioned, checksummed byte format of FMU states;
//! - [`logger`]: the importer's logger, called with "%s"; [`categories`] (safe): the log
//!   categories, also used by the packager for `<LogCategories>`.

pub mod boundary;
pub mod categories;
pub mod dispatch;
pub mod exports;
pub mod fmu_state;
pub mod instance;
pub mod logger;
pub mod state_machine;
pub mod types;

pub use categories::{Category, LOG_CATEGORIES};
