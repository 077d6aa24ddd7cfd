#![no_main]
//! Arbitrary geometry through the aabb builder and its queries.

#[path = "../checks.rs"]
mod checks;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let _ = checks::aabb(&mut arbitrary::Unstructured::new(data));
});
