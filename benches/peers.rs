//! treestep's structures side by side with the crates a Rust engineer would
//! otherwise pick, on the same seeded data in the same run, tracing off.
//! `cargo bench --bench peers` runs it all; add `-- --quick` for a fast pass.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::hint::black_box;
use treestep::aabb::{AabbTree, BoxMethod, ChildOrder, Cull, RayOptions, RayScratch, ShapeDesc, SplitAxis};
use treestep::bsp::{BspTree, Order, SplitRule};
use treestep::geom::{Aabb, DAffine2, DVec2, Ray, Segment};
use treestep::grid::UniformGrid;
use treestep::quadtree::NearestQueue;
use treestep::quadtree::PointQuadtree;
use treestep::rng::SplitMix64;
use treestep::trace::{NoTrace, Recorder};

const WORLD: f64 = 1000.0;

fn boxes(n: usize, seed: u64) -> Vec<Aabb> {
    let mut r = SplitMix64::new(seed);
    (0..n)
        .map(|_| {
            let size = DVec2::new(1.0 + 9.0 * r.unit(), 1.0 + 9.0 * r.unit());
            let min = DVec2::new(r.unit() * (WORLD - size.x), r.unit() * (WORLD - size.y));
            Aabb::new(min, min + size)
        })
        .collect()
}

fn rays(n: usize, seed: u64) -> Vec<Ray> {
    let mut r = SplitMix64::new(seed);
    (0..n)
        .map(|_| {
            let o = DVec2::new(r.unit() * WORLD, r.unit() * WORLD);
            let a = r.unit() * std::f64::consts::TAU;
            Ray::new(o, DVec2::new(a.cos(), a.sin()))
        })
        .collect()
}

fn points(n: usize, seed: u64) -> Vec<DVec2> {
    let mut r = SplitMix64::new(seed);
    (0..n).map(|_| DVec2::new(r.unit() * WORLD, r.unit() * WORLD)).collect()
}

fn descs(bs: &[Aabb]) -> Vec<ShapeDesc> {
    bs.iter()
        .enumerate()
        .map(|(i, b)| ShapeDesc {
            name: format!("b{i}"),
            polygon: b.corners().to_vec(),
            xf: DAffine2::IDENTITY,
        })
        .collect()
}

fn parry_aabb(b: &Aabb) -> parry2d_f64::bounding_volume::Aabb {
    use parry2d_f64::math::Vector;
    parry2d_f64::bounding_volume::Aabb::new(Vector::new(b.min.x, b.min.y), Vector::new(b.max.x, b.max.y))
}

fn aabb(c: &mut Criterion) {
    use parry2d_f64::partitioning::{Bvh, BvhBuildStrategy};
    use parry2d_f64::query::RayCast;
    let mut build = c.benchmark_group("aabb_build");
    for n in [10_000usize, 100_000] {
        let bs = boxes(n, 1);
        let ds = descs(&bs);
        let pa: Vec<_> = bs.iter().map(parry_aabb).collect();
        build.bench_with_input(BenchmarkId::new("treestep", n), &n, |b, _| {
            b.iter(|| AabbTree::build_median(black_box(&ds), SplitAxis::LongestAxis, BoxMethod::Refit))
        });
        build.bench_with_input(BenchmarkId::new("parry2d", n), &n, |b, _| {
            b.iter(|| Bvh::from_leaves(BvhBuildStrategy::Binned, black_box(&pa)))
        });
    }
    build.finish();

    let mut q = c.benchmark_group("aabb_ray");
    q.sample_size(10);
    let rs = rays(10_000, 2);
    for n in [10_000usize, 100_000] {
        let bs = boxes(n, 1);
        let tree = AabbTree::build_median(&descs(&bs), SplitAxis::LongestAxis, BoxMethod::Refit);
        let pa: Vec<_> = bs.iter().map(parry_aabb).collect();
        let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &pa);
        let prays: Vec<_> = rs
            .iter()
            .map(|r| {
                use parry2d_f64::math::Vector;
                parry2d_f64::query::Ray::new(Vector::new(r.origin.x, r.origin.y), Vector::new(r.dir.x, r.dir.y))
            })
            .collect();
        // The ids name the walk: `near_first_cull_at_push` visits the nearer
        // child first, as parry does, and never pushes a box beyond the
        // closest hit; `as_stored_cull_at_pop` is the slides' walk, as the
        // lessons trace it.
        for (id, opts) in [
            ("treestep_near_first_cull_at_push", RayOptions::FAST),
            (
                "treestep_as_stored_cull_at_pop",
                RayOptions {
                    order: ChildOrder::AsStored,
                    cull: Cull::AtPop,
                },
            ),
        ] {
            q.bench_with_input(BenchmarkId::new(id, n), &n, |b, _| {
                let mut scratch = RayScratch::default();
                b.iter(|| {
                    let mut hits = 0usize;
                    for r in &rs {
                        hits += tree.cast_ray_ordered(r, opts, &mut scratch, &mut NoTrace).0.is_some() as usize;
                    }
                    hits
                })
            });
        }
        // treestep hits a polygon's boundary (a ray from inside a box hits
        // where it leaves), so parry casts against hollow boxes too
        // (`solid = false`); the two must agree on every ray.
        let parry_hit = |r: &parry2d_f64::query::Ray| {
            bvh.cast_ray(r, f64::MAX, |leaf, best| {
                pa[leaf as usize].cast_local_ray(r, best, false)
            })
            .map(|(_, t)| t)
        };
        let mut scratch = RayScratch::default();
        for (r, pr) in rs.iter().zip(&prays) {
            let ours = tree.cast_ray_ordered(r, RayOptions::FAST, &mut scratch, &mut NoTrace).0;
            let (a, b) = (ours.map(|h| h.t), parry_hit(pr));
            assert!(
                a.zip(b)
                    .map_or(a.is_none() && b.is_none(), |(a, b)| (a - b).abs() <= 1e-9 * a.max(1.0)),
                "treestep {a:?} and parry {b:?} disagree"
            );
        }
        q.bench_with_input(BenchmarkId::new("parry2d", n), &n, |b, _| {
            b.iter(|| prays.iter().filter(|r| parry_hit(r).is_some()).count())
        });
        if n == 10_000 {
            q.bench_with_input(BenchmarkId::new("brute_force", n), &n, |b, _| {
                b.iter(|| {
                    let mut hits = 0usize;
                    for r in &rs {
                        let best = bs
                            .iter()
                            .filter_map(|bx| r.hit_box(bx, f64::INFINITY).map(|h| h.0))
                            .fold(f64::INFINITY, f64::min);
                        hits += best.is_finite() as usize;
                    }
                    hits
                })
            });
        }
    }
    q.finish();
}

fn quadtree(c: &mut Criterion) {
    use rstar::{RTree, AABB};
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

    let n = 100_000;
    let ps = points(n, 3);
    let arr: Vec<[f64; 2]> = ps.iter().map(|p| [p.x, p.y]).collect();
    let qt = PointQuadtree::build(bounds, ps.clone(), 8, 16);
    let rt = RTree::bulk_load(arr.clone());
    // Rectangles of about 1% of the area: 100 x 100.
    let mut r = SplitMix64::new(4);
    let rects: Vec<Aabb> = (0..1000)
        .map(|_| {
            let min = DVec2::new(r.unit() * (WORLD - 100.0), r.unit() * (WORLD - 100.0));
            Aabb::new(min, min + DVec2::splat(100.0))
        })
        .collect();
    let mut range = c.benchmark_group("quadtree_range");
    range.sample_size(10);
    range.bench_function(BenchmarkId::new("treestep", n), |b| {
        let (mut stack, mut found) = (Vec::new(), Vec::new());
        b.iter(|| {
            rects
                .iter()
                .map(|q| {
                    qt.locate_in_rect_into(q, &mut found, &mut stack, &mut NoTrace);
                    found.len()
                })
                .sum::<usize>()
        })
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
    range.bench_function(BenchmarkId::new("rstar", n), |b| {
        b.iter(|| {
            rects
                .iter()
                .map(|q| {
                    rt.locate_in_envelope(AABB::from_corners([q.min.x, q.min.y], [q.max.x, q.max.y]))
                        .count()
                })
                .sum::<usize>()
        })
    });
    range.bench_function(BenchmarkId::new("brute_force", n), |b| {
        b.iter(|| {
            rects
                .iter()
                .map(|q| ps.iter().filter(|p| q.contains(**p)).count())
                .sum::<usize>()
        })
    });
    range.finish();

    let queries = points(10_000, 5);
    let kd: kiddo::immutable::float::kdtree::ImmutableKdTree<f64, u64, 2, 32> =
        kiddo::immutable::float::kdtree::ImmutableKdTree::new_from_slice(&arr);
    let mut near = c.benchmark_group("quadtree_nearest");
    near.sample_size(10);
    // The id names the queue: only the contenders are queued.
    near.bench_function(BenchmarkId::new("treestep_contenders", n), |b| {
        let mut heap = Default::default();
        b.iter(|| {
            queries
                .iter()
                .map(|&q| {
                    qt.nearest_with(q, NearestQueue::Contenders, &mut heap, &mut NoTrace)
                        .map_or(0, |h| h.0 as usize)
                })
                .sum::<usize>()
        })
    });
    near.bench_function(BenchmarkId::new("rstar", n), |b| {
        b.iter(|| {
            queries
                .iter()
                .map(|q| rt.nearest_neighbor([q.x, q.y]).map_or(0, |p| p[0] as usize))
                .sum::<usize>()
        })
    });
    near.bench_function(BenchmarkId::new("kiddo", n), |b| {
        b.iter(|| {
            queries
                .iter()
                .map(|q| kd.nearest_one::<kiddo::SquaredEuclidean>(&[q.x, q.y]).item as usize)
                .sum::<usize>()
        })
    });
    near.finish();
}

fn segments(n: usize, seed: u64) -> Vec<(String, Segment)> {
    let mut r = SplitMix64::new(seed);
    (0..n)
        .map(|i| {
            let a = DVec2::new(r.unit() * WORLD, r.unit() * WORLD);
            let th = r.unit() * std::f64::consts::TAU;
            let len = 5.0 + 25.0 * r.unit();
            (
                format!("s{i}"),
                Segment::new(a, a + DVec2::new(th.cos(), th.sin()) * len),
            )
        })
        .collect()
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
            let (mut out, mut stack) = (Vec::new(), treestep::bsp::PaintScratch::default());
            b.iter(|| {
                let mut total = 0;
                for &e in &eyes {
                    tree.paint_order_into(e, Order::BackToFront, &mut out, &mut stack, &mut NoTrace);
                    total += out.len();
                }
                total
            })
        });
        // What any depth-first walk costs, with nothing else: each eye's far
        // and near children worked out beforehand (not timed), then only the
        // push/pop walk over them, saving nodes when popped.
        let none = u32::MAX;
        let kid = |k: Option<treestep::bsp::NodeId>| k.map_or(none, |k| k.0);
        let links: Vec<Vec<[u32; 2]>> = eyes
            .iter()
            .map(|&e| {
                (0..tree.nodes.len() as u32)
                    .map(|i| {
                        let id = treestep::bsp::NodeId(i);
                        let (l, n) = (tree.line(id), tree.node(id));
                        let (front, back) = (kid(n.front), kid(n.back));
                        if treestep::geom::orient(l.a, l.b, e) >= 0.0 {
                            [back, front]
                        } else {
                            [front, back]
                        }
                    })
                    .collect()
            })
            .collect();
        let root = tree.root.map_or(none, |r| r.0);
        paint.bench_with_input(BenchmarkId::new("walk_only", n), &n, |b, _| {
            let (mut out, mut stack) = (Vec::<u32>::new(), Vec::<u32>::new());
            b.iter(|| {
                let mut total = 0;
                for next in &links {
                    out.clear();
                    let mut cur = root;
                    loop {
                        while cur != none {
                            stack.push(cur);
                            cur = next[cur as usize][0];
                        }
                        let Some(x) = stack.pop() else { break };
                        out.push(x);
                        cur = next[x as usize][1];
                    }
                    total += out.len();
                }
                total
            })
        });
        // The lower bound: one side test per fragment, for each eye.
        let lines: Vec<Segment> = tree.final_fragments().map(|f| tree.frag(f).line).collect();
        paint.bench_with_input(BenchmarkId::new("side_tests", n), &n, |b, _| {
            b.iter(|| {
                let mut front = 0usize;
                for &e in &eyes {
                    for l in &lines {
                        front += (treestep::geom::orient(l.a, l.b, e) >= 0.0) as usize;
                    }
                }
                front
            })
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
    let tree = AabbTree::build_median(&descs(&bs), SplitAxis::LongestAxis, BoxMethod::Refit);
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

criterion_group!(benches, aabb, quadtree, bsp, grid, trace_overhead);
criterion_main!(benches);
