#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| fluttering::fuzzing::stability_routes(data));
