//! treestep's structures side by side with the crates a Rust engineer would
//! otherwise pick, at both precisions, on the same seeded data in the same
//! run, tracing off. `cargo bench -p treestep-peers` runs it all (see
//! docs/benchmarks.md for the settings whose figures hold).

use criterion::{BenchmarkId, Criterion};
use std::hint::black_box;
use treestep::aabb::{AabbTree, BoxMethod, ChildOrder, Cull, RayOptions, RayScratch, SplitAxis};
use treestep::bsp::{BspTree, Order, SplitRule};
use treestep::geom::{Aabb, DVec2, Segment};
use treestep::grid::UniformGrid;
use treestep::quadtree::NearestQueue;
use treestep::quadtree::PointQuadtree;
use treestep::trace::{NoTrace, Recorder};

#[path = "common.rs"]
mod common;
use common::*;

fn aabb(c: &mut Criterion) {
    let mut build = c.benchmark_group("aabb_build");
    for n in [10_000usize, 100_000] {
        let bs = boxes(n, 1);
        // Each from the same boxes, converting them to its own input.
        build.bench_with_input(BenchmarkId::new("treestep", n), &n, |b, _| {
            b.iter(|| AabbTree::build_median_boxes(black_box(&bs), SplitAxis::LongestAxis, BoxMethod::Refit))
        });
        // The same tree from named rectangles (a lesson's shapes), made first.
        build.bench_with_input(BenchmarkId::new("treestep_shapes", n), &n, |b, _| {
            b.iter(|| AabbTree::build_median(&descs(black_box(&bs)), SplitAxis::LongestAxis, BoxMethod::Refit))
        });
        build.bench_with_input(BenchmarkId::new("parry2d", n), &n, |b, _| {
            b.iter(|| p32::build(black_box(&bs)))
        });
        build.bench_with_input(BenchmarkId::new("parry2d_f64", n), &n, |b, _| {
            b.iter(|| p64::build(black_box(&bs)))
        });
    }
    build.finish();

    for (group, rs, sizes) in [
        ("aabb_ray", rays_from_outside(10_000, 2), &[10_000usize, 100_000][..]),
        ("aabb_ray_inside", rays(10_000, 2), &[10_000, 100_000][..]),
    ] {
        let mut q = c.benchmark_group(group);
        q.sample_size(10);
        for &n in sizes {
            let bs = boxes(n, 1);
            let tree = AabbTree::build_median_boxes(&bs, SplitAxis::LongestAxis, BoxMethod::Refit);
            let (b32, a32) = p32::build(&bs);
            let (b64, a64) = p64::build(&bs);
            let (r32, r64) = (p32::rays(&rs), p64::rays(&rs));
            // The same closest hit as parry-f64 on every ray (to 1e-9), and
            // as parry's f32 to its precision, before any timing.
            let mut scratch = RayScratch::default();
            let mut off32 = 0;
            for (i, r) in rs.iter().enumerate() {
                let ours = tree
                    .cast_ray_ordered(r, RayOptions::FAST, &mut scratch, &mut NoTrace)
                    .0
                    .map(|h| h.t);
                let theirs = p64::hit(&b64, &a64, &r64[i]);
                assert!(
                    ours.zip(theirs)
                        .map_or(ours.is_none() && theirs.is_none(), |(a, b)| (a - b).abs()
                            <= 1e-9 * a.max(1.0)),
                    "{group}: treestep {ours:?} and parry2d-f64 {theirs:?} disagree"
                );
                let t32 = p32::hit(&b32, &a32, &r32[i]);
                off32 += !ours.zip(t32).map_or(ours.is_none() && t32.is_none(), |(a, b)| {
                    (a - b).abs() <= 1e-3 * a.max(1.0)
                }) as usize;
            }
            // f32 rounding moves a grazing ray's hit to a neighbour now and then.
            assert!(
                off32 * 1000 <= rs.len(),
                "{group}: parry2d (f32) differs on {off32} rays"
            );
            q.bench_with_input(BenchmarkId::new("treestep", n), &n, |b, _| {
                let mut scratch = RayScratch::default();
                b.iter(|| treestep_ray_hits(&tree, &rs, &mut scratch))
            });
            q.bench_with_input(BenchmarkId::new("parry2d", n), &n, |b, _| {
                b.iter(|| p32::hits(&b32, &a32, &r32))
            });
            q.bench_with_input(BenchmarkId::new("parry2d_f64", n), &n, |b, _| {
                b.iter(|| p64::hits(&b64, &a64, &r64))
            });
            if group == "aabb_ray" {
                // The slides' walk, children as stored and culled at the pop,
                // as the lessons trace it.
                let slides = RayOptions {
                    order: ChildOrder::AsStored,
                    cull: Cull::AtPop,
                };
                q.bench_with_input(BenchmarkId::new("treestep_as_stored", n), &n, |b, _| {
                    let mut scratch = RayScratch::default();
                    b.iter(|| {
                        rs.iter()
                            .filter(|r| tree.cast_ray_ordered(r, slides, &mut scratch, &mut NoTrace).0.is_some())
                            .count()
                    })
                });
            }
            if group == "aabb_ray" && n == 10_000 {
                q.bench_with_input(BenchmarkId::new("brute_force", n), &n, |b, _| {
                    b.iter(|| {
                        rs.iter()
                            .filter(|r| {
                                bs.iter()
                                    .filter_map(|bx| r.hit_box(bx, f64::INFINITY).map(|h| h.0))
                                    .fold(f64::INFINITY, f64::min)
                                    .is_finite()
                            })
                            .count()
                    })
                });
            }
        }
        q.finish();
    }
}

fn quadtree(c: &mut Criterion) {
    use rstar::RTree;
    let bounds = Aabb::new(DVec2::ZERO, DVec2::splat(WORLD));
    let mut build = c.benchmark_group("quadtree_build");
    build.sample_size(10);
    for n in [100_000usize, 1_000_000] {
        let ps = points(n, 3);
        let arr: Vec<[f64; 2]> = ps.iter().map(|p| [p.x, p.y]).collect();
        build.bench_with_input(BenchmarkId::new("treestep", n), &n, |b, _| {
            b.iter(|| PointQuadtree::build(bounds, black_box(ps.clone()), 8, 16))
        });
        build.bench_with_input(BenchmarkId::new("rstar", n), &n, |b, _| {
            b.iter(|| RTree::bulk_load(black_box(arr.clone())))
        });
    }
    build.finish();

    let rects = range_rects();
    let queries = points(10_000, 5);
    struct Set {
        n: usize,
        ps: Vec<DVec2>,
        qt: PointQuadtree,
        rt: RTree<[f64; 2]>,
    }
    let sets: Vec<Set> = [100_000usize, 1_000_000]
        .into_iter()
        .map(|n| {
            let ps = points(n, 3);
            let arr: Vec<[f64; 2]> = ps.iter().map(|p| [p.x, p.y]).collect();
            Set {
                n,
                qt: PointQuadtree::build(bounds, ps.clone(), 8, 16),
                rt: RTree::bulk_load(arr),
                ps,
            }
        })
        .collect();
    let mut range = c.benchmark_group("quadtree_range");
    range.sample_size(10);
    for Set { n, ps, qt, rt } in &sets {
        let n = *n;
        range.bench_function(BenchmarkId::new("treestep", n), |b| {
            let (mut stack, mut found) = (Vec::new(), Vec::new());
            b.iter(|| treestep_range(qt, &rects, &mut found, &mut stack))
        });
        range.bench_function(BenchmarkId::new("treestep_sorted", n), |b| {
            let mut stack = Vec::new();
            b.iter(|| {
                rects
                    .iter()
                    .map(|q| qt.locate_in_rect_with(q, &mut stack, &mut NoTrace).len())
                    .sum::<usize>()
            })
        });
        range.bench_function(BenchmarkId::new("rstar", n), |b| b.iter(|| rstar_range(rt, &rects)));
        if n == 100_000 {
            range.bench_function(BenchmarkId::new("brute_force", n), |b| {
                b.iter(|| {
                    rects
                        .iter()
                        .map(|q| ps.iter().filter(|p| q.contains(**p)).count())
                        .sum::<usize>()
                })
            });
        }
    }
    range.finish();

    let mut near = c.benchmark_group("quadtree_nearest");
    near.sample_size(10);
    for Set { n, ps, qt, rt } in &sets {
        let n = *n;
        let arr: Vec<[f64; 2]> = ps.iter().map(|p| [p.x, p.y]).collect();
        let arr32: Vec<[f32; 2]> = ps.iter().map(|p| [p.x as f32, p.y as f32]).collect();

        let kd64: kiddo::ImmutableKdTree<f64, 2> = kiddo::ImmutableKdTree::new_from_slice(&arr).expect("points");
        let kd32: kiddo::ImmutableKdTree<f32, 2> = kiddo::ImmutableKdTree::new_from_slice(&arr32).expect("points");
        // The same nearest point as rstar for every query (kiddo's f32 may
        // pick another at a near tie, so it is checked by distance).
        let mut frontier = Default::default();
        for q in &queries {
            let ours = qt
                .nearest_with(*q, NearestQueue::Contenders, &mut frontier, &mut NoTrace)
                .map(|h| h.1);
            let theirs = rt
                .nearest_neighbor([q.x, q.y])
                .map(|p| DVec2::new(p[0], p[1]).distance(*q));
            assert_eq!(ours, theirs, "treestep and rstar disagree at {q}");
            let k32 = kd32
                .query(&[q.x as f32, q.y as f32])
                .nearest_one::<kiddo::SquaredEuclidean<f32>>()
                .execute();
            let d32 = ps[k32.item as usize].distance(*q);
            assert!(
                (d32 - ours.unwrap_or(f64::NAN)).abs() <= 1e-3,
                "kiddo f32 is far off at {q}"
            );
        }
        // The id names the queue: only the contenders are queued.
        near.bench_function(BenchmarkId::new("treestep", n), |b| {
            let mut frontier = Default::default();
            b.iter(|| treestep_nearest(qt, &queries, &mut frontier))
        });
        near.bench_function(BenchmarkId::new("rstar", n), |b| b.iter(|| rstar_nearest(rt, &queries)));
        near.bench_function(BenchmarkId::new("kiddo", n), |b| {
            b.iter(|| kiddo_nearest(&kd32, &queries))
        });
        near.bench_function(BenchmarkId::new("kiddo_f64", n), |b| {
            b.iter(|| kiddo_nearest_f64(&kd64, &queries))
        });
    }
    near.finish();
}

fn bsp(c: &mut Criterion) {
    let mut build = c.benchmark_group("bsp_build");
    build.sample_size(10);
    for n in [1000usize, 10_000] {
        let segs = segments(n, 6);
        for (name, rule) in [
            ("first", SplitRule::First),
            ("random", SplitRule::Random { seed: 7 }),
            ("least_splits", SplitRule::LeastSplits),
        ] {
            if rule == SplitRule::LeastSplits && n > 1000 && std::env::var_os("TREESTEP_BENCH_ALL").is_none() {
                // O(n²) per level: minutes at 10,000. Set TREESTEP_BENCH_ALL=1 to run it.
                continue;
            }
            build.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| {
                b.iter(|| BspTree::build(black_box(segs.clone()), rule).frags.len())
            });
        }
    }
    build.finish();

    let mut paint = c.benchmark_group("bsp_painter");
    for n in [1000usize, 10_000] {
        let tree = BspTree::build(segments(n, 6), SplitRule::Random { seed: 7 });
        let eyes = points(100, 8);
        paint.bench_with_input(BenchmarkId::new("treestep", n), &n, |b, _| {
            let (mut out, mut scratch) = (Vec::new(), treestep::bsp::PaintScratch::default());
            b.iter(|| paint_all(&tree, &eyes, &mut out, &mut scratch))
        });
        // What the walk costs alone: each eye's sides worked out beforehand
        // (a byte per node, not timed), then only the pass that places each
        // node, over the one array all eyes share.
        let sides: Vec<Vec<u8>> = eyes
            .iter()
            .map(|&e| {
                let mut s = Vec::new();
                tree.eye_sides_into(e, Order::BackToFront, &mut s);
                s
            })
            .collect();
        paint.bench_with_input(BenchmarkId::new("walk_only", n), &n, |b, _| {
            let (mut out, mut stack) = (Vec::new(), treestep::bsp::PaintScratch::default());
            b.iter(|| {
                let mut total = 0;
                for (e, s) in eyes.iter().zip(&sides) {
                    tree.paint_order_by_sides(*e, Order::BackToFront, s, &mut out, &mut stack, &mut NoTrace);
                    total += out.len();
                }
                total
            })
        });
        // The lower bound: one side test per fragment, for each eye.
        let lines: Vec<Segment> = tree.final_fragments().map(|f| tree.frag(f).line).collect();
        paint.bench_with_input(BenchmarkId::new("side_tests", n), &n, |b, _| {
            b.iter(|| side_tests(&lines, &eyes))
        });
    }
    paint.finish();
}

fn grid(c: &mut Criterion) {
    let g = UniformGrid::new(Aabb::new(DVec2::ZERO, DVec2::splat(WORLD)), 256, 256);
    let rs = rays(10_000, 9);
    let mut grp = c.benchmark_group("grid_ray");
    grp.sample_size(10);
    grp.bench_function("treestep/256x256", |b| {
        let mut cells = Vec::new();
        b.iter(|| {
            rs.iter()
                .map(|r| {
                    g.cast_ray_into(r, &mut cells, &mut NoTrace);
                    cells.len()
                })
                .sum::<usize>()
        })
    });
    grp.finish();
}

fn trace_overhead(c: &mut Criterion) {
    let bs = boxes(10_000, 1);
    let tree = AabbTree::build_median_boxes(&bs, SplitAxis::LongestAxis, BoxMethod::Refit);
    let rs = rays(1000, 2);
    let bsp = BspTree::build(segments(1000, 6), SplitRule::Random { seed: 7 });
    let eyes = points(100, 8);
    let mut g = c.benchmark_group("trace_overhead");
    g.sample_size(10);
    g.bench_function("notrace/aabb_ray", |b| {
        let mut stack = RayScratch::default();
        b.iter(|| {
            rs.iter()
                .filter(|r| tree.cast_ray_with(r, &mut stack, &mut NoTrace).0.is_some())
                .count()
        })
    });
    g.bench_function("recorded/aabb_ray", |b| {
        let mut stack = RayScratch::default();
        let mut rec = Recorder::new();
        b.iter(|| {
            rec.steps.clear();
            rs.iter()
                .filter(|r| tree.cast_ray_with(r, &mut stack, &mut rec).0.is_some())
                .count()
        })
    });
    g.bench_function("notrace/bsp_painter", |b| {
        let (mut out, mut stack) = (Vec::new(), treestep::bsp::PaintScratch::default());
        b.iter(|| {
            for &e in &eyes {
                bsp.paint_order_into(e, Order::BackToFront, &mut out, &mut stack, &mut NoTrace);
            }
            out.len()
        })
    });
    g.bench_function("recorded/bsp_painter", |b| {
        let (mut out, mut stack) = (Vec::new(), treestep::bsp::PaintScratch::default());
        let mut rec = Recorder::new();
        b.iter(|| {
            rec.steps.clear();
            for &e in &eyes {
                bsp.paint_order_into(e, Order::BackToFront, &mut out, &mut stack, &mut rec);
            }
            rec.steps.len()
        })
    });
    g.finish();
}

fn main() {
    println!("machine: {}", machine());
    let mut c = Criterion::default().configure_from_args();
    aabb(&mut c);
    quadtree(&mut c);
    bsp(&mut c);
    grid(&mut c);
    trace_overhead(&mut c);
    c.final_summary();
}
