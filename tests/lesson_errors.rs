//! Bad lessons get one clear error naming the file, the field and the
//! line:column; legal edge cases load. Checked through the library and through
//! the `treestep` binary (exit code 2, one line on stderr, no panic).

mod common;

use std::process::Command;
use treestep::lesson::{parse, LessonError};

fn err(json: &str) -> LessonError {
    match parse(json, "bad.json") {
        Err(e) => e,
        Ok(l) => panic!("expected an error, got {l:?}"),
    }
}

/// Asserts the error's field, that its message contains `words`, and that it
/// has a position (when `positioned`).
fn expect(json: &str, field: Option<&str>, words: &str) {
    let e = err(json);
    assert_eq!(e.field.as_deref(), field, "field of {e}");
    assert!(e.message.contains(words), "{e:?} should say {words:?}");
    assert!(e.position.is_some(), "{e} should have a line:column");
    assert!(e.to_string().starts_with("bad.json:"), "{e}");
}

const BSP: &str = r#""title": "t", "kind": "bsp", "eye": [0, 0]"#;
const GRID: &str = r#""title": "t", "kind": "grid", "bounds": {"min": [0, 0], "max": [4, 4]}, "cells": [4, 4]"#;

#[test]
fn malformed_json_reports_line_and_column() {
    let e = err("{\n  \"title\": \"t\",\n  \"kind\": \"bsp\",,\n}");
    assert_eq!(e.position, Some((3, 17)), "the second comma");
    assert!(e.to_string().starts_with("bad.json:3:17: "), "{e}");
    let e = err("");
    assert!(e.message.contains("empty"), "{e}");
    let e = err(r#"{"title": "t", "kind": "bsp", "segments": [], "eye": [0, 0]} trailing"#);
    assert!(e.message.contains("trailing"), "{e}");
}

#[test]
fn an_unknown_kind_or_field_is_an_error() {
    expect(
        r#"{"title": "t", "kind": "octree"}"#,
        Some("kind"),
        "must be one of \"bsp\", \"aabb\", \"quadtree\", \"grid\"; found \"octree\"",
    );
    expect(
        &format!(r#"{{{BSP}, "segments": [], "colour": 1}}"#),
        Some("colour"),
        "unknown field; this object takes",
    );
    expect(
        &format!(r#"{{{BSP}, "segments": [{{"name": "A", "a": [0, 0], "b": [1, 0], "c": 1}}]}}"#),
        Some("segments[0].c"),
        "unknown field; this object takes name, a, b",
    );
    expect(r#"{"title": "t"}"#, None, "missing field `kind`");
}

#[test]
fn duplicate_names_are_an_error() {
    expect(
        &format!(
            r#"{{{BSP}, "segments": [{{"name": "A", "a": [0, 0], "b": [1, 0]}}, {{"name": "A", "a": [0, 1], "b": [1, 1]}}]}}"#
        ),
        Some("segments"),
        "duplicate name \"A\"",
    );
    let json = r#"{"title": "t", "kind": "aabb", "ray": {"origin": [0, 0], "dir": [1, 0]},
      "root": {"name": "R", "children": [{"name": "R", "polygon": [[0,0],[1,0],[0,1]]}]}}"#;
    expect(json, Some("root.children[0].name"), "duplicate name \"R\"");
}

#[test]
fn wrong_types_and_coordinate_counts_are_errors() {
    expect(
        &format!(r#"{{{BSP}, "segments": "none"}}"#),
        Some("segments"),
        "takes a list; found \"none\"",
    );
    expect(
        &format!(r#"{{{BSP}, "segments": [{{"name": "A", "a": [0, 0, 0], "b": [1, 0]}}]}}"#),
        Some("segments[0].a"),
        "exactly 2 coordinates",
    );
    expect(
        &format!(r#"{{{BSP}, "segments": [{{"name": "A", "a": [0], "b": [1, 0]}}]}}"#),
        Some("segments[0].a"),
        "needs 2 coordinates",
    );
    expect(
        &format!(r#"{{{GRID}, "ray": {{"origin": ["x", 0], "dir": [1, 0]}}}}"#),
        Some("ray.origin[0]"),
        "takes a number; found \"x\"",
    );
}

#[test]
fn numbers_out_of_range_are_errors() {
    expect(
        &format!(r#"{{{GRID}, "ray": {{"origin": [1e400, 0], "dir": [1, 0]}}}}"#),
        Some("ray.origin[0]"),
        "out of range",
    );
    expect(
        &format!(r#"{{{GRID}, "ray": {{"origin": [1e12, 0], "dir": [1, 0]}}}}"#),
        Some("ray.origin"),
        "out of range",
    );
    expect(
        r#"{"title": "t", "kind": "quadtree", "bounds": {"min": [0, 0], "max": [4, 4]}, "points": [], "query": {"locate": [1, 1]}, "capacity": -1}"#,
        Some("capacity"),
        "takes a whole number from 1 to 1000000 (default 1); found -1",
    );
    expect(
        r#"{"title": "t", "kind": "quadtree", "bounds": {"min": [0, 0], "max": [4, 4]}, "points": [], "query": {"locate": [1, 1]}, "max_depth": 40}"#,
        Some("max_depth"),
        "out of range",
    );
    expect(
        &format!(r#"{{{GRID}, "ray": {{"origin": [1, 1], "dir": [1, 0], "max_t": -2}}}}"#),
        Some("ray"),
        "max_t",
    );
}

#[test]
fn a_ray_with_zero_direction_is_an_error() {
    expect(
        &format!(r#"{{{GRID}, "ray": {{"origin": [1, 1], "dir": [0, 0]}}}}"#),
        Some("ray"),
        "must not be zero",
    );
}

#[test]
fn a_polygon_needs_three_points() {
    let json = r#"{"title": "t", "kind": "aabb", "ray": {"origin": [0, 0], "dir": [1, 0]},
      "shapes": [{"name": "S", "polygon": [[0, 0], [1, 1]]}]}"#;
    expect(json, Some("shapes[0].polygon"), "at least 3 points");
}

#[test]
fn ragged_or_non_power_of_two_images_are_errors() {
    let img = |rows: &str| format!(r#"{{"title": "t", "kind": "quadtree", "image": [{rows}]}}"#);
    expect(
        &img(""),
        Some("image"),
        "power-of-two number of rows (1 to 1024), found 0",
    );
    expect(&img(r###""#..", ".#.", "..#""###), Some("image"), "found 3");
    expect(&img(r###""#.", ".#.""###), Some("image"), "not square");
    expect(&img(r###""#x", ".#""###), Some("image"), "must be `#` or `.`");
}

#[test]
fn a_grid_with_zero_cells_is_an_error() {
    expect(
        r#"{"title": "t", "kind": "grid", "bounds": {"min": [0, 0], "max": [4, 4]}, "cells": [0, 4], "ray": {"origin": [1, 1], "dir": [1, 0]}}"#,
        Some("cells"),
        "1 to 4096 cells",
    );
}

#[test]
fn bounds_with_min_above_max_are_an_error() {
    expect(
        r#"{"title": "t", "kind": "grid", "bounds": {"min": [5, 0], "max": [4, 4]}, "cells": [4, 4], "ray": {"origin": [1, 1], "dir": [1, 0]}}"#,
        Some("bounds"),
        "min below max",
    );
    expect(
        r#"{"title": "t", "kind": "quadtree", "bounds": {"min": [0, 0], "max": [4, 4]}, "points": [], "query": {"range": {"min": [3, 0], "max": [1, 1]}}}"#,
        Some("query.range"),
        "min at most max",
    );
}

#[test]
fn other_contradictions_are_errors() {
    // A zero-length segment is rejected: it has no line to split by.
    expect(
        &format!(r#"{{{BSP}, "segments": [{{"name": "A", "a": [1, 1], "b": [1, 1]}}]}}"#),
        Some("segments[0]"),
        "zero length",
    );
    expect(
        r#"{"title": "t", "kind": "quadtree", "bounds": {"min": [0, 0], "max": [4, 4]}, "points": [{"name": "P", "at": [5, 1]}], "query": {"locate": [1, 1]}}"#,
        Some("points[0].at"),
        "outside the bounds",
    );
    expect(
        r###"{"title": "t", "kind": "quadtree", "image": ["#"], "points": []}"###,
        Some("points"),
        "takes no `points`",
    );
    let e = err(r#"{"title": "t", "kind": "aabb", "ray": {"origin": [0, 0], "dir": [1, 0]}}"#);
    assert!(e.message.contains("needs `shapes`"), "{e}");
    expect(
        r#"{"title": "t", "kind": "quadtree", "bounds": {"min": [0, 0], "max": [4, 4]}, "points": [], "query": {"range": {"min": [0, 0], "max": [1, 1]}, "nearest": [0, 0]}}"#,
        Some("query"),
        "",
    );
    expect(r#"{"title": "", "kind": "grid"}"#, Some("title"), "must not be empty");
}

#[test]
fn legal_edge_cases_load() {
    for json in [
        // An empty scene.
        format!(r#"{{{BSP}, "segments": []}}"#),
        // Collinear, overlapping, crossing and touching segments, an eye on a line.
        format!(
            r#"{{{BSP}, "segments": [
              {{"name": "A", "a": [0, 0], "b": [4, 0]}}, {{"name": "B", "a": [2, 0], "b": [6, 0]}},
              {{"name": "C", "a": [1, -1], "b": [1, 1]}}, {{"name": "D", "a": [3, 0], "b": [3, 2]}}]}}"#
        ),
        // Points on a cell boundary and several at one spot.
        r#"{"title": "t", "kind": "quadtree", "bounds": {"min": [0, 0], "max": [4, 4]}, "max_depth": 3,
            "points": [{"name": "P", "at": [2, 2]}, {"name": "Q", "at": [2, 2]}, {"name": "R", "at": [4, 4]}],
            "query": {"nearest": [2, 2]}}"#
            .to_string(),
        // A ray that misses everything.
        r#"{"title": "t", "kind": "aabb", "ray": {"origin": [0, 9], "dir": [1, 0]}, "shapes": []}"#.to_string(),
        format!(r#"{{{GRID}, "ray": {{"origin": [9, 9], "dir": [1, 0]}}}}"#),
    ] {
        let l = parse(&json, "ok.json").unwrap_or_else(|e| panic!("{e}"));
        treestep::run::run(&l);
    }
}

/// Cutting C makes the pieces C+ and C-: a segment already named C+ is
/// refused when the lesson is read, at its own name, and a lesson whose C is
/// never cut keeps both names.
#[test]
fn a_cut_that_would_reuse_a_name_is_reported_at_that_name() {
    let json = format!(
        "{{{BSP},\n \"segments\": [\n  {{\"name\": \"A\", \"a\": [0, 0], \"b\": [2, 0]}},\n  {{\"name\": \"C\", \"a\": [1, -1], \"b\": [1, 1]}},\n  {{\"name\": \"C+\", \"a\": [5, 5], \"b\": [6, 6]}}]}}"
    );
    let e = err(&json);
    assert_eq!(e.field.as_deref(), Some("segments[2].name"), "{e}");
    assert_eq!(e.position, Some((5, 4)), "{e}");
    assert!(e.message.contains("\"C+\""), "{e}");
    assert!(e.to_string().starts_with("bad.json:5:4"), "{e}");
    // C is not cut when nothing crosses its line: both names stay.
    let fine = format!(
        r#"{{{BSP}, "segments": [{{"name": "C", "a": [1, -1], "b": [1, 1]}}, {{"name": "C+", "a": [5, 5], "b": [6, 6]}}]}}"#
    );
    assert!(parse(&fine, "ok.json").is_ok());
}

// ----- Through the binary ----------------------------------------------------

fn treestep(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_treestep"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn temp_lesson(name: &str, text: &str) -> common::ScratchFile {
    common::Scratch::file("lesson", name, text)
}

#[test]
fn the_cli_exits_2_with_one_clear_line_for_bad_input() {
    let (code, out, err) = treestep(&["trace", "no/such/lesson.json"]);
    assert_eq!(code, 2);
    assert!(out.is_empty());
    assert!(
        err.contains("no/such/lesson.json") && err.contains("cannot read"),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "{err}");

    let p = temp_lesson(
        "broken.json",
        "{\n  \"title\": \"t\",\n  \"kind\": \"grid\",\n  \"cells\": [4, 4,\n}\n",
    );
    let (code, _, err) = treestep(&["trace", p.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("broken.json:5:1"), "{err}");
    assert!(!err.contains("panicked"));

    let (code, _, err) = treestep(&["check", "lessons/bsp-painter.json", p.to_str().unwrap()]);
    assert_eq!(code, 2, "one bad file fails the check");
    assert!(err.contains("broken.json"), "{err}");
}

#[test]
fn the_cli_traces_and_checks_good_lessons() {
    let (code, out, _) = treestep(&["check", "lessons/bsp-painter.json", "lessons/grid-ray-walk.json"]);
    assert_eq!(code, 0);
    assert_eq!(out.lines().count(), 2);
    let (code, out, _) = treestep(&["trace"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["kind"], "bsp", "the default lesson is the BSP visibility traversal");
    let (code, from_file, _) = treestep(&["trace", "lessons/bsp-front-to-back.json"]);
    assert_eq!(code, 0);
    assert_eq!(out, from_file, "the built-in lesson is the shipped file");
    let (code, _, err) = treestep(&["trace", "--bogus"]);
    assert_eq!(code, 2, "{err}");
}

#[test]
fn coordinates_are_read_exactly() {
    // serde_json's fast float parser can be one unit in the last place off;
    // lessons are read with exact round-trip parsing.
    let json = format!(r#"{{{GRID}, "ray": {{"origin": [12.290169488970193, 0.1], "dir": [1, 0]}}}}"#);
    let l = parse(&json, "x.json").unwrap();
    let treestep::lesson::Scene::Grid(g) = l.scene else {
        panic!()
    };
    assert_eq!(g.ray.origin.0.x, "12.290169488970193".parse::<f64>().unwrap());
}

#[test]
fn a_pruning_must_be_one_the_lesson_knows() {
    let e = err(
        r#"{"title": "t", "kind": "aabb", "shapes": [], "ray": {"origin": [0, 0], "dir": [1, 0]}, "cull": "sometimes"}"#,
    );
    assert_eq!(e.field.as_deref(), Some("cull"), "{e}");
    let e = err(r##"{"title": "t", "kind": "quadtree", "image": ["#.", ".#"], "queue": "contenders"}"##);
    assert_eq!(e.field.as_deref(), Some("queue"), "{e}");
}

/// serde reads a struct from an array of its fields in order; the lesson
/// format has no such form, so each is refused with its field and place.
#[test]
fn structs_written_as_arrays_are_refused() {
    for (json, field) in [
        (format!(r#"{{{BSP}, "segments": [["A", [2, 5], [8, 5]]]}}"#), "segments"),
        (format!(r#"{{{BSP}, "segments": [], "splitter": ["first", 0]}}"#), "splitter"),
        (
            r#"{"title": "t", "kind": "grid", "bounds": [[0, 0], [8, 6]], "cells": [4, 4], "ray": {"origin": [0, 0], "dir": [1, 1]}}"#.to_string(),
            "bounds",
        ),
        (format!(r#"{{{GRID}, "ray": [[0, 0], [1, 1], 3]}}"#), "ray"),
        (
            r#"{"title": "t", "kind": "aabb", "shapes": [{"name": "A", "polygon": [[0, 0], [1, 0], [0, 1]], "transform": [[1, 1], 0, [1, 1]]}], "ray": {"origin": [0, 0], "dir": [1, 1]}}"#.to_string(),
            "shapes[0].transform",
        ),
    ] {
        expect(&json, Some(field), "array");
    }
    // The arrays the format has still load: points, lists, polygons, images.
    for (name, json) in treestep::lessons::BUILTIN {
        parse(json, name).unwrap();
    }
}

/// Every message is one readable line: control characters escaped, long
/// values cut, numbers short, no Rust type names, and a line:column.
#[test]
fn every_message_is_one_readable_line_with_its_place() {
    let long = "n".repeat(100_000);
    let cases = [
        "null".to_string(),
        "[1, 2, 3, 4, 5, 6, 7]".to_string(),
        r#"{"title": "t", "kind": "grid\n"}"#.to_string(),
        format!(r#"{{{BSP}, "segments": [], "x\ny": 1}}"#),
        r#"{"title": "t", "kind": "\u001b[31m"}"#.to_string(),
        format!(r#"{{{BSP}, "segments": [{{"name": "{long}", "a": [0, 0], "b": [1, 1]}}]}}"#),
        r#"{"title": "t", "kind": "bsp", "eye": [1e300, 0], "segments": []}"#.to_string(),
        r#"{"title": "t", "kind": "quadtree", "max_depth": 300, "points": [], "bounds": {"min": [0, 0], "max": [1, 1]}, "query": {"nearest": [0, 0]}}"#.to_string(),
        r#"{"title": "t", "kind": "quadtree", "points": [], "query": {"nearest": [0, 0]}}"#.to_string(),
        r#"{"title": "t", "kind": "aabb", "ray": {"origin": [0, 0], "dir": [1, 0]}}"#.to_string(),
        format!(r#"{{{GRID}, "ray": {{"origin": [0, 0], "dir": [1, 1]}}, "bounds": 5}}"#),
        r#"{"title": "t", "kind": "grid", "cells": [4e10, 4]}"#.to_string(),
        format!(r#"{{{BSP}, "segments": [{{"name": "A", "a": [NaN, 0], "b": [1, 1]}}]}}"#),
    ];
    for json in &cases {
        let e = err(json);
        let text = e.to_string();
        assert!(!text.contains('\n') && !text.contains('\u{1b}'), "{text:?}");
        assert!(text.chars().count() < 240, "{text}");
        for rust in ["struct ", "enum ", "u8", "u32", "f64", "Probe", "Raw"] {
            assert!(!text.contains(rust), "{rust} in {text}");
        }
        assert!(!text.contains(&"0".repeat(20)), "a long number in {text}");
        assert!(e.position.is_some(), "no line:column in {text}");
    }
    assert!(
        err(&cases[12]).message.contains("NaN is not a number"),
        "{}",
        err(&cases[12])
    );
    // A whole number past its Rust type gets the range message, as 65 does.
    let depth = err(&cases[7]);
    assert!(depth.message.contains("max_depth 300 is out of range"), "{depth}");
    // A byte-order mark is fine; an empty file says so.
    let bom = format!("\u{feff}{{{BSP}, \"segments\": []}}");
    assert!(parse(&bom, "bom.json").is_ok());
    assert!(err("  \n").message.contains("empty"));
}

#[test]
fn text_that_is_not_utf8_is_refused_with_its_place() {
    let p = common::Scratch::file(
        "not-utf8",
        "lesson.json",
        b"{\"title\": \"t\",\n  \"kind\": \"bsp\xff\"}",
    );
    let e = treestep::lesson::load(&p).unwrap_err();
    assert_eq!(e.position, Some((2, 15)), "{e}");
    assert!(e.message.contains("UTF-8"), "{e}");
}

/// A control character in the title or the intro has no glyph on a slide
/// and no place in an SVG (a fuzzer's find); line breaks and tabs are fine.
#[test]
fn control_characters_in_the_title_or_intro_are_refused() {
    expect(
        r#"{"title": "t\u0008", "kind": "bsp", "eye": [0, 0], "segments": []}"#,
        Some("title"),
        "U+0008",
    );
    expect(
        r#"{"title": "t", "intro": "a\u001bb", "kind": "bsp", "eye": [0, 0], "segments": []}"#,
        Some("intro"),
        "U+001B",
    );
    parse(
        r#"{"title": "t", "intro": "one\n\ttwo", "kind": "bsp", "eye": [0, 0], "segments": []}"#,
        "ok.json",
    )
    .unwrap();
}

const NOTES_BSP: &str = r#""title": "t", "kind": "bsp", "eye": [6, 1], "segments": [{"name": "A", "a": [2, 5], "b": [8, 5]}, {"name": "B", "a": [1, 8], "b": [4, 8]}]"#;

/// A note's shape is checked as it is read: `at` needs an `op`, and scalar
/// fields; the text must be there, and short enough to sit under a caption.
#[test]
fn a_malformed_note_is_an_error_at_its_field() {
    expect(
        &format!(r#"{{{NOTES_BSP}, "notes": [{{"at": {{"node": "A"}}, "text": "x"}}]}}"#),
        Some("notes[0].at"),
        "by its `op`",
    );
    expect(
        &format!(r#"{{{NOTES_BSP}, "notes": [{{"at": {{"op": "pop", "node": ["A"]}}, "text": "x"}}]}}"#),
        Some("notes[0].at"),
        "`node` must be a string",
    );
    expect(
        &format!(r#"{{{NOTES_BSP}, "notes": [{{"at": {{"op": "pop"}}, "text": "  "}}]}}"#),
        Some("notes[0].text"),
        "must not be empty",
    );
    let long = "w".repeat(treestep::lesson::MAX_NOTE + 1);
    expect(
        &format!(r#"{{{NOTES_BSP}, "notes": [{{"at": {{"op": "pop"}}, "text": "{long}"}}]}}"#),
        Some("notes[0].text"),
        "at most",
    );
    expect(
        &format!(r#"{{{NOTES_BSP}, "notes": [{{"at": {{"op": "pop"}}, "text": "x", "frame": 3}}]}}"#),
        Some("notes[0].frame"),
        "unknown field; this object takes at, text",
    );
    expect(
        &format!(r#"{{{NOTES_BSP}, "notes": [{{"at": {{"op": "pop"}}, "text": "x", "show": "after"}}]}}"#),
        Some("notes[0].show"),
        r#"must be one of "step", "before"; found "after""#,
    );
}

/// A note whose step the run never takes is refused with the note's field
/// and line:column, through the library and the binary (exit 2); one whose
/// step is there goes to the first frame of that step, and follows it when
/// an edit moves it.
#[test]
fn a_note_goes_to_its_step_or_is_refused() {
    use treestep::run;
    let json = format!(
        "{{{NOTES_BSP},\n \"notes\": [\n  {{\"at\": {{\"op\": \"pop\", \"node\": \"B\"}}, \"text\": \"B comes out.\"}},\n  {{\"at\": {{\"op\": \"pop\", \"node\": \"Z\"}}, \"text\": \"never\"}}\n ]}}"
    );
    let l = parse(&json, "notes.json").unwrap();
    let o = run::run(&l);
    let e = run::place_notes(&l, &o, "notes.json").unwrap_err();
    assert_eq!(e.field.as_deref(), Some("notes[1].at"), "{e}");
    assert_eq!(e.position, Some((4, 4)), "{e}");
    assert!(e.message.contains("no `pop` step has node \"Z\""), "{e}");
    let file = common::Scratch::file("notes", "notes.json", &json);
    let out = Command::new(env!("CARGO_BIN_EXE_treestep"))
        .arg("check")
        .arg(&file)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("notes.json:4:4: field `notes[1].at`"), "{err}");
    let bad_op = json.replace("\"op\": \"pop\", \"node\": \"Z\"", "\"op\": \"popp\"");
    let l2 = parse(&bad_op, "notes.json").unwrap();
    let e = run::place_notes(&l2, &run::run(&l2), "notes.json").unwrap_err();
    assert!(
        e.message
            .contains("a bsp lesson has no `popp` step; its steps are candidate, split, "),
        "{e}"
    );

    // The first note alone: on the frame whose step pops B, found here by
    // reading the trace.
    let one = json.replace(
        ",\n  {\"at\": {\"op\": \"pop\", \"node\": \"Z\"}, \"text\": \"never\"}",
        "",
    );
    for eye in ["[6, 1]", "[6, 9]"] {
        let l = parse(&one.replace("[6, 1]", eye), "notes.json").unwrap();
        let o = run::run(&l);
        let trace: serde_json::Value = serde_json::from_str(&run::trace_text(&l, &o)).unwrap();
        let steps = trace["steps"].as_array().unwrap();
        let k = steps.iter().position(|s| s["op"] == "pop" && s["node"] == "B").unwrap();
        let placed = run::place_notes(&l, &o, "notes.json").unwrap();
        assert_eq!(placed, vec![(k + 1, "B comes out.".to_string())], "eye {eye}");
        let mut f = treestep::render::Frames::new(&l, &o);
        f.seek(k + 1);
        assert_eq!(f.note(), Some("B comes out."));
        f.seek(k);
        assert_eq!(f.note(), None);
        // A lesson written back out keeps its notes.
        let again = parse(&serde_json::to_string(&l).unwrap(), "again.json").unwrap();
        assert_eq!(again.notes.len(), 1);
        assert_eq!(again.notes[0].at, l.notes[0].at);
    }
}

/// The new AABB fields refuse a wrong value at the field: a select that is
/// neither way, a slabs flag that is not true or false.
#[test]
fn a_bad_select_or_slabs_value_is_an_error_at_its_field() {
    const SHAPES: &str = r#""title": "t", "kind": "aabb", "ray": {"origin": [0, 0], "dir": [1, 0]}, "shapes": [{"name": "A", "polygon": [[0, 0], [1, 0], [0, 1]]}]"#;
    expect(
        &format!(r#"{{{SHAPES}, "build": {{"select": "bubble"}}}}"#),
        Some("build.select"),
        "must be one of \"quickselect\", \"sort\"; found \"bubble\"",
    );
    expect(
        &format!(r#"{{{SHAPES}, "slabs": 3}}"#),
        Some("slabs"),
        "takes true or false; found 3",
    );
}

/// A bound belongs to the ray tracer loop: with a tree search it is refused
/// at the field, and a bound that is neither kind is refused too.
#[test]
fn a_bound_needs_the_ray_tracer_loop_and_a_known_kind() {
    const SHAPES: &str = r#""title": "t", "kind": "aabb", "ray": {"origin": [0, 0], "dir": [1, 0]}, "shapes": [{"name": "A", "polygon": [[0, 0], [1, 0], [0, 1]]}]"#;
    expect(
        &format!(r#"{{{SHAPES}, "bound": "circle"}}"#),
        Some("bound"),
        "needs \"search\": \"brute_force\"",
    );
    expect(
        &format!(r#"{{{SHAPES}, "search": "brute_force", "bound": "sphere"}}"#),
        Some("bound"),
        "must be one of \"none\", \"circle\", \"box\"; found \"sphere\"",
    );
}

/// A collide lesson asks which shapes collide instead of casting a ray: not
/// both, and none of a ray's options.
#[test]
fn collide_takes_the_place_of_the_ray() {
    const SHAPES: &str =
        r#""title": "t", "kind": "aabb", "shapes": [{"name": "A", "polygon": [[0, 0], [1, 0], [0, 1]]}]"#;
    const RAY: &str = r#""ray": {"origin": [0, 0], "dir": [1, 0]}"#;
    expect(
        &format!(r#"{{{SHAPES}, {RAY}, "collide": "pairs"}}"#),
        Some("collide"),
        "not more",
    );
    expect(&format!(r#"{{{SHAPES}}}"#), Some("ray"), "needs a `ray`");
    expect(
        &format!(r#"{{{SHAPES}, "collide": "triples"}}"#),
        Some("collide"),
        "unknown variant `triples`",
    );
    for (field, json) in [
        ("search", r#""search": "brute_force""#),
        ("slabs", r#""slabs": true"#),
        ("cull", r#""cull": "at_push""#),
    ] {
        expect(
            &format!(r#"{{{SHAPES}, "collide": "pairs", {json}}}"#),
            Some(field),
            "a ray's",
        );
    }
    let ok = format!(r#"{{{SHAPES}, "collide": "pairs", "boxes": "transform_box"}}"#);
    assert!(treestep::lesson::parse(&ok, "ok.json").is_ok());
}

/// A camera's fields are checked at the camera: a zero look, a field of
/// view out of range, too many or no pixels; a camera takes the place of
/// the ray, with no slabs; and the loop over a huge image is refused before
/// it starts.
#[test]
fn a_camera_is_checked_at_its_fields() {
    const SHAPES: &str =
        r#""title": "t", "kind": "aabb", "shapes": [{"name": "A", "polygon": [[0, 0], [1, 0], [0, 1]]}]"#;
    let cam = |body: &str| format!(r#"{{{SHAPES}, "camera": {{{body}}}}}"#);
    expect(
        &cam(r#""eye": [0, 0], "look": [0, 0], "fov_deg": 60, "pixels": 8"#),
        Some("camera"),
        "`look` direction must not be zero",
    );
    expect(
        &cam(r#""eye": [0, 0], "look": [1, 0], "fov_deg": 200, "pixels": 8"#),
        Some("camera"),
        "`fov_deg` must be from 0.01 to 179",
    );
    expect(
        &cam(r#""eye": [0, 0], "look": [1, 0], "fov_deg": 60, "pixels": 0"#),
        Some("camera"),
        "`pixels` must be from 1 to 4096",
    );
    expect(
        &cam(r#""eye": [0, 0], "look": [1, 0], "fov_deg": 60, "pixels": 5000"#),
        Some("camera"),
        "`pixels` must be from 1 to 4096",
    );
    expect(
        &cam(r#""eye": [0, 0], "look": [1, 0], "fov_deg": 60, "pixels": 8, "zoom": 2"#),
        Some("camera.zoom"),
        "unknown field; this object takes",
    );
    let both = format!(
        r#"{{{SHAPES}, "ray": {{"origin": [0, 0], "dir": [1, 0]}}, "camera": {{"eye": [0, 0], "look": [1, 0], "fov_deg": 60, "pixels": 8}}}}"#
    );
    expect(&both, Some("camera"), "not more");
    let slabs = format!(
        r#"{{{SHAPES}, "slabs": true, "camera": {{"eye": [0, 0], "look": [1, 0], "fov_deg": 60, "pixels": 8}}}}"#
    );
    expect(&slabs, Some("slabs"), "a camera casts a ray per pixel");
    // 4096 pixels against 30,000 shapes by the loop: refused by its size.
    let shapes: Vec<String> = (0..30_000)
        .map(|i| format!(r#"{{"name": "S{i}", "polygon": [[{i}, 0], [{i}.5, 0], [{i}, 1]]}}"#))
        .collect();
    let big = format!(
        r#"{{"title": "t", "kind": "aabb", "search": "brute_force", "shapes": [{}], "camera": {{"eye": [0, -5], "look": [0, 1], "fov_deg": 90, "pixels": 4096}}}}"#,
        shapes.join(",")
    );
    let l = treestep::lesson::parse(&big, "big.json").expect("a valid lesson");
    let e = treestep::run::try_run(&l, treestep::run::Budget::default()).expect_err("refused by its size");
    assert_eq!(e.field, "camera", "{e}");
    assert!(e.message.contains("every pixel"), "{e}");
}

/// A grid holds only shapes inside its bounds, refused at the shape with
/// its line:column; and shapes whose boxes cover more cells than the step
/// limit are refused by their size before any work.
#[test]
fn a_grids_shapes_lie_inside_it_and_fit_the_limit() {
    const RAY: &str = r#""ray": {"origin": [0, 0], "dir": [1, 1]}"#;
    expect(
        &format!(
            r#"{{{GRID}, {RAY}, "shapes": [{{"name": "In", "polygon": [[1, 1], [2, 1], [1, 2]]}}, {{"name": "Out", "polygon": [[3, 3], [5, 3], [3, 5]]}}]}}"#
        ),
        Some("shapes[1]"),
        "reaches outside the grid's bounds",
    );
    let big = r#"{"title": "t", "kind": "grid", "bounds": {"min": [0, 0], "max": [4, 4]}, "cells": [4096, 4096], "ray": {"origin": [0, 0], "dir": [1, 1]}, "shapes": [{"name": "All", "polygon": [[0, 0], [4, 0], [4, 4], [0, 4]]}]}"#;
    let l = treestep::lesson::parse(big, "big.json").expect("a valid lesson");
    let budget = treestep::run::Budget { max_steps: 1_000_000 };
    let e = treestep::run::try_run(&l, budget).expect_err("refused by its size");
    assert_eq!(e.field, "shapes", "{e}");
    assert!(e.message.contains("16777216 cells"), "{e}");
}

/// `show_steps` names steps of the lesson's kind, at least one.
#[test]
fn show_steps_names_the_kinds_steps() {
    expect(
        &format!(r#"{{{GRID}, "ray": {{"origin": [0, 0], "dir": [1, 1]}}, "show_steps": ["split"]}}"#),
        Some("show_steps"),
        "`split` is not a step of this lesson's kind; its steps are visit, exit",
    );
    expect(
        &format!(r#"{{{GRID}, "ray": {{"origin": [0, 0], "dir": [1, 1]}}, "show_steps": []}}"#),
        Some("show_steps"),
        "names no step",
    );
    expect(
        &format!(r#"{{{GRID}, "ray": {{"origin": [0, 0], "dir": [1, 1]}}, "show_steps": "visit"}}"#),
        Some("show_steps"),
        "takes a list; found \"visit\"",
    );
}

/// One bad lesson per kind of field, through the binary: one line under
/// 200 characters with the file, line:column, the field, what it takes in
/// the format's words and what was found (issue 32, items 12 to 16).
#[test]
fn each_kind_of_field_is_explained_in_one_short_line() {
    let quad = r#""title": "t", "kind": "quadtree", "bounds": {"min": [0, 0], "max": [4, 4]}, "points": [], "query": {"locate": [1, 1]}"#;
    let long = "y".repeat(300);
    let cases: Vec<(String, &str, Vec<&str>)> = vec![
        // An enum given a number, a list, an object, null and a bad name.
        (
            format!(r#"{{{BSP}, "segments": [], "order": 3}}"#),
            "1:71: field `order`",
            vec!["must be one of \"back_to_front\", \"front_to_back\"", "found 3"],
        ),
        (
            format!(r#"{{{BSP}, "segments": [], "splitter": {{"rule": [1, 2]}}}}"#),
            "field `splitter.rule`",
            vec!["must be one of \"first\", \"random\", \"least_splits\"", "found [1,2]"],
        ),
        (
            r#"{"title": "t", "kind": {}}"#.to_string(),
            "1:24: field `kind`",
            vec!["must be one of \"bsp\", \"aabb\", \"quadtree\", \"grid\"", "found {}"],
        ),
        (
            format!(r#"{{{BSP}, "segments": [], "order": "sideways"}}"#),
            "field `order`",
            vec!["must be one of", "found \"sideways\""],
        ),
        // Numbers with a documented range.
        (
            format!(r#"{{{quad}, "capacity": true}}"#),
            "field `capacity`",
            vec!["takes a whole number from 1 to 1000000", "found true"],
        ),
        (
            format!(r#"{{{quad}, "max_depth": "deep"}}"#),
            "field `max_depth`",
            vec!["takes a whole number from 0 to 16", "found \"deep\""],
        ),
        (
            r#"{"title": "t", "kind": "grid", "bounds": {"min": [0, 0], "max": [4, 4]}, "cells": [4, -1], "ray": {"origin": [0, 0], "dir": [1, 1]}}"#.to_string(),
            "field `cells[1]`",
            vec!["takes a whole number of cells from 1 to 4096", "found -1"],
        ),
        (
            format!(r#"{{{BSP}, "segments": [], "splitter": {{"rule": "random", "seed": 1.5}}}}"#),
            "field `splitter.seed`",
            vec!["takes a whole number, 0 or more", "found 1.5"],
        ),
        // A list, an object and a string given the wrong thing.
        (
            format!(r#"{{{BSP}, "segments": {{}}}}"#),
            "field `segments`",
            vec!["takes a list; found an object"],
        ),
        (
            format!(r#"{{{GRID}, "ray": "east"}}"#),
            "field `ray`",
            vec!["takes an object; found \"east\""],
        ),
        (
            format!(r#"{{{BSP}, "segments": [], "intro": 5}}"#),
            "field `intro`",
            vec!["takes a string; found 5"],
        ),
        // A long value is cut; a line separator in a name is escaped.
        (
            format!(r#"{{"title": "t", "kind": "bsp", "segments": [], "eye": "{long}"}}"#),
            "field `eye`",
            vec!["takes a point [x, y] of two numbers; found \"yyyy", "…"],
        ),
        (
            format!("{{{BSP}, \"segments\": [], \"order\": \"a\u{2028}b\u{2029}\"}}"),
            "field `order`",
            vec!["found \"a\\u{2028}b\\u{2029}\""],
        ),
    ];
    let banned = [
        "sequence",
        "map,",
        "expected value",
        "18446744073709551615",
        "4294967295",
        "u64",
        "u32",
    ];
    for (json, place, words) in &cases {
        let p = temp_lesson("field.json", json);
        let (code, _, err) = treestep(&["check", p.to_str().unwrap()]);
        assert_eq!(code, 2, "{json}");
        assert_eq!(err.lines().count(), 1, "one line: {err:?}");
        let line = err.trim_end();
        assert!(
            line.chars().count() < 200,
            "{} characters: {line}",
            line.chars().count()
        );
        assert!(
            line.contains("field.json:") && line.contains(place),
            "{line} should hold {place}"
        );
        for w in words {
            assert!(line.contains(w), "{line} should say {w:?}");
        }
        for b in banned {
            assert!(!line.contains(b), "{line} says {b:?}");
        }
    }
}
