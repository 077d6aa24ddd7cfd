//! The targets of docs/benchmarks.md as ratios that hold on a machine whose
//! speed drifts: each pair (treestep and its peer on the same work) is timed
//! in turns, A then B, then B then A, in the same seconds, and the ratio is
//! taken within each turn. A drift over minutes moves both sides of a turn
//! alike, so it cancels in the ratio; criterion's figures, taken minutes
//! apart, do not cancel it. `cargo bench -p treestep-peers --bench pairs`.
//!
//! The batches are `common.rs`'s, which `peers.rs` checks before it times
//! them: the same closest hits as parry, the same nearest points as rstar.

use std::hint::black_box;
use std::time::Instant;
use treestep::aabb::{AabbTree, BoxMethod, RayScratch, SplitAxis};
use treestep::bsp::{BspTree, SplitRule};
use treestep::geom::{Aabb, DVec2};
use treestep::quadtree::PointQuadtree;

#[path = "common.rs"]
mod common;
use common::*;

/// Turns per pair; the ratio reported is their median.
const TURNS: usize = 101;
/// The least time one side of a turn runs for, in seconds.
const SIDE_SECONDS: f64 = 0.03;

/// One side of a pair: a batch of work, returning a count that is kept.
type Side<'a> = Box<dyn FnMut() -> usize + 'a>;

/// The seconds one call of `f` takes, over `reps` calls.
fn time(f: &mut Side, reps: usize) -> f64 {
    let t = Instant::now();
    for _ in 0..reps {
        black_box(f());
    }
    t.elapsed().as_secs_f64() / reps as f64
}

/// How many calls of `f` fill a side of a turn.
fn reps_for(f: &mut Side) -> usize {
    let once = time(f, 1).max(1e-7);
    ((SIDE_SECONDS / once).ceil() as usize).max(1)
}

/// Times `a` and `b` in turns, A then B, then B then A: the seconds of one
/// call of each, per turn.
fn turns(a: &mut Side, b: &mut Side) -> (Vec<f64>, Vec<f64>) {
    let (ra, rb) = (reps_for(a), reps_for(b));
    let (mut ta, mut tb) = (Vec::new(), Vec::new());
    for turn in 0..TURNS {
        if turn % 2 == 0 {
            ta.push(time(a, ra));
            tb.push(time(b, rb));
        } else {
            tb.push(time(b, rb));
            ta.push(time(a, ra));
        }
    }
    (ta, tb)
}

/// The median, sorting `v`.
fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Times `a` against `b` in turns and prints a row: each side's median time
/// per call, the median ratio, the least and greatest, and the target.
fn pair(name: &str, target: f64, mut a: Side, mut b: Side) {
    if !wanted(name) {
        return;
    }
    let (mut ta, mut tb) = turns(&mut a, &mut b);
    let mut ratios: Vec<f64> = ta.iter().zip(&tb).map(|(x, y)| x / y).collect();
    let (ma, mb, mr) = (median(&mut ta), median(&mut tb), median(&mut ratios));
    let (lo, hi) = (ratios[0], ratios[ratios.len() - 1]);
    let met = if mr <= target { "yes" } else { "no" };
    println!(
        "| {name} | {} | {} | {mr:.2}× | {lo:.2}–{hi:.2}× | ≤ {target}× | {met} |",
        ms(ma),
        ms(mb)
    );
}

/// Whether `name` contains the filter given on the command line, if any
/// (`cargo bench -p treestep-peers --bench pairs -- nearest`).
fn wanted(name: &str) -> bool {
    std::env::args()
        .skip(1)
        .find(|a| !a.starts_with("--"))
        .is_none_or(|f| name.contains(&f))
}

fn ms(s: f64) -> String {
    if s >= 1e-3 {
        format!("{:.2} ms", s * 1e3)
    } else {
        format!("{:.0} µs", s * 1e6)
    }
}

fn main() {
    println!("machine: {}", machine());
    println!("| pair (treestep vs peer) | treestep | peer | ratio (median of {TURNS} turns) | least–greatest | target | met |");
    println!("|---|---|---|---|---|---|---|");

    let bs = boxes(100_000, 1);
    pair(
        "aabb_build/100000 vs parry2d",
        1.0,
        Box::new(|| {
            AabbTree::build_median_boxes(black_box(&bs), SplitAxis::LongestAxis, BoxMethod::Refit)
                .nodes
                .len()
        }),
        Box::new(|| p32::build(black_box(&bs)).1.len()),
    );
    for (group, rs) in [
        ("aabb_ray", rays_from_outside(10_000, 2)),
        ("aabb_ray_inside", rays(10_000, 2)),
    ] {
        for n in [10_000usize, 100_000] {
            let bs = boxes(n, 1);
            let tree = AabbTree::build_median_boxes(&bs, SplitAxis::LongestAxis, BoxMethod::Refit);
            let (b32, a32) = p32::build(&bs);
            let r32 = p32::rays(&rs);
            let mut scratch = RayScratch::default();
            pair(
                &format!("{group}/{n} vs parry2d"),
                1.0,
                Box::new(|| treestep_ray_hits(&tree, &rs, &mut scratch)),
                Box::new(|| p32::hits(&b32, &a32, &r32)),
            );
        }
    }

    let bounds = Aabb::new(DVec2::ZERO, DVec2::splat(WORLD));
    let (rects, queries) = (range_rects(), points(10_000, 5));
    for n in [100_000usize, 1_000_000] {
        let ps = points(n, 3);
        let qt = PointQuadtree::build(bounds, ps.clone(), 8, 16);
        let arr: Vec<[f64; 2]> = ps.iter().map(|p| [p.x, p.y]).collect();
        let arr32: Vec<[f32; 2]> = ps.iter().map(|p| [p.x as f32, p.y as f32]).collect();
        let kd32: kiddo::ImmutableKdTree<f32, 2> = kiddo::ImmutableKdTree::new_from_slice(&arr32).expect("points");
        let rt = rstar::RTree::bulk_load(arr);
        let (mut found, mut stack) = (Vec::new(), Vec::new());
        pair(
            &format!("quadtree_range/{n} vs rstar"),
            1.0,
            Box::new(|| treestep_range(&qt, &rects, &mut found, &mut stack)),
            Box::new(|| rstar_range(&rt, &rects)),
        );
        let mut frontier = Default::default();
        pair(
            &format!("quadtree_nearest/{n} vs rstar"),
            1.0,
            Box::new(|| treestep_nearest(&qt, &queries, &mut frontier)),
            Box::new(|| rstar_nearest(&rt, &queries)),
        );
        // The target's row, then one that is not: the same search over
        // leaves of up to 32 points, kiddo's bucket size (the lesson's
        // `capacity`), its answers first checked against the target tree's.
        let qt32 = PointQuadtree::build(bounds, ps.clone(), 32, 16);
        let mut frontier = Default::default();
        assert_eq!(
            treestep_nearest(&qt32, &queries, &mut frontier),
            treestep_nearest(&qt, &queries, &mut frontier),
            "the same nearest points"
        );
        for (tree, leaves) in [(&qt, ""), (&qt32, " (capacity 32)")] {
            pair(
                &format!("quadtree_nearest/{n}{leaves} vs kiddo (f32)"),
                2.0,
                Box::new(|| treestep_nearest(tree, &queries, &mut frontier)),
                Box::new(|| kiddo_nearest(&kd32, &queries)),
            );
        }
    }

    // The painter has no peer: its time per fragment, in turns with the side
    // tests (one per fragment, the floor) so that both are read in the same
    // seconds.
    println!();
    println!("| painter | ns per fragment (median of {TURNS} turns) | least–greatest | side tests, ns per fragment | target |");
    println!("|---|---|---|---|---|");
    for n in [1000usize, 10_000] {
        if !wanted(&format!("bsp_painter/{n}")) {
            continue;
        }
        let tree = BspTree::build(segments(n, 6), SplitRule::Random { seed: 7 });
        let eyes = points(100, 8);
        let lines: Vec<_> = tree.final_fragments().map(|f| tree.frag(f).line).collect();
        let frags = (eyes.len() * lines.len()) as f64;
        let (mut out, mut scratch) = (Vec::new(), Default::default());
        let mut paint: Side = Box::new(|| paint_all(&tree, &eyes, &mut out, &mut scratch));
        let mut sides: Side = Box::new(|| side_tests(&lines, &eyes));
        let (tp, ts) = turns(&mut paint, &mut sides);
        let mut tp: Vec<f64> = tp.iter().map(|t| t * 1e9 / frags).collect();
        let mut ts: Vec<f64> = ts.iter().map(|t| t * 1e9 / frags).collect();
        let (mp, msides) = (median(&mut tp), median(&mut ts));
        println!(
            "| bsp_painter/{n} ({} fragments, 100 eyes) | {:.2} | {:.2}–{:.2} | {:.2} | ≤ 5 |",
            lines.len(),
            mp,
            tp[0],
            tp[TURNS - 1],
            msides
        );
    }
}
