//! Nothing undefined: a lesson whose numbers would overflow or vanish is
//! refused at load with its field named, so every trace, frame and SVG of a
//! lesson that loads holds finite numbers.

mod common;

use proptest::prelude::*;
use serde_json::Value;
use treestep::render::{svg, Frames, Style, ThemeName};

fn style() -> Style {
    Style {
        width: 640,
        height: 360,
        theme: ThemeName::Light.theme(),
        hot: None,
        pin: None,
        split: Default::default(),
        min_scale: 0.0,
        preset: Default::default(),
        panels: None,
        notes: false,
    }
}

/// `depth` (at most 60, within serde's nesting limit) groups, one inside the other, each scaled by `scale`, around a
/// triangle, with a ray of direction `dir`.
fn nested(depth: usize, scale: f64, dir: [f64; 2]) -> String {
    let mut node = r#"{"name": "leaf", "polygon": [[0, 0], [1, 0], [0, 1]]}"#.to_string();
    for i in 0..depth {
        node = format!(r#"{{"name": "g{i}", "transform": {{"scale": [{scale:e}, {scale:e}]}}, "children": [{node}]}}"#);
    }
    format!(
        r#"{{"title": "t", "kind": "aabb", "root": {node}, "ray": {{"origin": [-1, 0.25], "dir": [{:e}, {:e}]}}}}"#,
        dir[0], dir[1]
    )
}

#[test]
fn scales_that_multiply_past_the_limit_are_refused_with_the_node_named() {
    let e = treestep::lesson::parse(&nested(26, 1e6, [1.0, 0.0]), "deep.json").unwrap_err();
    let field = e.field.as_deref().unwrap();
    assert!(
        field.starts_with("root.children[0]") && field.ends_with(".transform.scale"),
        "{e}"
    );
    assert!(e.message.contains("multiply"), "{e}");
    assert!(e.position.is_some(), "{e}");
    // Shrinking is refused as well as growing.
    assert!(treestep::lesson::parse(&nested(26, 1e-3, [1.0, 0.0]), "d.json").is_err());
    // A deep hierarchy of moderate scales loads.
    assert!(treestep::lesson::parse(&nested(12, 2.0, [1.0, 0.0]), "d.json").is_ok());
}

#[test]
fn a_ray_direction_too_short_to_normalise_is_refused() {
    let e = treestep::lesson::parse(&nested(1, 1.0, [5e-324, 0.0]), "ray.json").unwrap_err();
    assert_eq!(e.field.as_deref(), Some("ray"), "{e}");
    assert!(e.message.contains("too short"), "{e}");
    assert!(e.position.is_some(), "{e}");
}

/// Every number the contract promises is a number: no null where a hit's
/// `t` or a box's area belongs, and no NaN or infinity in any SVG.
fn assert_finite(trace: &Value, svg_text: &str, what: &str) {
    fn walk(v: &Value, what: &str) {
        match v {
            Value::Object(m) => {
                let op = m.get("op").and_then(Value::as_str);
                let hit = m.get("hit").and_then(Value::as_bool) == Some(true);
                if (op == Some("test_shape") && hit) || op == Some("closest") {
                    assert!(m.get("t").is_some_and(Value::is_number), "{what}: {v}");
                }
                for k in ["t0", "t1", "refit_area", "area", "slop"] {
                    if let Some(x) = m.get(k) {
                        assert!(x.is_number(), "{what}: {k} in {v}");
                    }
                }
                m.values().for_each(|x| walk(x, what));
            }
            Value::Array(a) => a.iter().for_each(|x| walk(x, what)),
            _ => {}
        }
    }
    walk(trace, what);
    for bad in ["NaN", "inf"] {
        assert!(!svg_text.contains(bad), "{what}: {bad} in the SVG");
    }
}

thread_local! {
    /// Lessons loaded, plus a million per lesson refused.
    static LOADED: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
}

#[test]
fn the_random_lessons_are_both_loaded_and_refused() {
    every_lesson_that_loads_has_finite_numbers();
    let n = LOADED.with(|n| n.get());
    let (refused, loaded) = (n / 1_000_000, n % 1_000_000);
    assert!(loaded >= 10 && refused >= 10, "{loaded} loaded, {refused} refused");
}

proptest! {
    #![proptest_config(common::seeded(11, 64))]

    /// Random hierarchies of random scales and random rays: each is refused,
    /// or every number in its trace and its first and last frames is finite.
    #[test]
    fn every_lesson_that_loads_has_finite_numbers(
        depth in 1usize..60,
        exp in prop_oneof![-0.5f64..0.5, -6.0f64..6.0],
        dx in prop_oneof![-5.0f64..3.0, -330.0f64..3.0],
        dy in prop_oneof![-5.0f64..3.0, -330.0f64..3.0],
    ) {
        let scale = 10f64.powf(exp);
        let dir = [10f64.powf(dx), -(10f64.powf(dy))];
        let json = nested(depth, scale, dir);
        let Ok(l) = treestep::lesson::parse(&json, "random.json") else {
            LOADED.with(|n| n.set(n.get() + 1_000_000));
            return Ok(());
        };
        LOADED.with(|n| n.set(n.get() + 1));
        let o = treestep::run::run(&l);
        let trace: Value = serde_json::from_str(&treestep::run::trace_text(&l, &o)).unwrap();
        let mut f = Frames::new(&l, &o);
        let last = f.len() - 1;
        for k in [0, last / 2, last] {
            f.seek(k);
            let text = svg::render(&f.draw(&style()));
            assert_finite(&trace, &text, &format!("depth {depth}, scale {scale:e}, dir {dir:?}, frame {k}"));
        }
    }
}
