//! `cargo fuzz run simulate`: see docs/reliability.md and `motus_fuzz::simulate`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| motus_fuzz::simulate(data));
