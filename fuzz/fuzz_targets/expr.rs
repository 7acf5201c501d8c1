//! `cargo fuzz run expr`: see docs/reliability.md and `motus_fuzz::expr`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| motus_fuzz::expr(data));
