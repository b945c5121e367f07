#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| fluttering::fuzzing::cases_file(data));
