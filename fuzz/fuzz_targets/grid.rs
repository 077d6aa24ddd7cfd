#![no_main]
//! Arbitrary geometry through the grid builder and its queries.

#[path = "../checks.rs"]
mod checks;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let _ = checks::grid(&mut arbitrary::Unstructured::new(data));
});
