//! Every shipped lesson: it loads, its trace keeps the stack discipline of the
//! contract, its output is deterministic, and its trace matches the snapshot
//! (`INSTA_UPDATE=always cargo test` rewrites the snapshots after a deliberate
//! change; review the diff).

use serde_json::Value;
use std::collections::HashSet;
use treestep::lessons::BUILTIN;
use treestep::render::{svg, Frames, Style, ThemeName};
use treestep::run::{run, trace_text, Outcome};

fn style(width: u32, height: u32) -> Style {
    Style {
        width,
        height,
        theme: ThemeName::Light.theme(),
        hot: None,
        split: Default::default(),
        min_scale: 0.0,
        preset: Default::default(),
        panels: None,
        notes: false,
        pin: None,
    }
}

fn traced(name: &str, json: &str) -> (Value, String, Outcome) {
    let lesson = treestep::lesson::parse(json, name).unwrap_or_else(|e| panic!("{e}"));
    assert!(!lesson.intro.is_empty(), "{name} has an intro");
    let outcome = run(&lesson);
    let text = trace_text(&lesson, &outcome);
    (serde_json::from_str(&text).unwrap(), text, outcome)
}

#[test]
fn there_are_shipped_lessons_for_every_structure_and_the_files_match_the_binary() {
    let kinds: HashSet<String> = BUILTIN
        .iter()
        .map(|(n, j)| traced(n, j).0["kind"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(kinds.len(), 4);
    assert!(BUILTIN.len() >= 10);
    for (name, json) in BUILTIN {
        let on_disk = std::fs::read_to_string(format!("lessons/{name}.json")).unwrap();
        assert_eq!(&on_disk, json);
    }
    let mut files: Vec<_> = std::fs::read_dir("lessons")
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    files.sort();
    assert_eq!(files.len(), BUILTIN.len(), "every lesson file is built in");
}

#[test]
fn every_push_is_matched_by_a_pop_in_stack_order_and_bsp_emits_are_the_order() {
    for (name, json) in BUILTIN {
        let (v, _, _) = traced(name, json);
        let mut stack: Vec<String> = Vec::new();
        for s in v["steps"].as_array().unwrap() {
            let op = s["op"].as_str().expect("every step has an op");
            match op {
                "push" => stack.push(s["node"].as_str().unwrap().to_string()),
                "pop" => assert_eq!(stack.pop().as_deref(), s["node"].as_str(), "{name}: pop out of order"),
                _ => {}
            }
        }
        assert!(stack.is_empty(), "{name}: stack not empty at the end");
        if v["kind"] == "bsp" {
            let emits: Vec<&Value> = v["steps"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|s| s["op"] == "emit")
                .map(|s| &s["frag"])
                .collect();
            let order: Vec<&Value> = v["order"].as_array().unwrap().iter().collect();
            assert_eq!(emits, order, "{name}");
            let mut frags: Vec<&str> = v["fragments"]
                .as_array()
                .unwrap()
                .iter()
                .map(|f| f["name"].as_str().unwrap())
                .collect();
            let mut ord: Vec<&str> = v["order"]
                .as_array()
                .unwrap()
                .iter()
                .map(|f| f.as_str().unwrap())
                .collect();
            frags.sort();
            ord.sort();
            assert_eq!(frags, ord, "{name}: each fragment is emitted exactly once");
        }
    }
}

/// A frame drawn after any path of steps and jumps is the frame drawn by
/// stepping forward from the start: the replay's picture and each
/// structure's own facts undo exactly what they did.
#[test]
fn any_frame_can_be_rebuilt_by_stepping_and_seeking() {
    let style = style(960, 540);
    for (name, json) in BUILTIN {
        let (_, _, outcome) = traced(name, json);
        let lesson = treestep::lesson::parse(json, name).unwrap();
        let mut forward = Frames::new(&lesson, &outcome);
        let n = forward.len();
        let mut fresh = Vec::with_capacity(n);
        for k in 0..n {
            forward.seek(k);
            assert_eq!(forward.frame(), k);
            fresh.push((svg::render(&forward.draw(&style)), forward.caption()));
        }
        let mut r = Frames::new(&lesson, &outcome);
        let mut rng = treestep::rng::SplitMix64::new(n as u64);
        for _ in 0..60 {
            let k = rng.below(n);
            r.seek(k);
            assert_eq!(r.frame(), k);
            let got = (svg::render(&r.draw(&style)), r.caption());
            assert!(got == fresh[k], "{name}: frame {k} of {n} after a jump differs");
            if k > 0 {
                r.seek(k - 1);
                let got = (svg::render(&r.draw(&style)), r.caption());
                assert!(got == fresh[k - 1], "{name}: frame {} after a step back differs", k - 1);
            }
        }
    }
}

#[test]
fn traces_are_deterministic_and_match_their_snapshots() {
    for (name, json) in BUILTIN {
        let (_, a, _) = traced(name, json);
        let (_, b, _) = traced(name, json);
        assert_eq!(a, b, "{name}: two runs differ");
        insta::assert_snapshot!(*name, a);
    }
}

#[test]
fn a_million_steps_fit_well_under_100_mb() {
    use std::mem::size_of;
    let biggest = [
        size_of::<treestep::bsp::BspStep>(),
        size_of::<treestep::aabb::AabbStep>(),
        size_of::<treestep::quadtree::QuadStep>(),
        size_of::<treestep::quadtree::RegionStep>(),
        size_of::<treestep::grid::GridStep>(),
    ]
    .into_iter()
    .max()
    .unwrap();
    assert!(biggest <= 40, "a step takes {biggest} bytes");
    // And a real recording of over a million steps, with its replay's undo log.
    let segs: Vec<_> = (0..3000)
        .map(|i| {
            let f = i as f64;
            let a = treestep::geom::DVec2::new((f * 7.31) % 100.0, (f * 3.17) % 100.0);
            (
                format!("S{i}"),
                treestep::geom::Segment::new(a, a + treestep::geom::DVec2::new(1.5, (f % 5.0) - 2.0)),
            )
        })
        .collect();
    let mut rec = treestep::trace::Recorder::new();
    let tree = treestep::bsp::BspTree::build_traced(segs, treestep::bsp::SplitRule::First, &mut rec);
    let mut out = Vec::new();
    while rec.steps.len() < 1_000_000 {
        tree.paint_order_into(
            treestep::geom::DVec2::new(50.0, -10.0),
            Default::default(),
            &mut out,
            &mut Default::default(),
            &mut rec,
        );
    }
    let bytes = rec.steps.capacity() * size_of::<treestep::bsp::BspStep>();
    assert!(bytes < 64 << 20, "{} steps take {bytes} bytes", rec.steps.len());
}

/// Re-running an edited lesson reuses the built tree when only the eye, the
/// ray or the query moved; its trace is the trace of running it afresh, for
/// every handle of every shipped lesson moved to seeded random places.
#[test]
fn a_rerun_after_a_drag_traces_as_a_fresh_run() {
    use treestep::app::edit;
    use treestep::geom::{Aabb, DVec2};
    let mut rng = treestep::rng::SplitMix64::new(42);
    let mut reused = 0;
    let style = style(960, 540);
    for (name, json) in BUILTIN {
        let lesson = treestep::lesson::parse(json, name).unwrap();
        let first = run(&lesson);
        let world = Aabb::new(DVec2::splat(-2.0), DVec2::splat(20.0));
        for (h, at) in edit::handles(&lesson, &world) {
            for _ in 0..3 {
                let mut l = lesson.clone();
                let to = at + DVec2::new(rng.unit() - 0.5, rng.unit() - 0.5) * 4.0;
                edit::drag(&mut l, h, to);
                let Ok(l) = edit::checked(&l) else { continue };
                let (fresh, again) = (run(&l), treestep::run::rerun(&l, &first));
                assert_eq!(
                    trace_text(&l, &again),
                    trace_text(&l, &fresh),
                    "{name}: {h:?} moved to {to}"
                );
                // A cursor over the re-run that takes over what the old
                // cursor replayed draws what a fresh cursor draws.
                let mut old = Frames::new(&lesson, &first);
                old.seek(rng.below(old.len()));
                let mut adopted = Frames::new(&l, &again);
                adopted.adopt(old);
                let mut new = Frames::new(&l, &fresh);
                let k = rng.below(new.len());
                adopted.seek(k);
                new.seek(k);
                assert!(
                    svg::render(&adopted.draw(&style)) == svg::render(&new.draw(&style)),
                    "{name}: frame {k} after {h:?} moved"
                );
                reused += 1;
            }
        }
    }
    assert!(reused > 100, "{reused} edits compared");
}

/// The named prunings a lesson may choose: the answer is the same, and the
/// trace shows each box culled at its push, or the nearest search's seed and
/// each item it never queues, every one with a caption saying why.
#[test]
fn a_lesson_that_chooses_a_pruning_traces_and_captions_each_skip() {
    let style = style(1280, 720);
    for (name, key, value, ops, words) in [
        ("aabb-tree-ray", "cull", "at_push", &["cull"][..], "without pushing it"),
        (
            "quadtree-nearest",
            "queue",
            "contenders",
            &["seed", "skip"][..],
            "never queued",
        ),
    ] {
        let json = treestep::lessons::builtin(name).unwrap();
        let mut v: Value = serde_json::from_str(json).unwrap();
        v[key] = Value::from(value);
        let text = serde_json::to_string_pretty(&v).unwrap();
        let plain = treestep::lesson::parse(json, name).unwrap();
        let pruned = treestep::lesson::parse(&text, name).unwrap_or_else(|e| panic!("{e}"));
        let (a, b) = (run(&plain), run(&pruned));
        let (ta, tb): (Value, Value) = (
            serde_json::from_str(&trace_text(&plain, &a)).unwrap(),
            serde_json::from_str(&trace_text(&pruned, &b)).unwrap(),
        );
        for answer in ["hit", "nearest"] {
            assert_eq!(ta.get(answer), tb.get(answer), "{name}: the same {answer}");
        }
        let steps = tb["steps"].as_array().unwrap();
        for op in ops {
            assert!(steps.iter().any(|s| s["op"] == *op), "{name}: no {op} step");
        }
        let queued = |t: &Value| {
            t["steps"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|s| s["op"] == "push" || s["op"] == "enqueue")
                .count()
        };
        assert!(queued(&tb) < queued(&ta), "{name}: less is pushed or queued");
        let mut f = Frames::new(&pruned, &b);
        let mut said = false;
        for k in 0..f.len() {
            f.seek(k);
            said |= f.caption().contains(words);
            assert!(!f.draw(&style).items.is_empty());
        }
        assert!(said, "{name}: a caption says why");
        // The edit round trip keeps the choice.
        let again = treestep::app::edit::checked(&pruned).unwrap();
        assert_eq!(again, pruned);
    }
}

/// Each frame's op is the one the trace JSON gives its step, in every
/// shipped lesson, and is one of the ops its kind lists. The frames show the
/// trace's build steps first and its query steps last (a lesson may leave
/// its build out of the frames, as the ray tracer loop does).
#[test]
fn every_frames_op_is_its_steps_op_in_the_trace() {
    for (name, json) in treestep::lessons::BUILTIN {
        let l = treestep::lesson::parse(json, name).unwrap();
        let o = treestep::run::run(&l);
        let v: serde_json::Value = serde_json::from_str(&treestep::run::trace_text(&l, &o)).unwrap();
        let ops: Vec<&str> = v["steps"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["op"].as_str().unwrap())
            .collect();
        let f = treestep::render::Frames::new(&l, &o);
        let (b, q) = f.phase_lengths();
        assert_eq!(f.len(), b + q + 1, "{name}");
        assert!(b + q <= ops.len(), "{name}");
        assert_eq!(f.op_at(0), None, "{name}: the intro has no step");
        let shown: Vec<&str> = (1..f.len()).map(|i| f.op_at(i).expect("a step")).collect();
        // Every step's frame, then those the lesson shows (and the last).
        let mut every = l.clone();
        every.show_steps.clear();
        let (b, q) = treestep::render::Frames::new(&every, &o).phase_lengths();
        let traced: Vec<&str> = ops[..b].iter().chain(&ops[ops.len() - q..]).copied().collect();
        let n = traced.len();
        let traced: Vec<&str> = traced
            .into_iter()
            .enumerate()
            .filter(|&(i, op)| l.show_steps.is_empty() || i + 1 == n || l.show_steps.iter().any(|s| s == op))
            .map(|(_, op)| op)
            .collect();
        assert_eq!(shown, traced, "{name}");
        assert!(shown.iter().all(|op| f.ops().contains(op)), "{name}");
    }
}
