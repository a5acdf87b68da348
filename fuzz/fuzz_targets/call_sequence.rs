//! A program of FMI calls through the C ABI; see harness/mod.rs, `call_sequence`.
#![no_main]

#[path = "../harness/mod.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::call_sequence(data));
