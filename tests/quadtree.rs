//! Quadtrees: range, nearest and locate against brute force on seeded random
//! points (many on cell boundaries, some at one spot), and region quadtrees of
//! random images.

mod common;

use proptest::prelude::*;
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use treestep::geom::{Aabb, DVec2};
use treestep::quadtree::{NearestQueue, NodeId, PointQuadtree, QuadItem, QuadStep, RegionQuadtree};
use treestep::trace::{Recorder, Replay};

fn bounds() -> Aabb {
    Aabb::new(DVec2::ZERO, DVec2::splat(16.0))
}

/// Points on a half-unit lattice of [0, 16]², so that many lie exactly on the
/// lines where cells split, and repeats are common.
fn points() -> impl Strategy<Value = Vec<DVec2>> {
    prop::collection::vec((0..=32u32, 0..=32u32), 0..120).prop_map(|v| {
        v.into_iter()
            .map(|(x, y)| DVec2::new(x as f64 * 0.5, y as f64 * 0.5))
            .collect()
    })
}

fn tree() -> impl Strategy<Value = PointQuadtree> {
    (points(), 1..5usize, 0..9u8).prop_map(|(p, cap, depth)| PointQuadtree::build(bounds(), p, cap, depth))
}

fn rect() -> impl Strategy<Value = Aabb> {
    (0.0..16.0f64, 0.0..16.0f64, 0.0..10.0f64, 0.0..10.0f64, any::<bool>()).prop_map(|(x, y, w, h, snap)| {
        let (x, y) = if snap { (x.round(), y.round()) } else { (x, y) };
        Aabb::new(DVec2::new(x, y), DVec2::new(x + w.round(), y + h.round()))
    })
}

/// The leaf cell, found independently: the cell whose half-open extent holds
/// `p` (closed at the outer bounds).
fn holds(tree: &PointQuadtree, cell: &Aabb, p: DVec2) -> bool {
    let outer = tree.node(tree.root()).bounds;
    let ok =
        |a: usize| p[a] >= cell.min[a] && (p[a] < cell.max[a] || (cell.max[a] == outer.max[a] && p[a] <= outer.max[a]));
    ok(0) && ok(1)
}

proptest! {
    #![proptest_config(common::seeded(0x9A4D, 300))]

    #[test]
    fn range_matches_brute_force(t in tree(), r in rect()) {
        prop_assert_eq!(t.validate(), Ok(()));
        let want: Vec<u32> = (0..t.points.len() as u32).filter(|&i| r.contains(t.points[i as usize])).collect();
        let mut rec = Recorder::new();
        let got = t.locate_in_rect_with(&r, &mut Vec::new(), &mut rec);
        prop_assert_eq!(&got, &want);
        Replay::<_>::check(&rec.steps).map_err(|e| TestCaseError::fail(e.message))?;
        // Every found point was tested inside; no point outside was reported.
        let inside: Vec<u32> = rec.steps.iter().filter_map(|s| match s {
            QuadStep::TestPoint { point, inside: true } => Some(*point),
            _ => None,
        }).collect();
        let mut sorted = inside.clone();
        sorted.sort();
        prop_assert_eq!(sorted, want);
    }

    #[test]
    fn nearest_matches_brute_force(t in tree(), qx in -4.0..20.0f64, qy in -4.0..20.0f64, snap in any::<bool>()) {
        let q = if snap { DVec2::new(qx.round() * 0.5, qy.round() * 0.5) } else { DVec2::new(qx, qy) };
        let want = t.points.iter().enumerate().fold(None::<(u32, f64)>, |best, (i, p)| {
            let d = p.distance(q);
            if best.is_none_or(|(_, bd)| d < bd) { Some((i as u32, d)) } else { best }
        });
        for queue in [NearestQueue::Everything, NearestQueue::Contenders] {
            let mut rec = Recorder::new();
            let got = t.nearest_with(q, queue, &mut Default::default(), &mut rec);
            prop_assert_eq!(got, want, "nearest, ties to the earliest point ({:?})", queue);
            Replay::<_>::check(&rec.steps).map_err(|e| TestCaseError::fail(e.message))?;
            // The queue is served in order of distance.
            let served: Vec<f64> = rec.steps.iter().filter_map(|s| match s {
                QuadStep::Dequeue { distance, .. } => Some(*distance),
                _ => None,
            }).collect();
            prop_assert!(served.windows(2).all(|w| w[0] <= w[1]));
            // The option, not the tracer, decides the search: a run whose
            // tracer is not ENABLED is told of the same steps.
            let mut quiet = Quiet::default();
            prop_assert_eq!(t.nearest_with(q, queue, &mut Default::default(), &mut quiet), want);
            prop_assert_eq!(format!("{:?}", quiet.0), format!("{:?}", rec.steps), "{:?}", queue);
            let skips = rec.steps.iter().filter(|s| matches!(s, QuadStep::Skip { .. } | QuadStep::Seed { .. })).count();
            if queue == NearestQueue::Everything {
                prop_assert_eq!(skips, 0, "the whole queue is shown");
            }
        }
        prop_assert_eq!(t.nearest(q), want, "untraced nearest");
    }

    #[test]
    fn nearest_steps_are_a_plain_best_first_search_over_the_display_nodes(t in tree(), qx in -4.0..20.0f64, qy in -4.0..20.0f64, snap in any::<bool>()) {
        let q = if snap { DVec2::new(qx.round() * 0.5, qy.round() * 0.5) } else { DVec2::new(qx, qy) };
        for queue in [NearestQueue::Everything, NearestQueue::Contenders] {
            let mut rec = Recorder::new();
            let got = t.nearest_with(q, queue, &mut Default::default(), &mut rec);
            let (want_steps, want) = plain_best_first(&t, q, queue == NearestQueue::Contenders);
            prop_assert_eq!(got, want);
            prop_assert_eq!(format!("{:?}", rec.steps), format!("{:?}", want_steps), "{:?}", queue);
        }
    }

    #[test]
    fn locate_finds_the_leaf_that_holds_the_point(t in tree(), qx in -1.0..17.0f64, qy in -1.0..17.0f64, snap in any::<bool>()) {
        let q = if snap { DVec2::new((qx * 2.0).round() * 0.5, (qy * 2.0).round() * 0.5) } else { DVec2::new(qx, qy) };
        match t.locate(q) {
            None => prop_assert!(!bounds().contains(q)),
            Some(l) => {
                let leaf = t.node(l.node);
                prop_assert!(leaf.is_leaf());
                prop_assert!(holds(&t, &leaf.bounds, q));
                let want: Vec<u32> = (0..t.points.len() as u32).filter(|&i| holds(&t, &leaf.bounds, t.points[i as usize])).collect();
                prop_assert_eq!(l.points, want);
            }
        }
    }

    #[test]
    fn a_region_quadtree_has_uniform_leaves_and_no_needless_splits(k in 0..5u32, seed in any::<u64>(), density in 0.0..1.0f64) {
        let side = 1u32 << k;
        let mut rng = treestep::rng::SplitMix64::new(seed);
        // Blocky images, so that big uniform squares occur.
        let block = 1u32 << rng.below(k as usize + 1);
        let blocks: Vec<bool> = (0..(side / block).pow(2)).map(|_| rng.unit() < density).collect();
        let pixels: Vec<bool> = (0..side * side).map(|i| {
            let (r, c) = (i / side, i % side);
            blocks[((r / block) * (side / block) + c / block) as usize]
        }).collect();
        let t = RegionQuadtree::build(side, pixels.clone());
        prop_assert_eq!(t.validate(), Ok(()));
        prop_assert_eq!(t.leaves().len(), count_leaves(&pixels, side, 0, 0, side));
    }
}

/// The number of leaves of the region quadtree, by plain recursion.
fn count_leaves(px: &[bool], side: u32, c: u32, r: u32, s: u32) -> usize {
    let v = px[(r * side + c) as usize];
    let uniform = (r..r + s).all(|y| (c..c + s).all(|x| px[(y * side + x) as usize] == v));
    if uniform {
        1
    } else {
        let h = s / 2;
        [(c, r), (c + h, r), (c, r + h), (c + h, r + h)]
            .iter()
            .map(|&(x, y)| count_leaves(px, side, x, y, h))
            .sum()
    }
}

#[test]
fn points_at_one_spot_stop_splitting_at_max_depth() {
    let pts = vec![DVec2::new(3.0, 3.0); 10];
    let t = PointQuadtree::build(bounds(), pts, 1, 4);
    t.validate().unwrap();
    let deepest = t.nodes.iter().map(|n| n.depth).max().unwrap();
    assert_eq!(deepest, 4);
    let leaf = t.locate(DVec2::new(3.0, 3.0)).unwrap();
    assert_eq!(leaf.points.len(), 10);
}

#[test]
fn a_point_on_a_dividing_line_goes_east_and_north() {
    let pts = vec![DVec2::new(8.0, 8.0), DVec2::new(1.0, 1.0)];
    let t = PointQuadtree::build(bounds(), pts, 1, 4);
    let l = t.locate(DVec2::new(8.0, 8.0)).unwrap();
    assert_eq!(t.node(l.node).name(), "NE");
    assert_eq!(l.points, [0]);
    // The outer bounds are closed.
    assert!(t.locate(DVec2::new(16.0, 16.0)).is_some());
    assert!(t.locate(DVec2::new(16.1, 16.0)).is_none());
}

#[test]
fn a_range_query_on_an_empty_tree_finds_nothing() {
    let t = PointQuadtree::build(bounds(), vec![], 1, 4);
    assert!(t.locate_in_rect(&bounds()).is_empty());
    assert_eq!(t.nearest(DVec2::ZERO), None);
}

#[test]
fn a_region_quadtree_of_a_plain_image_is_one_leaf() {
    let t = RegionQuadtree::build(8, vec![true; 64]);
    assert_eq!(t.leaves().len(), 1);
    let t = RegionQuadtree::build(2, vec![true, false, false, false]);
    assert_eq!(t.leaves().len(), 4);
    assert_eq!(t.node(t.leaves()[0]).name(), "NW");
    assert_eq!(
        t.world_box(t.leaves()[0]),
        Aabb::new(DVec2::new(0., 1.), DVec2::new(1., 2.))
    );
}

/// The slides' best-first search, written plainly over the display nodes
/// (their stored bounds and child lists), with a heap of (distance², cells
/// before points, index): the steps the quadtree's search must report.
fn plain_best_first(t: &PointQuadtree, q: DVec2, contenders: bool) -> (Vec<QuadStep>, Option<(u32, f64)>) {
    type Key = (u64, u8, u32);
    let key = |d2: f64, item: QuadItem| match item {
        QuadItem::Node(n) => (d2.to_bits(), 0, n.0),
        QuadItem::Point(p) => (d2.to_bits(), 1, p),
    };
    let item = |k: Key| {
        if k.1 == 0 {
            QuadItem::Node(NodeId(k.2))
        } else {
            QuadItem::Point(k.2)
        }
    };
    let dist = |k: Key| f64::from_bits(k.0).sqrt();
    let mut steps = Vec::new();
    let mut best: Option<Key> = None;
    if contenders {
        if let Some(l) = t.locate(q) {
            best = l
                .points
                .iter()
                .map(|&p| key(t.points[p as usize].distance_squared(q), QuadItem::Point(p)))
                .min();
            if let Some(b) = best {
                steps.push(QuadStep::Seed {
                    leaf: l.node,
                    point: b.2,
                    distance: dist(b),
                });
            }
        }
    }
    let mut heap = BinaryHeap::new();
    let mut push = |heap: &mut BinaryHeap<Reverse<Key>>, k: Key, steps: &mut Vec<QuadStep>| {
        if contenders && best.is_some_and(|b| k > b) {
            steps.push(QuadStep::Skip {
                item: item(k),
                distance: dist(k),
            });
            return;
        }
        if k.1 == 1 && best.is_none_or(|b| k < b) {
            best = Some(k);
        }
        heap.push(Reverse(k));
        steps.push(QuadStep::Enqueue {
            item: item(k),
            distance: dist(k),
        });
    };
    if !t.points.is_empty() {
        let root = t.root();
        push(
            &mut heap,
            key(t.node(root).bounds.distance_squared(q), QuadItem::Node(root)),
            &mut steps,
        );
    }
    while let Some(Reverse(k)) = heap.pop() {
        steps.push(QuadStep::Dequeue {
            item: item(k),
            distance: dist(k),
        });
        match item(k) {
            QuadItem::Point(p) => return (steps, Some((p, dist(k)))),
            QuadItem::Node(id) => match t.node(id).children() {
                None => {
                    for &p in t.points_in(id) {
                        push(
                            &mut heap,
                            key(t.points[p as usize].distance_squared(q), QuadItem::Point(p)),
                            &mut steps,
                        );
                    }
                }
                Some(kids) => {
                    for k in kids.into_iter().filter(|&k| t.node(k).point_count() > 0) {
                        push(
                            &mut heap,
                            key(t.node(k).bounds.distance_squared(q), QuadItem::Node(k)),
                            &mut steps,
                        );
                    }
                }
            },
        }
    }
    (steps, None)
}

/// A tracer that keeps every step but is not `ENABLED`.
#[derive(Default)]
struct Quiet(Vec<QuadStep>);

impl treestep::trace::Tracer<QuadStep> for Quiet {
    fn step(&mut self, s: QuadStep) {
        self.0.push(s);
    }
}
