//! `cargo fuzz run model`: see docs/reliability.md and `motus_fuzz::model`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| motus_fuzz::model(data));
