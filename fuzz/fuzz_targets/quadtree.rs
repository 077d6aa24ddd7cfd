#![no_main]
//! Arbitrary geometry through the quadtree builder and its queries.

#[path = "../checks.rs"]
mod checks;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let _ = checks::quadtree(&mut arbitrary::Unstructured::new(data));
});
