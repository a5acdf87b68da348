//! The FMU through its C ABI, as an importer drives it (one test binary; the C-ABI caller
//! and its recording logger are `trilayer_testkit::fmi`).

mod call_order;
mod discard;
mod exports;
mod lifecycle;
mod logger;
mod state;
