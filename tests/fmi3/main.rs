//! The FMI 3.0 FMU through its C ABI, as an importer drives it (one test binary; the C-ABI
//! caller and its recording logMessage are `trilayer_testkit::fmi3`).

mod arguments;
mod call_order;
mod equivalence;
mod lifecycle;
mod model_exchange;
mod state;
