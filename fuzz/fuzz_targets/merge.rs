#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| cgda_fuzz::merge(data));
