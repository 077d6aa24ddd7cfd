//! What each fuzz target checks, shared with `tests/fuzz_regressions.rs`,
//! which replays the kept inputs on stable Rust. Every check holds for any
//! input: a lesson loads and runs within a budget with finite output, or is
//! refused with one line; each builder's tree validates; each query agrees
//! with brute force.

// Each fuzz target uses one check.
#![allow(dead_code)]

use arbitrary::{Result, Unstructured};
use treestep::aabb::{AabbTree, BoxMethod, ShapeDesc, SplitAxis};
use treestep::bsp::{BspTree, Order, SplitRule};
use treestep::geom::{Aabb, DAffine2, DVec2, Ray, Segment};
use treestep::grid::UniformGrid;
use treestep::quadtree::PointQuadtree;
use treestep::trace::NoTrace;

/// Small enough to keep every input fast.
const BUDGET: treestep::run::Budget = treestep::run::Budget { max_steps: 200_000 };

/// What became of a lesson input.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fate {
    Refused,
    TooBig,
    Ran,
}

/// `text` without its quoted parts ("..." and `...`).
fn unquoted(text: &str) -> String {
    let mut out = String::new();
    let mut quote = None;
    for c in text.chars() {
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => {}
            None if c == '"' || c == '`' => quote = Some(c),
            None => out.push(c),
        }
    }
    out
}

/// Lesson text: refused with one line, or run with finite numbers, every
/// push popped, and its first and last frames drawn.
pub fn lesson(data: &[u8]) -> Fate {
    let Ok(text) = std::str::from_utf8(data) else {
        return Fate::Refused;
    };
    let lesson = match treestep::lesson::parse(text, "fuzz.json") {
        Ok(l) => l,
        Err(e) => {
            let line = e.to_string();
            assert!(!line.contains('\n') && !line.contains('\u{1b}'), "{line:?}");
            // One short line in the format's words (issue 32, items 12-16).
            assert!(
                line.chars().count() < 200,
                "{} characters: {line}",
                line.chars().count()
            );
            for c in ['\u{2028}', '\u{2029}', '\u{85}', '\u{202e}'] {
                assert!(!line.contains(c), "{line:?}");
            }
            // serde's words, outside what the lesson itself said (its keys
            // and quoted values may say anything).
            let said = unquoted(&treestep::lesson::tidy(&e.message));
            for w in [
                "sequence",
                " map",
                "expected value",
                "to 18446744073709551615",
                "to 4294967295",
            ] {
                assert!(!said.contains(w), "says {w:?}: {line}");
            }
            // Where a field is named, its place is given.
            assert!(e.field.is_none() || e.position.is_some(), "no line:column: {line}");
            return Fate::Refused;
        }
    };
    let Ok(outcome) = treestep::run::try_run(&lesson, BUDGET) else {
        return Fate::TooBig;
    };
    let trace = treestep::run::trace_text(&lesson, &outcome);
    let v: serde_json::Value = serde_json::from_str(&trace).expect("the trace is JSON");
    let mut depth = 0i64;
    for s in v["steps"].as_array().into_iter().flatten() {
        match s["op"].as_str() {
            Some("push") => depth += 1,
            Some("pop") => depth -= 1,
            _ => {}
        }
        assert!(depth >= 0, "a pop before its push");
    }
    assert_eq!(depth, 0, "every push has its pop");
    let mut f = treestep::render::Frames::new(&lesson, &outcome);
    let style = treestep::render::Style {
        width: 480,
        height: 270,
        theme: treestep::render::ThemeName::Light.theme(),
        hot: None,
        pin: None,
        split: Default::default(),
        min_scale: 0.0,
        preset: Default::default(),
        panels: None,
        notes: true,
    };
    for k in [0, f.len() - 1] {
        f.seek(k);
        let svg = treestep::render::svg::render(&f.draw(&style));
        let doc = roxmltree::Document::parse(&svg).expect("the SVG is XML");
        for node in doc.descendants() {
            for a in node.attributes() {
                let v = a.value();
                assert!(
                    !v.contains("NaN") && !v.contains("inf"),
                    "{}=\"{v}\" in frame {k}",
                    a.name()
                );
            }
        }
    }
    Fate::Ran
}

/// A coordinate: often a small integer, so that points coincide and lines
/// are parallel, otherwise any finite number the lesson format accepts.
fn coord(u: &mut Unstructured) -> Result<f64> {
    Ok(if u.ratio(3, 4)? {
        u.int_in_range(-8i8..=8)? as f64
    } else {
        let v = f64::from_bits(u.arbitrary()?);
        if v.is_finite() {
            v.clamp(-1e9, 1e9)
        } else {
            0.5
        }
    })
}

fn point(u: &mut Unstructured) -> Result<DVec2> {
    Ok(DVec2::new(coord(u)?, coord(u)?))
}

/// Segments: the tree validates, and the painter's order paints every final
/// fragment once, from any eye, both ways.
pub fn bsp(u: &mut Unstructured) -> Result<()> {
    let n = u.int_in_range(0..=40)?;
    let segs: Vec<(String, Segment)> = (0..n)
        .map(|i| Ok((format!("S{i}"), Segment::new(point(u)?, point(u)?))))
        .collect::<Result<_>>()?;
    let rule = match u.int_in_range(0..=2)? {
        0 => SplitRule::First,
        1 => SplitRule::Random { seed: u.arbitrary()? },
        _ => SplitRule::LeastSplits,
    };
    let tree = BspTree::build(segs, rule);
    tree.validate().expect("the BSP tree validates");
    let mut finals: Vec<u32> = tree.final_fragments().map(|f| f.0).collect();
    finals.sort_unstable();
    let eye = point(u)?;
    for order in [Order::BackToFront, Order::FrontToBack] {
        let mut got: Vec<u32> = tree.paint_order(eye, order).iter().map(|f| f.0).collect();
        got.sort_unstable();
        assert_eq!(got, finals, "every final fragment painted once");
    }
    Ok(())
}

/// Shapes in a median-split tree: it validates, and the closest hit of a ray
/// is the brute-force loop's.
pub fn aabb(u: &mut Unstructured) -> Result<()> {
    let n = u.int_in_range(1..=30)?;
    let shapes: Vec<ShapeDesc> = (0..n)
        .map(|i| {
            let k = u.int_in_range(3..=6)?;
            let polygon = (0..k).map(|_| point(u)).collect::<Result<_>>()?;
            let angle = u.int_in_range(-180i16..=180)? as f64;
            let s = u.int_in_range(1u8..=40)? as f64 / 10.0;
            let xf = DAffine2::from_scale_angle_translation(DVec2::splat(s), angle.to_radians(), point(u)?);
            Ok(ShapeDesc {
                name: format!("N{i}"),
                polygon,
                xf,
            })
        })
        .collect::<Result<_>>()?;
    let axis = if u.arbitrary()? {
        SplitAxis::Alternate
    } else {
        SplitAxis::LongestAxis
    };
    let method = if u.arbitrary()? {
        BoxMethod::Refit
    } else {
        BoxMethod::TransformBox
    };
    let tree = AabbTree::build_median(&shapes, axis, method);
    tree.validate().expect("the AABB tree validates");
    let dir = point(u)?;
    if dir.length() < 1e-6 {
        return Ok(());
    }
    let ray = Ray::new(point(u)?, dir);
    // Rounding decides a ray that only grazes a shape (along an edge,
    // through a vertex, from a start on the outline), and it rounds
    // differently in the world frame (brute force) and the shape's own frame
    // (the tree). So a ray on which the two differ must be such a ray: moved
    // a little to either side, the two agree. A tree that loses real hits
    // loses them on the moved rays too.
    let agree = |ray: &Ray| {
        let (hit, _) = tree.cast_ray(ray);
        let (brute, _) = tree.cast_ray_brute(ray, &mut NoTrace);
        match (hit, brute) {
            (None, None) => true,
            (Some(a), Some(b)) => (a.t - b.t).abs() <= 1e-9 * (1.0 + b.t.abs()),
            _ => false,
        }
    };
    if !agree(&ray) {
        let size = shapes
            .iter()
            .flat_map(|s| s.polygon.iter().map(|&p| s.xf.transform_point2(p).abs().max_element()))
            .fold(ray.origin.abs().max_element(), f64::max);
        let side = ray.dir.perp().normalize() * 1e-7 * (1.0 + size);
        for d in [side, -side] {
            let moved = Ray::new(ray.origin + d, ray.dir);
            assert!(
                agree(&moved),
                "the tree and brute force differ on {ray:?} and on it moved by {d}: {:?} against {:?}",
                tree.cast_ray(&moved).0,
                tree.cast_ray_brute(&moved, &mut NoTrace).0
            );
        }
    }
    Ok(())
}

/// Points in a quadtree: it validates, and range, nearest and locate agree
/// with brute force.
pub fn quadtree(u: &mut Unstructured) -> Result<()> {
    let bounds = Aabb::new(DVec2::splat(-10.0), DVec2::splat(10.0));
    let n = u.int_in_range(0..=200)?;
    let pts: Vec<DVec2> = (0..n)
        .map(|_| Ok(point(u)?.clamp(bounds.min, bounds.max)))
        .collect::<Result<_>>()?;
    let capacity = u.int_in_range(1..=8)?;
    let depth = u.int_in_range(0..=12)?;
    let tree = PointQuadtree::build(bounds, pts.clone(), capacity, depth);
    tree.validate().expect("the quadtree validates");
    let (a, b) = (point(u)?, point(u)?);
    let rect = Aabb::new(a.min(b), a.max(b));
    let mut got = tree.locate_in_rect(&rect);
    got.sort_unstable();
    let want: Vec<u32> = (0..pts.len() as u32)
        .filter(|&i| rect.contains(pts[i as usize]))
        .collect();
    assert_eq!(got, want, "range query");
    let q = point(u)?;
    let best = pts.iter().map(|p| p.distance(q)).fold(f64::INFINITY, f64::min);
    match tree.nearest(q) {
        Some((i, d)) => {
            assert!((d - best).abs() <= 1e-9 * (1.0 + best), "nearest {d} against {best}");
            assert!((pts[i as usize].distance(q) - d).abs() <= 1e-9 * (1.0 + d));
        }
        None => assert!(pts.is_empty(), "no nearest among {} points", pts.len()),
    }
    if let Some(l) = tree.locate(q) {
        assert!(l.points.iter().all(|&i| (i as usize) < pts.len()));
    }
    Ok(())
}

/// A ray through a uniform grid: every cell it lists is one the ray passes
/// through, each next to the last, never twice.
pub fn grid(u: &mut Unstructured) -> Result<()> {
    let (nx, ny) = (u.int_in_range(1..=64)?, u.int_in_range(1..=64)?);
    let (a, b) = (point(u)?, point(u)?);
    let (min, max) = (a.min(b), a.max(b));
    if max.x - min.x < 1e-3 || max.y - min.y < 1e-3 {
        return Ok(());
    }
    let grid = UniformGrid::new(Aabb::new(min, max), nx, ny);
    let dir = point(u)?;
    if dir.length() < 1e-6 {
        return Ok(());
    }
    let ray = Ray::new(point(u)?, dir);
    let mut cells = Vec::new();
    grid.cast_ray_into(&ray, &mut cells, &mut NoTrace);
    let mut seen = std::collections::HashSet::new();
    for (k, &[i, j]) in cells.iter().enumerate() {
        assert!(i < nx && j < ny, "cell {i},{j} outside {nx}x{ny}");
        assert!(seen.insert((i, j)), "cell {i},{j} twice");
        let bx = grid.cell_box(i, j);
        let grown = Aabb::new(bx.min - bx.size() * 1e-6, bx.max + bx.size() * 1e-6);
        assert!(
            ray.hit_box(&grown, f64::INFINITY).is_some(),
            "the ray misses cell {i},{j}"
        );
        if k > 0 {
            let [pi, pj] = cells[k - 1];
            let step = (i as i64 - pi as i64).abs() + (j as i64 - pj as i64).abs();
            assert!(step == 1 || step == 2, "cell {i},{j} does not touch {pi},{pj}");
        }
    }
    Ok(())
}
