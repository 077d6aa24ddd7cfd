use parry2d::bounding_volume::Aabb as PAabb;
use parry2d::math::Vector;
use parry2d::partitioning::{Bvh, BvhBuildStrategy};
use std::time::Instant;
use treestep::aabb::{AabbTree, BoxMethod, SplitAxis};
use treestep::geom::{Aabb, DVec2};
use treestep::rng::SplitMix64;
const WORLD: f64 = 1000.0;
fn main() {
    let which = std::env::args().nth(1).unwrap_or("both".into());
    let n = 100_000;
    let mut r = SplitMix64::new(1);
    let bs: Vec<Aabb> = (0..n)
        .map(|_| {
            let size = DVec2::new(1.0 + 9.0 * r.unit(), 1.0 + 9.0 * r.unit());
            let min = DVec2::new(r.unit() * (WORLD - size.x), r.unit() * (WORLD - size.y));
            Aabb::new(min, min + size)
        })
        .collect();
    for _ in 0..5 {
        if which != "parry" {
            let mut v = Vec::new();
            for _ in 0..10 {
                let t = Instant::now();
                let tree =
                    AabbTree::build_median_boxes(std::hint::black_box(&bs), SplitAxis::LongestAxis, BoxMethod::Refit);
                drop(std::hint::black_box(tree));
                v.push(t.elapsed().as_secs_f64());
            }
            v.sort_by(f64::total_cmp);
            print!(
                "treestep min {:.1} med {:.1} max {:.1} ms  ",
                v[0] * 1e3,
                v[5] * 1e3,
                v[9] * 1e3
            );
        }
        if which != "ours" {
            let mut v = Vec::new();
            for _ in 0..10 {
                let t = Instant::now();
                let pa: Vec<PAabb> = bs
                    .iter()
                    .map(|b| {
                        PAabb::new(
                            Vector::new(b.min.x as f32, b.min.y as f32),
                            Vector::new(b.max.x as f32, b.max.y as f32),
                        )
                    })
                    .collect();
                let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &pa);
                drop(std::hint::black_box((bvh, pa)));
                v.push(t.elapsed().as_secs_f64());
            }
            v.sort_by(f64::total_cmp);
            print!(
                "parry2d min {:.1} med {:.1} max {:.1} ms",
                v[0] * 1e3,
                v[5] * 1e3,
                v[9] * 1e3
            );
        }
        println!();
    }
}
