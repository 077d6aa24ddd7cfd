//! How many fragments a BSP tree of n random segments has under each splitter
//! rule, beside n·ln n (the expected size of a random auto-partition, de Berg
//! et al., Theorem 12.1). `cargo run --release --example bsp_fragments`.

use treestep::bsp::{BspTree, SplitRule};
use treestep::geom::{DVec2, Segment};
use treestep::rng::SplitMix64;

fn segments(n: usize, seed: u64) -> Vec<(String, Segment)> {
    let mut r = SplitMix64::new(seed);
    (0..n)
        .map(|i| {
            let a = DVec2::new(r.unit() * 1000.0, r.unit() * 1000.0);
            let th = r.unit() * std::f64::consts::TAU;
            let len = 5.0 + 25.0 * r.unit();
            (
                format!("s{i}"),
                Segment::new(a, a + DVec2::new(th.cos(), th.sin()) * len),
            )
        })
        .collect()
}

fn main() {
    println!("| n | n·ln n | first | random | least_splits |");
    println!("|---|---|---|---|---|");
    for n in [100usize, 1000, 10_000] {
        let segs = segments(n, 6);
        let count = |rule| {
            let t = BspTree::build(segs.clone(), rule);
            t.validate().expect("a valid tree");
            t.final_fragments().count()
        };
        let least = if n <= 1000 {
            count(SplitRule::LeastSplits).to_string()
        } else {
            "(not run: O(n²) per level)".to_string()
        };
        println!(
            "| {n} | {:.0} | {} | {} | {} |",
            n as f64 * (n as f64).ln(),
            count(SplitRule::First),
            count(SplitRule::Random { seed: 7 }),
            least
        );
    }
    let (aabb, bsp) = trace_overhead_steps();
    println!();
    println!("steps recorded by trace_overhead: aabb_ray {aabb}, bsp_painter {bsp}");
    println!(
        "bytes per recorded step: BspStep {}, AabbStep {}, QuadStep {}, GridStep {}",
        std::mem::size_of::<treestep::bsp::BspStep>(),
        std::mem::size_of::<treestep::aabb::AabbStep>(),
        std::mem::size_of::<treestep::quadtree::QuadStep>(),
        std::mem::size_of::<treestep::grid::GridStep>()
    );
}

/// The number of steps the `trace_overhead` benchmarks record, to turn their
/// times into a cost per step.
fn trace_overhead_steps() -> (usize, usize) {
    use treestep::trace::Recorder;
    let tree = BspTree::build(segments(1000, 6), SplitRule::Random { seed: 7 });
    let mut r = SplitMix64::new(8);
    let eyes: Vec<DVec2> = (0..100)
        .map(|_| DVec2::new(r.unit() * 1000.0, r.unit() * 1000.0))
        .collect();
    let mut rec = Recorder::new();
    let (mut out, mut stack) = (Vec::new(), treestep::bsp::PaintScratch::default());
    for &e in &eyes {
        tree.paint_order_into(e, treestep::bsp::Order::BackToFront, &mut out, &mut stack, &mut rec);
    }
    let bsp = rec.steps.len();
    // The AABB scene of the benchmark: 10,000 boxes, 1,000 rays.
    let mut r = SplitMix64::new(1);
    let descs: Vec<treestep::aabb::ShapeDesc> = (0..10_000)
        .map(|i| {
            let size = DVec2::new(1.0 + 9.0 * r.unit(), 1.0 + 9.0 * r.unit());
            let min = DVec2::new(r.unit() * (1000.0 - size.x), r.unit() * (1000.0 - size.y));
            let b = treestep::geom::Aabb::new(min, min + size);
            treestep::aabb::ShapeDesc {
                name: format!("b{i}"),
                polygon: b.corners().to_vec(),
                xf: treestep::geom::DAffine2::IDENTITY,
            }
        })
        .collect();
    let tree = treestep::aabb::AabbTree::build_median(
        &descs,
        treestep::aabb::SplitAxis::LongestAxis,
        treestep::aabb::BoxMethod::Refit,
    );
    let mut r = SplitMix64::new(2);
    let mut rec = Recorder::new();
    let mut st = treestep::aabb::RayScratch::default();
    for _ in 0..1000 {
        let o = DVec2::new(r.unit() * 1000.0, r.unit() * 1000.0);
        let a = r.unit() * std::f64::consts::TAU;
        let ray = treestep::geom::Ray::new(o, DVec2::new(a.cos(), a.sin()));
        tree.cast_ray_with(&ray, &mut st, &mut rec);
    }
    (rec.steps.len(), bsp)
}
