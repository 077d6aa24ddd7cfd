//! AABB trees: the ray query against brute force on seeded random scenes, flat
//! and hierarchical, by both box methods; and the slides' slop.

mod common;

use common::first_crossing;

use proptest::prelude::*;
use treestep::aabb::{
    AabbStep, AabbTree, BoxMethod, ChildOrder, Cull, RayOptions, RayScratch, SceneNode, Select, ShapeDesc, SplitAxis,
};
use treestep::geom::{trs, Aabb, DAffine2, DVec2, Ray};
use treestep::trace::{Recorder, Replay};

/// Brute force over world polygons: (index, t) of the closest.
fn brute(o: DVec2, d: DVec2, world: &[Vec<DVec2>], max_t: f64) -> Option<(usize, f64)> {
    let mut best: Option<(usize, f64)> = None;
    for (i, p) in world.iter().enumerate() {
        if let Some(t) = first_crossing(o, d, p, max_t) {
            if best.is_none_or(|(_, bt)| t < bt) {
                best = Some((i, t));
            }
        }
    }
    best
}

fn polygon() -> impl Strategy<Value = Vec<DVec2>> {
    prop_oneof![
        Just(vec![DVec2::new(-1., -1.), DVec2::new(1., -1.), DVec2::new(0., 1.)]),
        Just(vec![
            DVec2::new(-1., -1.),
            DVec2::new(1., -1.),
            DVec2::new(1., 1.),
            DVec2::new(-1., 1.)
        ]),
        prop::collection::vec((-2.0..2.0f64, -2.0..2.0f64), 3..7)
            .prop_map(|v| v.into_iter().map(|(x, y)| DVec2::new(x, y)).collect()),
    ]
}

fn transform() -> impl Strategy<Value = DAffine2> {
    (
        -40.0..40.0f64,
        -40.0..40.0f64,
        -180.0..180.0f64,
        0.2..3.0f64,
        0.2..3.0f64,
        any::<bool>(),
    )
        .prop_map(|(x, y, r, sx, sy, flip)| trs(DVec2::new(x, y), r, DVec2::new(if flip { -sx } else { sx }, sy)))
}

fn ray() -> impl Strategy<Value = (DVec2, DVec2, f64)> {
    (
        -60.0..60.0f64,
        -60.0..60.0f64,
        0.0..std::f64::consts::TAU,
        prop_oneof![Just(f64::INFINITY), 1.0..100.0f64],
    )
        .prop_map(|(x, y, a, m)| (DVec2::new(x, y), DVec2::new(a.cos(), a.sin()) * 1.7, m))
}

fn method() -> impl Strategy<Value = BoxMethod> {
    prop_oneof![Just(BoxMethod::Refit), Just(BoxMethod::TransformBox)]
}

fn agree(
    tree: &AabbTree,
    got: Option<treestep::aabb::RayHit>,
    want: Option<(usize, f64)>,
) -> Result<(), TestCaseError> {
    match (got, want) {
        (None, None) => Ok(()),
        (Some(h), Some((_, t))) => {
            prop_assert!(
                (h.t - t).abs() <= 1e-9 * t.max(1.0),
                "t {} against brute force {}",
                h.t,
                t
            );
            let _ = tree;
            Ok(())
        }
        (g, w) => Err(TestCaseError::fail(format!("tree {g:?}, brute force {w:?}"))),
    }
}

/// A random hierarchy, and its polygons in world coordinates (computed here by
/// composing the transforms from the root down).
fn hierarchy() -> impl Strategy<Value = SceneNode> {
    let leaf = (polygon(), transform()).prop_map(|(p, xf)| SceneNode::Shape {
        name: String::new(),
        xf,
        polygon: p,
    });
    leaf.prop_recursive(4, 40, 4, |inner| {
        (
            prop::collection::vec(inner, 0..4),
            transform().prop_map(|m| {
                // Keep nested scenes of a sensible size.
                DAffine2::from_mat2_translation(m.matrix2 * 0.6, m.translation * 0.3)
            }),
        )
            .prop_map(|(children, xf)| SceneNode::Group {
                name: String::new(),
                xf,
                children,
            })
    })
}

fn name_and_flatten(n: &mut SceneNode, m: DAffine2, counter: &mut usize, world: &mut Vec<Vec<DVec2>>) {
    *counter += 1;
    match n {
        SceneNode::Shape { name, xf, polygon } => {
            *name = format!("P{counter}");
            let w = m * *xf;
            world.push(polygon.iter().map(|&p| w.transform_point2(p)).collect());
        }
        SceneNode::Group { name, xf, children } => {
            *name = format!("G{counter}");
            let w = m * *xf;
            for c in children {
                name_and_flatten(c, w, counter, world);
            }
        }
    }
}

/// A tree by either box method, from one scene.
type TreeOf = Box<dyn Fn(BoxMethod) -> AabbTree>;

proptest! {
    #![proptest_config(common::seeded(0xAABB, 300))]

    #[test]
    fn a_tree_over_boxes_is_the_tree_over_their_rectangles(
        boxes in prop::collection::vec((-100.0..100.0f64, -100.0..100.0f64, 0.0..20.0f64, 0.0..20.0f64), 0..60),
        alternate in any::<bool>(),
        m in method(),
    ) {
        let bs: Vec<Aabb> = boxes
            .iter()
            .map(|&(x, y, w, h)| Aabb::new(DVec2::new(x, y), DVec2::new(x + w, y + h)))
            .collect();
        let descs: Vec<ShapeDesc> = bs
            .iter()
            .enumerate()
            .map(|(i, b)| ShapeDesc { name: format!("b{i}"), polygon: b.corners().to_vec(), xf: DAffine2::IDENTITY })
            .collect();
        let rule = if alternate { SplitAxis::Alternate } else { SplitAxis::LongestAxis };
        let tree = AabbTree::build_median_boxes(&bs, rule, m);
        prop_assert_eq!(tree.validate(), Ok(()));
        prop_assert!(tree == AabbTree::build_median(&descs, rule, m), "the same tree, node for node");
    }

    /// A rectangle whose corners run counter-clockwise is tested through its
    /// box, without reading its polygon: the hit is still the polygon's own,
    /// bit for bit (against the ray tracer loop, which reads every polygon),
    /// from whichever corner it starts, and clockwise ones read the polygon.
    #[test]
    fn a_box_outline_gives_its_polygons_own_hit(
        boxes in prop::collection::vec((-50.0..50.0f64, -50.0..50.0f64, 0.0..20.0f64, 0.0..20.0f64, 0..8usize, any::<bool>()), 1..60),
        rays in prop::collection::vec(ray(), 1..8),
        m in method(),
    ) {
        let descs: Vec<ShapeDesc> = boxes.iter().enumerate().map(|(i, &(x, y, w, h, turn, moved))| {
            let (x, y, w, h) = if i % 3 == 0 { (x.round(), y.round(), w.round(), h.round()) } else { (x, y, w, h) };
            let c = Aabb::new(DVec2::new(x, y), DVec2::new(x + w, y + h)).corners();
            let mut polygon: Vec<DVec2> = (0..4).map(|k| c[(k + turn) % 4]).collect();
            if turn >= 4 {
                polygon.reverse();
            }
            let xf = if moved { trs(DVec2::new(3.0, -2.0), 30.0, DVec2::ONE) } else { DAffine2::IDENTITY };
            ShapeDesc { name: format!("R{i}"), polygon, xf }
        }).collect();
        let tree = AabbTree::build_median(&descs, SplitAxis::LongestAxis, m);
        prop_assert_eq!(tree.validate(), Ok(()));
        for (o, d, max_t) in rays {
            let r = Ray::with_max_t(o, d, max_t);
            let want = tree.cast_ray_brute(&r, &mut treestep::trace::NoTrace).0.map(|h| (h.shape, h.t.to_bits()));
            for opts in all_options() {
                let got = tree.cast_ray_ordered(&r, opts, &mut RayScratch::default(), &mut treestep::trace::NoTrace).0;
                prop_assert_eq!(got.map(|h| (h.shape, h.t.to_bits())), want, "{:?}", opts);
            }
        }
    }

    #[test]
    fn a_flat_tree_finds_the_same_closest_hit_as_brute_force(
        shapes in prop::collection::vec((polygon(), transform()), 0..60),
        rays in prop::collection::vec(ray(), 1..8),
        m in method(),
        longest in any::<bool>(),
    ) {
        let descs: Vec<ShapeDesc> = shapes.iter().enumerate()
            .map(|(i, (p, xf))| ShapeDesc { name: format!("S{i}"), polygon: p.clone(), xf: *xf }).collect();
        let world: Vec<Vec<DVec2>> = shapes.iter().map(|(p, xf)| p.iter().map(|&q| xf.transform_point2(q)).collect()).collect();
        let rule = if longest { SplitAxis::LongestAxis } else { SplitAxis::Alternate };
        let tree = AabbTree::build_median(&descs, rule, m);
        prop_assert_eq!(tree.validate(), Ok(()));
        for (o, d, max_t) in rays {
            let r = Ray::with_max_t(o, d, max_t);
            let (hit, stats) = tree.cast_ray(&r);
            agree(&tree, hit, brute(o, d, &world, max_t))?;
            prop_assert!(stats.shape_tests as usize <= shapes.len());
            // Every walk (nearest child first, culled at the push) finds the
            // same hit, with no more shape tests than there are shapes.
            for opts in all_options() {
                let (nhit, nstats) = tree.cast_ray_ordered(&r, opts, &mut RayScratch::default(), &mut treestep::trace::NoTrace);
                prop_assert_eq!(nhit, hit, "{:?}", opts);
                prop_assert!(nstats.shape_tests as usize <= shapes.len());
            }
            let (bhit, bstats) = tree.cast_ray_brute(&r, &mut treestep::trace::NoTrace);
            agree(&tree, bhit, brute(o, d, &world, max_t))?;
            prop_assert_eq!(bstats.shape_tests as usize, shapes.len());
        }
        // Finding each median by sorting gives the same tree as by
        // quickselect. Each split's comparisons stay within the bounds of
        // its way: n log2 n for the sort, and for quickselect about 3n
        // (O(n), with its fallback to sorting after a run of bad pivots).
        let mut q_steps = Recorder::new();
        let mut s_steps = Recorder::new();
        let by_q = AabbTree::build_median_traced(&descs, rule, Select::Quickselect, m, &mut q_steps);
        let by_sort = AabbTree::build_median_traced(&descs, rule, Select::Sort, m, &mut s_steps);
        prop_assert_eq!(&by_q, &tree, "tracing changes nothing");
        prop_assert_eq!(&by_sort, &tree, "sort and quickselect build the same tree");
        for (r, sort) in [(q_steps, false), (s_steps, true)] {
            for s in r.finish().unwrap() {
                if let AabbStep::Split { left, right, comparisons, .. } = s {
                    let n = (left + right) as f64;
                    let bound = if sort { n * n.log2().ceil() } else { 4.0 * n + 2.0 * n * n.log2().ceil() };
                    prop_assert!(comparisons >= (n as u64) / 2 && comparisons as f64 <= bound, "{} of {} (sort {})", comparisons, n, sort);
                }
            }
        }
    }

    /// The loop with a bound before each object finds the same closest hit
    /// as the plain loop, tests every bound, tests an object only where
    /// its bound is hit, and counts as false positives exactly the bounds
    /// hit whose object is missed. Every bound holds its object's points
    /// (the circle within Jung's bounds on its radius), and the verdicts
    /// are worked out here: the disc from the distance to the ray, the box
    /// as a polygon the ray starts in or crosses.
    #[test]
    fn the_loop_with_bounds_tests_objects_only_where_their_bound_is_hit(
        shapes in prop::collection::vec((polygon(), transform()), 0..40),
        rays in prop::collection::vec(ray(), 1..6),
    ) {
        use treestep::aabb::Bound;
        let descs: Vec<ShapeDesc> = shapes.iter().enumerate()
            .map(|(i, (p, xf))| ShapeDesc { name: format!("S{i}"), polygon: p.clone(), xf: *xf }).collect();
        let world: Vec<Vec<DVec2>> = shapes.iter().map(|(p, xf)| p.iter().map(|&q| xf.transform_point2(q)).collect()).collect();
        let tree = AabbTree::build_median(&descs, SplitAxis::Alternate, BoxMethod::Refit);
        let bounds = tree.shape_bounds();
        prop_assert_eq!(bounds.len(), world.len());
        for (b, w) in bounds.iter().zip(&world) {
            let c = b.circle;
            let diam = w.iter().flat_map(|p| w.iter().map(move |q| (*p - *q).length())).fold(0.0, f64::max);
            prop_assert!(c.radius >= diam / 2.0 * (1.0 - 1e-9) && c.radius <= diam / 3f64.sqrt() * (1.0 + 1e-9) + 1e-12, "{:?} {}", c, diam);
            for p in w {
                prop_assert!((*p - c.center).length() <= c.radius * (1.0 + 1e-9) + 1e-12);
                prop_assert!(p.x >= b.bx.min.x && p.x <= b.bx.max.x && p.y >= b.bx.min.y && p.y <= b.bx.max.y);
            }
            let lo = w.iter().fold(DVec2::splat(f64::INFINITY), |a, &p| a.min(p));
            let hi = w.iter().fold(DVec2::splat(f64::NEG_INFINITY), |a, &p| a.max(p));
            prop_assert_eq!((b.bx.min, b.bx.max), (lo, hi));
            let shoelace = (0..w.len()).map(|i| { let (a, q) = (w[i], w[(i + 1) % w.len()]); a.x * q.y - a.y * q.x }).sum::<f64>().abs() / 2.0;
            prop_assert!((b.area - shoelace).abs() <= 1e-9 * shoelace.max(1.0));
        }
        for (o, d, max_t) in rays {
            let r = Ray::with_max_t(o, d, max_t);
            let want = tree.cast_ray_brute(&r, &mut treestep::trace::NoTrace).0;
            for bound in [Bound::Circle, Bound::Box] {
                let mut rec = Recorder::new();
                let (hit, stats) = tree.cast_ray_loop(&r, bound, &bounds, &mut rec);
                prop_assert_eq!(hit, want, "{:?}", bound);
                let (mut hits, mut fps) = (0u32, 0u32);
                for (i, (b, w)) in bounds.iter().zip(&world).enumerate() {
                    let by_here = match bound {
                        Bound::Circle => {
                            let c = b.circle;
                            let t = ((c.center - o).dot(d) / d.length_squared()).clamp(0.0, max_t);
                            (o + d * t - c.center).length() <= c.radius
                        }
                        _ => {
                            let q = [b.bx.min, DVec2::new(b.bx.max.x, b.bx.min.y), b.bx.max, DVec2::new(b.bx.min.x, b.bx.max.y)];
                            let inside = o.x >= b.bx.min.x && o.x <= b.bx.max.x && o.y >= b.bx.min.y && o.y <= b.bx.max.y;
                            inside || first_crossing(o, d, &q, max_t).is_some()
                        }
                    };
                    let object = first_crossing(o, d, w, max_t).is_some();
                    prop_assert!(by_here || !object, "object {} hit but its {:?} missed", i, bound);
                    hits += by_here as u32;
                    fps += (by_here && !object) as u32;
                }
                prop_assert_eq!(stats.bound_tests as usize, world.len());
                prop_assert_eq!(stats.shape_tests, hits, "{:?}", bound);
                prop_assert_eq!(stats.false_positives, fps, "{:?}", bound);
                // Each object's shape test comes right after its bound's hit.
                let steps = rec.finish().unwrap();
                for (k, s) in steps.iter().enumerate() {
                    if let AabbStep::TestShape { node, .. } = s {
                        let before = steps[..k].iter().rev().find(|s| matches!(s, AabbStep::TestBound { .. }));
                        let after_its_hit = matches!(before, Some(AabbStep::TestBound { node: n, hit: true, .. }) if n == node);
                        prop_assert!(after_its_hit, "a shape test not after its bound's hit");
                    }
                }
            }
        }
    }

    /// The tree against itself finds exactly the pairs that testing every
    /// pair of polygons finds (worked out here: an edge of one meets an
    /// edge of the other, or a corner of one is inside the other), with a
    /// shape test only for leaves whose world boxes overlap, every pair
    /// pushed popped once, and the counts the trace shows. Both box methods
    /// give the same pairs; method 1's world boxes are the points' own.
    #[test]
    fn colliding_pairs_match_testing_every_pair(
        mut root in hierarchy(),
        flat in prop::collection::vec((polygon(), transform()), 0..30),
        hier in any::<bool>(),
    ) {
        let (tree_of, world): (TreeOf, Vec<Vec<DVec2>>) = if hier {
            let mut world = Vec::new();
            name_and_flatten(&mut root, DAffine2::IDENTITY, &mut 0, &mut world);
            let r = root.clone();
            (Box::new(move |m| AabbTree::from_hierarchy(&r, m)), world)
        } else {
            let descs: Vec<ShapeDesc> = flat.iter().enumerate()
                .map(|(i, (p, xf))| ShapeDesc { name: format!("S{i}"), polygon: p.clone(), xf: *xf }).collect();
            let world = flat.iter().map(|(p, xf)| p.iter().map(|&q| xf.transform_point2(q)).collect()).collect();
            (Box::new(move |m| AabbTree::build_median(&descs, SplitAxis::Alternate, m)), world)
        };
        let cross = |p: DVec2, q: DVec2, r: DVec2, s: DVec2| {
            let (d, e) = (q - p, s - r);
            let den = d.x * e.y - d.y * e.x;
            if den == 0.0 {
                return false;
            }
            let w = r - p;
            let (t, u) = ((w.x * e.y - w.y * e.x) / den, (w.x * d.y - w.y * d.x) / den);
            (0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u)
        };
        let inside = |poly: &[DVec2], p: DVec2| {
            let mut odd = false;
            for i in 0..poly.len() {
                let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
                if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y) {
                    odd = !odd;
                }
            }
            odd
        };
        let meet = |a: &[DVec2], b: &[DVec2]| {
            (0..a.len()).any(|i| (0..b.len()).any(|j| cross(a[i], a[(i + 1) % a.len()], b[j], b[(j + 1) % b.len()])))
                || inside(b, a[0]) || inside(a, b[0])
        };
        let mut want = Vec::new();
        for i in 0..world.len() {
            for j in i + 1..world.len() {
                if meet(&world[i], &world[j]) {
                    want.push((i as u32, j as u32));
                }
            }
        }
        let mut found = Vec::new();
        for m in [BoxMethod::Refit, BoxMethod::TransformBox] {
            let tree = tree_of(m);
            let boxes = tree.world_boxes(m);
            let mut rec = Recorder::new();
            let (pairs, stats) = tree.collide_pairs(&boxes, &mut rec);
            let got: Vec<(u32, u32)> = pairs.iter().map(|(a, b)| (a.0, b.0)).collect();
            prop_assert_eq!(&got, &want, "{:?}", m);
            found.push(got);
            let n = world.len() as u64;
            prop_assert!(stats.shape_pair_tests <= n * n.saturating_sub(1) / 2);
            let steps = rec.finish().unwrap();
            let (mut pushed, mut popped, mut box_tests, mut shape_tests) = (Vec::new(), Vec::new(), 0u64, 0u64);
            for s in &steps {
                match *s {
                    AabbStep::PushPair { code, .. } => pushed.push(code),
                    AabbStep::PopPair { code, .. } => popped.push(code),
                    AabbStep::TestPairBox { .. } => box_tests += 1,
                    AabbStep::TestPairShapes { a, b, .. } => {
                        shape_tests += 1;
                        prop_assert!(boxes[a.0 as usize].overlaps(&boxes[b.0 as usize]));
                        prop_assert!(tree.children(a).is_empty() && tree.children(b).is_empty());
                    }
                    _ => {}
                }
            }
            popped.sort_unstable();
            prop_assert_eq!(&pushed, &popped, "every pair pushed is popped once");
            prop_assert_eq!((box_tests, shape_tests), (stats.box_pair_tests, stats.shape_pair_tests));
            // Every world box holds its objects' world points; method 1's is
            // exactly their min/max.
            for (i, w) in world.iter().enumerate() {
                let node = tree.shape(treestep::aabb::ShapeId(i as u32)).node;
                let b = boxes[node.0 as usize];
                let lo = w.iter().fold(DVec2::splat(f64::INFINITY), |a, &p| a.min(p));
                let hi = w.iter().fold(DVec2::splat(f64::NEG_INFINITY), |a, &p| a.max(p));
                let tol = 1e-9 * (1.0 + hi.abs().max_element().max(lo.abs().max_element()));
                prop_assert!(b.min.x <= lo.x + tol && b.min.y <= lo.y + tol && b.max.x >= hi.x - tol && b.max.y >= hi.y - tol);
                if m == BoxMethod::Refit {
                    prop_assert!((b.min - lo).abs().max_element() <= tol && (b.max - hi).abs().max_element() <= tol);
                }
            }
        }
    }

    #[test]
    fn a_hierarchy_with_transforms_finds_the_same_closest_hit_as_brute_force(
        mut root in hierarchy(),
        rays in prop::collection::vec(ray(), 1..8),
        m in method(),
    ) {
        let mut world = Vec::new();
        name_and_flatten(&mut root, DAffine2::IDENTITY, &mut 0, &mut world);
        let tree = AabbTree::from_hierarchy(&root, m);
        prop_assert_eq!(tree.validate(), Ok(()));
        for (o, d, max_t) in rays {
            let r = Ray::with_max_t(o, d, max_t);
            let (hit, _) = tree.cast_ray(&r);
            let want = brute(o, d, &world, max_t);
            agree(&tree, hit, want)?;
            for opts in all_options() {
                let (nhit, _) = tree.cast_ray_ordered(&r, opts, &mut RayScratch::default(), &mut treestep::trace::NoTrace);
                agree(&tree, nhit, want)?;
            }
            if let (Some(h), Some((i, _))) = (hit, want) {
                // The same polygon, unless another lies at the same t.
                let ti = first_crossing(o, d, &world[h.shape.0 as usize], max_t).unwrap();
                prop_assert!((ti - h.t).abs() <= 1e-9 * ti.max(1.0), "shape {} vs brute force {}", h.shape.0, i);
            }
        }
    }

    /// Each box test's slab intervals, axis by axis, as the trace writes
    /// them, give its verdict: hit where they overlap past 0, with t0 the
    /// later start (tin = max) and t1 no later than the earlier end (tout =
    /// min, or the closest hit so far); a parallel ray outside a slab
    /// (`null`) misses. On seeded random hierarchies with transforms.
    #[test]
    fn box_tests_slab_intervals_give_their_verdict(
        mut root in hierarchy(),
        (o, d, _) in ray(),
        m in method(),
    ) {
        name_and_flatten(&mut root, DAffine2::IDENTITY, &mut 0, &mut Vec::new());
        let tree = AabbTree::from_hierarchy(&root, m);
        let r = Ray::new(o, d);
        let mut rec = Recorder::new();
        tree.cast_ray_with(&r, &mut RayScratch::default(), &mut rec);
        for s in rec.finish().unwrap().iter().filter(|s| matches!(s, AabbStep::TestBox { .. })) {
            let v = s.to_json(&tree, Some(&r));
            let (x, y) = (&v["x"], &v["y"]);
            let hit = v["hit"].as_bool().unwrap();
            if x.is_null() || y.is_null() {
                prop_assert!(!hit, "{v}");
                continue;
            }
            let end = |a: &serde_json::Value, k: usize, none: f64| a[k].as_f64().unwrap_or(none);
            let tin = end(x, 0, 0.0).max(end(y, 0, 0.0)).max(0.0);
            let tout = end(x, 1, f64::INFINITY).min(end(y, 1, f64::INFINITY));
            if hit {
                prop_assert_eq!(v["t0"].as_f64().unwrap(), tin, "{}", v);
                prop_assert!(v["t1"].as_f64().unwrap() <= tout, "{}", v);
            } else if v.get("beyond_closest").is_none() {
                prop_assert!(tin > tout, "{}", v);
            }
        }
    }

    #[test]
    fn the_query_trace_keeps_stack_order_and_counts_its_tests(
        shapes in prop::collection::vec((polygon(), transform()), 0..40),
        (o, d, max_t) in ray(),
    ) {
        let descs: Vec<ShapeDesc> = shapes.iter().enumerate()
            .map(|(i, (p, xf))| ShapeDesc { name: format!("S{i}"), polygon: p.clone(), xf: *xf }).collect();
        let tree = AabbTree::build_median(&descs, SplitAxis::Alternate, BoxMethod::Refit);
        let mut rec = Recorder::new();
        let r = Ray::with_max_t(o, d, max_t);
        let (hit, stats) = tree.cast_ray_with(&r, &mut RayScratch::default(), &mut rec);
        prop_assert_eq!((hit, stats), tree.cast_ray(&r), "tracing does not change the answer");
        Replay::<_>::check(&rec.steps).map_err(|e| TestCaseError::fail(e.message))?;
        let boxes = rec.steps.iter().filter(|s| matches!(s, AabbStep::TestBox { .. })).count();
        let shapes_tested = rec.steps.iter().filter(|s| matches!(s, AabbStep::TestShape { .. })).count();
        prop_assert_eq!(boxes, stats.box_tests as usize);
        prop_assert_eq!(shapes_tested, stats.shape_tests as usize);
        for opts in all_options() {
            let mut rec = Recorder::new();
            let near = tree.cast_ray_ordered(&r, opts, &mut RayScratch::default(), &mut rec);
            prop_assert_eq!(near.0, hit);
            Replay::<_>::check(&rec.steps).map_err(|e| TestCaseError::fail(e.message))?;
            // Each box test is shown at its pop, or as the cull of a box never pushed.
            let boxes = rec.steps.iter().filter(|s| matches!(s, AabbStep::TestBox { .. } | AabbStep::Cull { .. })).count();
            prop_assert_eq!(boxes, near.1.box_tests as usize);
            if opts.cull == Cull::AtPop {
                let culls = rec.steps.iter().filter(|s| matches!(s, AabbStep::Cull { .. })).count();
                prop_assert_eq!(culls, 0, "the slides' walk pushes every child");
            }
        }
    }

    /// The option, not the tracer, decides the walk: a recorded run and a
    /// run whose tracer drops the optional steps pop the same nodes, cull
    /// the same boxes and test the same shapes, in the same order.
    #[test]
    fn a_traced_and_an_untraced_ray_make_the_same_moves(
        shapes in prop::collection::vec((polygon(), transform()), 0..60),
        rays in prop::collection::vec(ray(), 1..6),
    ) {
        let descs: Vec<ShapeDesc> = shapes.iter().enumerate()
            .map(|(i, (p, xf))| ShapeDesc { name: format!("S{i}"), polygon: p.clone(), xf: *xf }).collect();
        let tree = AabbTree::build_median(&descs, SplitAxis::Alternate, BoxMethod::Refit);
        for (o, d, max_t) in rays {
            let r = Ray::with_max_t(o, d, max_t);
            for opts in all_options() {
                let mut rec = Recorder::new();
                let traced = tree.cast_ray_ordered(&r, opts, &mut RayScratch::default(), &mut rec);
                let mut moves = Moves::default();
                let untraced = tree.cast_ray_ordered(&r, opts, &mut RayScratch::default(), &mut moves);
                prop_assert_eq!(traced, untraced, "{:?}", opts);
                let recorded: Vec<AabbStep> = rec.steps.into_iter().filter(is_move).collect();
                // (Compared as text: a missed box's t0 is NaN.)
                prop_assert_eq!(format!("{recorded:?}"), format!("{:?}", moves.0), "{:?}", opts);
            }
        }
    }
}

fn all_options() -> Vec<RayOptions> {
    let mut v = Vec::new();
    for order in [ChildOrder::AsStored, ChildOrder::NearFirst] {
        for cull in [Cull::AtPop, Cull::AtPush] {
            v.push(RayOptions { order, cull });
        }
    }
    v
}

/// The steps that make up the walk itself.
fn is_move(s: &AabbStep) -> bool {
    matches!(
        s,
        AabbStep::Pop { .. } | AabbStep::Cull { .. } | AabbStep::TestShape { .. } | AabbStep::Closest { .. }
    )
}

/// A tracer that is not `ENABLED` (so the query skips the work done only to
/// describe a step) and keeps the moves it is still told of.
#[derive(Default)]
struct Moves(Vec<AabbStep>);

impl treestep::trace::Tracer<AabbStep> for Moves {
    fn step(&mut self, s: AabbStep) {
        if is_move(&s) {
            self.0.push(s);
        }
    }
}

#[test]
fn method_two_adds_slop_that_accumulates_under_nested_rotations() {
    let square = vec![
        DVec2::new(-1., -1.),
        DVec2::new(1., -1.),
        DVec2::new(1., 1.),
        DVec2::new(-1., 1.),
    ];
    let rot = |d: f64| trs(DVec2::ZERO, d, DVec2::ONE);
    let one = SceneNode::Shape {
        name: "S".into(),
        xf: rot(45.),
        polygon: square.clone(),
    };
    let two = SceneNode::Group {
        name: "G".into(),
        xf: rot(45.),
        children: vec![SceneNode::Shape {
            name: "S".into(),
            xf: rot(45.),
            polygon: square,
        }],
    };
    let t1 = AabbTree::from_hierarchy(&one, BoxMethod::TransformBox);
    let t2 = AabbTree::from_hierarchy(&two, BoxMethod::TransformBox);
    let root1 = |m| t1.boxes_by(t1.root.unwrap(), m);
    let root2 = |m| t2.boxes_by(t2.root.unwrap(), m);
    // One 45° turn: method 1 is tight (the diamond's box, area 8), method 2
    // boxes the box's corners (also 8 here).
    assert!((root1(BoxMethod::Refit).xf_bb.area() - 8.0).abs() < 1e-9);
    // Two 45° turns bring the square back to axis-aligned: method 1 gives area
    // 4 again, but method 2 boxed a box twice and ends at area 16.
    assert!((root2(BoxMethod::Refit).xf_bb.area() - 4.0).abs() < 1e-9);
    assert!((root2(BoxMethod::TransformBox).xf_bb.area() - 16.0).abs() < 1e-9);
    assert!(t2.slop(t2.root.unwrap()) > 11.9);
}

#[test]
fn a_ray_that_misses_everything_and_an_empty_scene_give_no_hit() {
    let square = vec![
        DVec2::new(0., 0.),
        DVec2::new(1., 0.),
        DVec2::new(1., 1.),
        DVec2::new(0., 1.),
    ];
    let descs = vec![ShapeDesc {
        name: "A".into(),
        polygon: square,
        xf: DAffine2::IDENTITY,
    }];
    let tree = AabbTree::build_median(&descs, SplitAxis::Alternate, BoxMethod::Refit);
    let (hit, stats) = tree.cast_ray(&Ray::new(DVec2::new(-1., 5.), DVec2::X));
    assert_eq!(hit, None);
    assert_eq!(
        (stats.box_tests, stats.shape_tests),
        (1, 0),
        "the box test skips the shape"
    );
    let empty = AabbTree::build_median(&[], SplitAxis::Alternate, BoxMethod::Refit);
    assert_eq!(empty.cast_ray(&Ray::new(DVec2::ZERO, DVec2::X)).0, None);
}

#[test]
fn equally_close_hits_go_to_the_earlier_shape() {
    let tri = |x: f64| vec![DVec2::new(x, -1.), DVec2::new(x, 1.), DVec2::new(x + 1., 0.)];
    let descs: Vec<ShapeDesc> = ["B", "A"]
        .iter()
        .map(|n| ShapeDesc {
            name: n.to_string(),
            polygon: tri(2.),
            xf: DAffine2::IDENTITY,
        })
        .collect();
    let tree = AabbTree::build_median(&descs, SplitAxis::Alternate, BoxMethod::Refit);
    let (hit, _) = tree.cast_ray(&Ray::new(DVec2::ZERO, DVec2::X));
    let hit = hit.unwrap();
    assert_eq!((tree.name(hit.node), hit.t), ("B", 2.0));
}

#[test]
fn near_first_finds_the_closest_hit_with_fewer_shape_tests() {
    // Three triangles in a row; the ray comes from the right.
    let tri = |x: f64| vec![DVec2::new(x, 0.0), DVec2::new(x + 1.0, 0.0), DVec2::new(x + 1.0, 1.0)];
    let descs: Vec<ShapeDesc> = [0.0, 3.0, 6.0]
        .iter()
        .enumerate()
        .map(|(i, &x)| ShapeDesc {
            name: format!("T{i}"),
            polygon: tri(x),
            xf: DAffine2::IDENTITY,
        })
        .collect();
    let tree = AabbTree::build_median(&descs, SplitAxis::Alternate, BoxMethod::Refit);
    let r = Ray::new(DVec2::new(10.0, 0.5), DVec2::new(-1.0, 0.0));
    let (stored, s) = tree.cast_ray(&r);
    let (near, n) = tree.cast_ray_ordered(
        &r,
        RayOptions::FAST,
        &mut RayScratch::default(),
        &mut treestep::trace::NoTrace,
    );
    assert_eq!(stored, near);
    assert_eq!(near.unwrap().t, 3.0);
    assert_eq!(
        (s.shape_tests, n.shape_tests),
        (3, 1),
        "near first tests only the triangle it hits"
    );
}

proptest! {
    #![proptest_config(common::seeded(0xCA3E, 150))]

    /// A camera lesson's image is, pixel by pixel, what brute force finds
    /// for that pixel's ray, worked out here from the lesson's numbers: the
    /// angle atan2(look) + fov/2 - (i + 0.5) fov/n, left to right as the eye
    /// sees, and each shape's polygon scaled, turned and moved. Every search
    /// sees the same image; the loop tests every shape at every pixel, and
    /// with a bound, every bound.
    #[test]
    fn a_camera_sees_at_each_pixel_what_brute_force_sees(
        shapes in prop::collection::vec((0..3usize, -20.0..20.0f64, -20.0..20.0f64, -180.0..180.0f64, 0.3..3.0f64), 0..25),
        eye in (-30.0..30.0f64, -30.0..30.0f64),
        look_deg in -180.0..180.0f64,
        fov in 1.0..179.0f64,
        pixels in 1u32..40,
    ) {
        let polys: [&[(f64, f64)]; 3] = [
            &[(-1.0, -1.0), (1.0, -1.0), (0.0, 1.0)],
            &[(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)],
            &[(1.0, 0.0), (0.5, 0.866), (-0.5, 0.866), (-1.0, 0.0), (-0.5, -0.866), (0.5, -0.866)],
        ];
        let json_shapes: Vec<String> = shapes.iter().enumerate().map(|(i, &(k, x, y, r, s))| {
            let pts: Vec<String> = polys[k].iter().map(|(a, b)| format!("[{a}, {b}]")).collect();
            format!(r#"{{"name": "S{i}", "polygon": [{}], "transform": {{"translate": [{x}, {y}], "rotate_deg": {r}, "scale": [{s}, {s}]}}}}"#, pts.join(", "))
        }).collect();
        let world: Vec<Vec<DVec2>> = shapes.iter().map(|&(k, x, y, r, s)| {
            let (sin, cos) = r.to_radians().sin_cos();
            polys[k].iter().map(|&(a, b)| DVec2::new(x + s * (a * cos - b * sin), y + s * (a * sin + b * cos))).collect()
        }).collect();
        let look = DVec2::new(look_deg.to_radians().cos(), look_deg.to_radians().sin());
        let mut images = Vec::new();
        for (search, bound) in [("tree", "none"), ("tree_near_first", "none"), ("brute_force", "none"), ("brute_force", "circle"), ("brute_force", "box")] {
            let lesson = format!(
                r#"{{"title": "t", "kind": "aabb", "search": "{search}", "bound": "{bound}", "shapes": [{}], "camera": {{"eye": [{}, {}], "look": [{}, {}], "fov_deg": {fov}, "pixels": {pixels}}}}}"#,
                json_shapes.join(", "), eye.0, eye.1, look.x, look.y
            );
            let l = treestep::lesson::parse(&lesson, "camera.json").map_err(|e| TestCaseError::fail(e.to_string()))?;
            let o = treestep::run::run(&l);
            let run = o.get::<treestep::run::CameraRun>().expect("a camera run");
            prop_assert_eq!(run.query.len(), pixels as usize);
            let mut image = Vec::new();
            let mut last_angle = f64::INFINITY;
            for (i, s) in run.query.iter().enumerate() {
                let AabbStep::Pixel { pixel, hit, t, shape_tests, bound_tests, .. } = *s else {
                    return Err(TestCaseError::fail("a pixel step"));
                };
                prop_assert_eq!(pixel as usize, i);
                let a = look.y.atan2(look.x) + fov.to_radians() / 2.0 - (i as f64 + 0.5) * fov.to_radians() / pixels as f64;
                prop_assert!(a < last_angle, "left to right is clockwise");
                last_angle = a;
                let want = brute(DVec2::new(eye.0, eye.1), DVec2::new(a.cos(), a.sin()), &world, f64::INFINITY);
                match (hit, want) {
                    (None, None) => {}
                    (Some(_), Some((_, wt))) => prop_assert!((t - wt).abs() <= 1e-9 * wt.max(1.0), "pixel {}: t {} against {}", i, t, wt),
                    (h, w) => return Err(TestCaseError::fail(format!("pixel {i}: {h:?} against brute force {w:?}"))),
                }
                if search == "brute_force" {
                    if bound == "none" {
                        prop_assert_eq!(shape_tests as usize, world.len());
                    } else {
                        prop_assert_eq!(bound_tests as usize, world.len());
                    }
                }
                image.push((hit.map(|h| run.tree.name(h).to_string()), t.is_finite().then_some(t)));
            }
            images.push(image);
        }
        for im in &images[1..] {
            let names = |v: &Vec<(Option<String>, Option<f64>)>| v.iter().map(|p| p.0.clone()).collect::<Vec<_>>();
            prop_assert_eq!(names(im), names(&images[0]), "every search sees the same image");
        }
    }
}
