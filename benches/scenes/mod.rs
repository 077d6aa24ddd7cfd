//! Large lessons made from a fixed seed, for the benchmarks: the sizes a
//! student reaches by adding elements for a minute, or a lecturer by pasting
//! a real scene.

#![allow(dead_code)]

use treestep::lesson::Lesson;
use treestep::rng::SplitMix64;

fn parse(json: &str) -> Lesson {
    treestep::lesson::parse(json, "bench").expect("a bench scene is a valid lesson")
}

/// `n` short random segments in a 1000 × 1000 square, random splitters.
pub fn bsp(n: usize, seed: u64) -> Lesson {
    let mut r = SplitMix64::new(seed);
    let segs: Vec<String> = (0..n)
        .map(|i| {
            let (x, y) = (r.unit() * 1000.0, r.unit() * 1000.0);
            let a = r.unit() * std::f64::consts::TAU;
            format!(
                r#"{{"name": "S{i}", "a": [{x}, {y}], "b": [{}, {}]}}"#,
                x + 20.0 * a.cos(),
                y + 20.0 * a.sin()
            )
        })
        .collect();
    parse(&format!(
        r#"{{"title": "{n} segments", "kind": "bsp", "segments": [{}], "eye": [500, 500], "splitter": {{"rule": "random", "seed": 1}}}}"#,
        segs.join(",")
    ))
}

/// `n` small turned squares and triangles scattered over a square, in an
/// AABB tree by median split, with a ray across.
pub fn aabb(n: usize, seed: u64) -> Lesson {
    let mut r = SplitMix64::new(seed);
    let side = (n as f64).sqrt() * 4.0;
    let shapes: Vec<String> = (0..n)
        .map(|i| {
            let poly = if i % 2 == 0 {
                "[[-1, -1], [1, -1], [1, 1], [-1, 1]]"
            } else {
                "[[-1, -1], [1, -1], [0, 1]]"
            };
            format!(
                r#"{{"name": "N{i}", "polygon": {poly}, "transform": {{"translate": [{}, {}], "rotate_deg": {}, "scale": [0.8, 0.8]}}}}"#,
                r.unit() * side,
                r.unit() * side,
                (r.unit() * 360.0).round()
            )
        })
        .collect();
    parse(&format!(
        r#"{{"title": "{n} shapes", "kind": "aabb", "shapes": [{}], "build": {{"split": "alternate"}}, "ray": {{"origin": [-1, 0.5], "dir": [1, 0.61]}}, "search": "tree"}}"#,
        shapes.join(",")
    ))
}

/// `n` random points in a point quadtree of capacity 4, with a range query
/// over the middle quarter of the square.
pub fn points(n: usize, seed: u64) -> Lesson {
    let mut r = SplitMix64::new(seed);
    let pts: Vec<String> = (0..n)
        .map(|i| {
            format!(
                r#"{{"name": "P{i}", "at": [{}, {}]}}"#,
                r.unit() * 1000.0,
                r.unit() * 1000.0
            )
        })
        .collect();
    parse(&format!(
        r#"{{"title": "{n} points", "kind": "quadtree", "bounds": {{"min": [0, 0], "max": [1000, 1000]}}, "capacity": 4, "max_depth": 12, "points": [{}], "query": {{"range": {{"min": [250, 250], "max": [750, 750]}}}}}}"#,
        pts.join(",")
    ))
}
