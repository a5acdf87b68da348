//! fmi2DeSerializeFMUstate of arbitrary bytes; see harness/mod.rs, `fmu_state`.
#![no_main]

#[path = "../harness/mod.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::fmu_state(data));
