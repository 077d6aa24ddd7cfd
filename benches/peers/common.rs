//! What the peer benchmarks share: the seeded scenes, parry at both
//! precisions, each side's batch of queries (so that the criterion bench and
//! the interleaved one time the same work), and the machine's name.
#![allow(dead_code)]

use treestep::aabb::{AabbTree, RayOptions, RayScratch, ShapeDesc};
use treestep::bsp::{BspTree, Order, PaintScratch};
use treestep::geom::{Aabb, DAffine2, DVec2, Ray, Segment};
use treestep::quadtree::{NearestQueue, NodeId, PointQuadtree};
use treestep::rng::SplitMix64;
use treestep::trace::NoTrace;

pub const WORLD: f64 = 1000.0;

pub fn boxes(n: usize, seed: u64) -> Vec<Aabb> {
    let mut r = SplitMix64::new(seed);
    (0..n)
        .map(|_| {
            let size = DVec2::new(1.0 + 9.0 * r.unit(), 1.0 + 9.0 * r.unit());
            let min = DVec2::new(r.unit() * (WORLD - size.x), r.unit() * (WORLD - size.y));
            Aabb::new(min, min + size)
        })
        .collect()
}

pub fn rays(n: usize, seed: u64) -> Vec<Ray> {
    let mut r = SplitMix64::new(seed);
    (0..n)
        .map(|_| {
            let o = DVec2::new(r.unit() * WORLD, r.unit() * WORLD);
            let a = r.unit() * std::f64::consts::TAU;
            Ray::new(o, DVec2::new(a.cos(), a.sin()))
        })
        .collect()
}

pub fn points(n: usize, seed: u64) -> Vec<DVec2> {
    let mut r = SplitMix64::new(seed);
    (0..n).map(|_| DVec2::new(r.unit() * WORLD, r.unit() * WORLD)).collect()
}

pub fn descs(bs: &[Aabb]) -> Vec<ShapeDesc> {
    bs.iter()
        .enumerate()
        .map(|(i, b)| ShapeDesc {
            name: format!("b{i}"),
            polygon: b.corners().to_vec(),
            xf: DAffine2::IDENTITY,
        })
        .collect()
}

/// Rays from outside every box: origins on a circle around the world, each
/// aimed at a uniform point inside it.
pub fn rays_from_outside(n: usize, seed: u64) -> Vec<Ray> {
    let mut r = SplitMix64::new(seed);
    let c = DVec2::splat(WORLD / 2.0);
    (0..n)
        .map(|_| {
            let a = r.unit() * std::f64::consts::TAU;
            let o = c + DVec2::new(a.cos(), a.sin()) * WORLD;
            let target = DVec2::new(r.unit() * WORLD, r.unit() * WORLD);
            Ray::new(o, (target - o).normalize())
        })
        .collect()
}

/// parry at one precision: its boxes, its rays, and the closest hit on a
/// hollow box (treestep's shapes are polygons, and a ray hits a polygon's
/// boundary: one from inside a box hits where it leaves).
macro_rules! parry_at {
    ($m:ident, $krate:ident, $f:ty) => {
        pub mod $m {
            use super::{Aabb, DVec2, Ray};
            use $krate::bounding_volume::Aabb as PAabb;
            use $krate::math::Vector;
            use $krate::partitioning::{Bvh, BvhBuildStrategy};
            use $krate::query::{Ray as PRay, RayCast};

            fn vector(p: DVec2) -> Vector {
                Vector::new(p.x as $f, p.y as $f)
            }

            pub fn boxes(bs: &[Aabb]) -> Vec<PAabb> {
                bs.iter()
                    .map(|b| PAabb::new(vector(b.min), vector(b.max)))
                    .collect()
            }

            /// The build from treestep's input, the conversion included.
            pub fn build(bs: &[Aabb]) -> (Bvh, Vec<PAabb>) {
                let pa = boxes(bs);
                (Bvh::from_leaves(BvhBuildStrategy::Binned, &pa), pa)
            }

            pub fn rays(rs: &[Ray]) -> Vec<PRay> {
                rs.iter()
                    .map(|r| PRay::new(vector(r.origin), vector(r.dir)))
                    .collect()
            }

            /// How many rays hit a box.
            pub fn hits(bvh: &Bvh, pa: &[PAabb], rs: &[PRay]) -> usize {
                rs.iter().filter(|r| hit(bvh, pa, r).is_some()).count()
            }

            #[inline]
            pub fn hit(bvh: &Bvh, pa: &[PAabb], r: &PRay) -> Option<f64> {
                bvh.cast_ray(r, <$f>::MAX, |leaf, best| {
                    pa[leaf as usize].cast_local_ray(r, best, false)
                })
                .map(|(_, t)| t as f64)
            }
        }
    };
}
parry_at!(p32, parry2d, f32);
parry_at!(p64, parry2d_f64, f64);

pub fn segments(n: usize, seed: u64) -> Vec<(String, Segment)> {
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

/// The machine, as the figures must name it: the CPU's model from the
/// kernel, and the thread count.
pub fn machine() -> String {
    let model = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| std::env::consts::ARCH.to_string());
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    format!("{model}, {threads} threads")
}

/// The range queries: 1,000 rectangles of about 1% of the area, 100 x 100.
pub fn range_rects() -> Vec<Aabb> {
    let mut r = SplitMix64::new(4);
    (0..1000)
        .map(|_| {
            let min = DVec2::new(r.unit() * (WORLD - 100.0), r.unit() * (WORLD - 100.0));
            Aabb::new(min, min + DVec2::splat(100.0))
        })
        .collect()
}

/// How many rays hit a box, by treestep's fastest walk.
pub fn treestep_ray_hits(tree: &AabbTree, rs: &[Ray], scratch: &mut RayScratch) -> usize {
    rs.iter()
        .filter(|r| {
            tree.cast_ray_ordered(r, RayOptions::FAST, scratch, &mut NoTrace)
                .0
                .is_some()
        })
        .count()
}

/// The points in each rectangle, counted, by treestep's quadtree.
pub fn treestep_range(qt: &PointQuadtree, rects: &[Aabb], found: &mut Vec<u32>, stack: &mut Vec<NodeId>) -> usize {
    rects
        .iter()
        .map(|q| {
            qt.locate_in_rect_into(q, found, stack, &mut NoTrace);
            found.len()
        })
        .sum()
}

/// The same by rstar.
pub fn rstar_range(rt: &rstar::RTree<[f64; 2]>, rects: &[Aabb]) -> usize {
    rects
        .iter()
        .map(|q| {
            rt.locate_in_envelope(rstar::AABB::from_corners([q.min.x, q.min.y], [q.max.x, q.max.y]))
                .count()
        })
        .sum()
}

/// Each query's nearest point, by treestep's best-first search.
pub fn treestep_nearest(qt: &PointQuadtree, queries: &[DVec2], frontier: &mut treestep::quadtree::Frontier) -> usize {
    queries
        .iter()
        .map(|&q| {
            qt.nearest_with(q, NearestQueue::Contenders, frontier, &mut NoTrace)
                .map_or(0, |h| h.0 as usize)
        })
        .sum()
}

/// The same by rstar.
pub fn rstar_nearest(rt: &rstar::RTree<[f64; 2]>, queries: &[DVec2]) -> usize {
    queries
        .iter()
        .map(|q| rt.nearest_neighbor([q.x, q.y]).map_or(0, |p| p[0] as usize))
        .sum()
}

/// The same by kiddo, at f32.
pub fn kiddo_nearest(kd: &kiddo::ImmutableKdTree<f32, 2>, queries: &[DVec2]) -> usize {
    queries
        .iter()
        .map(|q| {
            kd.query(&[q.x as f32, q.y as f32])
                .nearest_one::<kiddo::SquaredEuclidean<f32>>()
                .execute()
                .item as usize
        })
        .sum()
}

/// The same by kiddo, at f64.
pub fn kiddo_nearest_f64(kd: &kiddo::ImmutableKdTree<f64, 2>, queries: &[DVec2]) -> usize {
    queries
        .iter()
        .map(|q| {
            kd.query(&[q.x, q.y])
                .nearest_one::<kiddo::SquaredEuclidean<f64>>()
                .execute()
                .item as usize
        })
        .sum()
}

/// The painter's order from every eye; the fragments painted, counted.
pub fn paint_all(
    tree: &BspTree,
    eyes: &[DVec2],
    out: &mut Vec<treestep::bsp::FragId>,
    scratch: &mut PaintScratch,
) -> usize {
    eyes.iter()
        .map(|&e| {
            tree.paint_order_into(e, Order::BackToFront, out, scratch, &mut NoTrace);
            out.len()
        })
        .sum()
}

/// One side test per fragment line for every eye (the painter's floor); the
/// lines with the eye in front, counted.
pub fn side_tests(lines: &[Segment], eyes: &[DVec2]) -> usize {
    eyes.iter()
        .map(|&e| {
            lines
                .iter()
                .filter(|l| treestep::geom::orient(l.a, l.b, e) >= 0.0)
                .count()
        })
        .sum()
}
