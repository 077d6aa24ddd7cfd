//! The fuzzers' kept inputs (every crash they found, and a small corpus),
//! replayed on stable Rust through the same checks as `fuzz/`: the lesson
//! loader and run, and each builder and query on arbitrary geometry.

#[path = "../fuzz/checks.rs"]
mod checks;

use arbitrary::Unstructured;

/// The files kept for `target`: a small corpus and every crash found.
fn inputs(target: &str) -> Vec<(std::path::PathBuf, Vec<u8>)> {
    let mut out = Vec::new();
    for dir in ["fuzz/regressions"] {
        let Ok(rd) = std::fs::read_dir(std::path::Path::new(dir).join(target)) else {
            continue;
        };
        for e in rd.flatten() {
            out.push((e.path(), std::fs::read(e.path()).unwrap()));
        }
    }
    out.sort();
    out
}

fn replay(target: &str, check: fn(&mut Unstructured) -> arbitrary::Result<()>) {
    let files = inputs(target);
    assert!(files.len() >= 8, "{target}: only {} kept inputs", files.len());
    for (path, bytes) in files {
        let r = std::panic::catch_unwind(|| {
            let _ = check(&mut Unstructured::new(&bytes));
        });
        assert!(r.is_ok(), "{} fails", path.display());
    }
}

#[test]
fn lesson_inputs() {
    let files = inputs("lesson");
    assert!(files.len() >= 8, "only {} kept lesson inputs", files.len());
    for (path, bytes) in files {
        let r = std::panic::catch_unwind(|| {
            checks::lesson(&bytes);
        });
        assert!(r.is_ok(), "{} fails", path.display());
    }
}

#[test]
fn bsp_inputs() {
    replay("bsp", checks::bsp);
}

#[test]
fn aabb_inputs() {
    replay("aabb", checks::aabb);
}

#[test]
fn quadtree_inputs() {
    replay("quadtree", checks::quadtree);
}

#[test]
fn grid_inputs() {
    replay("grid", checks::grid);
}

mod common;

use proptest::prelude::*;

/// One edit of lesson text: a byte changed, a span deleted or repeated, or a
/// number replaced by an extreme one.
#[derive(Clone, Debug)]
enum Mutation {
    Byte(usize, u8),
    Delete(usize, usize),
    Repeat(usize, usize),
    Number(usize, &'static str),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let extreme = prop::sample::select(vec![
        "1e308",
        "-1e308",
        "0",
        "-0",
        "1e-320",
        "NaN",
        "4294967296",
        "65",
        "-1",
        "0.5",
    ]);
    prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(at, b)| Mutation::Byte(at, b)),
        (any::<usize>(), 1usize..40).prop_map(|(at, n)| Mutation::Delete(at, n)),
        (any::<usize>(), 1usize..200).prop_map(|(at, n)| Mutation::Repeat(at, n)),
        (any::<usize>(), extreme).prop_map(|(at, s)| Mutation::Number(at, s)),
    ]
}

fn apply(text: &mut Vec<u8>, m: &Mutation) {
    if text.is_empty() {
        return;
    }
    let len = text.len();
    match *m {
        Mutation::Byte(at, b) => text[at % len] = b,
        Mutation::Delete(at, n) => {
            let at = at % len;
            text.drain(at..(at + n).min(len));
        }
        Mutation::Repeat(at, n) => {
            let at = at % len;
            let piece = text[at..(at + n).min(len)].to_vec();
            text.splice(at..at, piece);
        }
        Mutation::Number(at, s) => {
            // The number at or after `at`, if any.
            let Some(start) = (at % len..len).find(|&i| text[i].is_ascii_digit()) else {
                return;
            };
            let end = (start..len)
                .find(|&i| !matches!(text[i], b'0'..=b'9' | b'.' | b'e' | b'-'))
                .unwrap_or(len);
            text.splice(start..end, s.bytes());
        }
    }
}

/// Mutated shipped lessons: each one is refused with one line, or runs with
/// finite numbers, every push popped, and frames drawn (the checks the
/// lesson fuzzer makes). Both happen often enough to mean something.
#[test]
fn mutated_shipped_lessons_load_run_or_are_refused_in_one_line() {
    let strategy = (
        0..treestep::lessons::BUILTIN.len(),
        prop::collection::vec(mutation(), 1..4),
    );
    let mut runner = proptest::test_runner::TestRunner::new(common::seeded(5, 400));
    let fates = std::cell::RefCell::new(Vec::new());
    runner
        .run(&strategy, |(which, edits)| {
            let mut text = treestep::lessons::BUILTIN[which].1.as_bytes().to_vec();
            for m in &edits {
                apply(&mut text, m);
            }
            fates.borrow_mut().push(checks::lesson(&text));
            Ok(())
        })
        .unwrap();
    let fates = fates.into_inner();
    let count = |f| fates.iter().filter(|&&x| x == f).count();
    let (ran, refused) = (count(checks::Fate::Ran), count(checks::Fate::Refused));
    assert!(
        ran >= 40 && refused >= 40,
        "{ran} ran, {refused} refused of {}",
        fates.len()
    );
}
