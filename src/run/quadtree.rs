//! A quadtree lesson runs one of its two scenes: points (`points.rs`) or an
//! image (`image.rs`).

use super::{image, points, rerun_from, Outcome, Runs};
use crate::lesson::QuadtreeScene;
use crate::trace::Overflow;

impl Runs for QuadtreeScene {
    fn size(&self) -> (&'static str, String) {
        match self {
            QuadtreeScene::Points(s) => ("points", format!("{} points", s.points.0.len())),
            QuadtreeScene::Image(s) => ("image", format!("a {0}x{0} image", s.side)),
        }
    }

    fn run(&self, limit: usize) -> Result<Outcome, Overflow> {
        match self {
            QuadtreeScene::Points(s) => points::run(s, limit).map(Outcome::new),
            QuadtreeScene::Image(s) => image::run(s, limit).map(Outcome::new),
        }
    }

    fn rerun(&self, prev: &Outcome, limit: usize) -> Result<Outcome, Overflow> {
        match self {
            QuadtreeScene::Points(s) => rerun_from(prev, |p| points::rerun(p, s, limit), || points::run(s, limit)),
            QuadtreeScene::Image(_) => self.run(limit),
        }
    }
}
