#![no_main]
//! Lesson text through the loader, the run and the first and last frames.

#[path = "../checks.rs"]
mod checks;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    checks::lesson(data);
});
