#![no_main]
//! Arbitrary geometry through the bsp builder and its queries.

#[path = "../checks.rs"]
mod checks;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let _ = checks::bsp(&mut arbitrary::Unstructured::new(data));
});
