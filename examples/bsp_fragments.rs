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
    println!();
    println!(
        "bytes per recorded step: BspStep {}, AabbStep {}, QuadStep {}, GridStep {}",
        std::mem::size_of::<treestep::bsp::BspStep>(),
        std::mem::size_of::<treestep::aabb::AabbStep>(),
        std::mem::size_of::<treestep::quadtree::QuadStep>(),
        std::mem::size_of::<treestep::grid::GridStep>()
    );
}
