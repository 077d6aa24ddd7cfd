//! The invariants of an AABB tree.

use super::{AabbTree, BoxMethod, NodeId};
use crate::geom::{Aabb, DAffine2, DVec2};

impl AabbTree {
    /// Checks that every box encloses what it bounds, by both methods, that
    /// method 1 is never looser than method 2, that every node's points or
    /// children are in range, and that parent links match.
    pub fn validate(&self) -> Result<(), String> {
        for (i, n) in self.nodes.iter().enumerate() {
            let id = NodeId(i as u32);
            // Checked before anything slices by it.
            let room = if n.shape.is_some() {
                self.points.len()
            } else {
                self.child_list.len()
            };
            if n.first as usize + n.len as usize > room {
                return Err(format!("the points or children of {} are out of range", self.name(id)));
            }
            let kids = self.children(id);
            // Method 1 must hold every point of the geometry below, exactly.
            let mut pts = Vec::new();
            self.gather(id, DAffine2::IDENTITY, &mut pts);
            let xf = self.xf(id);
            let world_pts: Vec<DVec2> = pts.iter().map(|&p| xf.transform_point2(p)).collect();
            let (refit, transformed) = (
                self.boxes_by(id, BoxMethod::Refit),
                self.boxes_by(id, BoxMethod::TransformBox),
            );
            let tol = |b: &Aabb| 1e-9 * (1.0 + b.size().length() + b.min.abs().max(b.max.abs()).max_element());
            let holds = |b: &Aabb, p: &[DVec2]| {
                let e = tol(b);
                p.iter().all(|q| Aabb::new(b.min - e, b.max + e).contains(*q))
            };
            if !holds(&refit.bb, &pts) || !holds(&refit.xf_bb, &world_pts) {
                return Err(format!(
                    "the method 1 boxes of {} do not hold its geometry",
                    self.name(id)
                ));
            }
            if !holds(&transformed.xf_bb, &refit.xf_bb.corners()) && !refit.xf_bb.is_empty() {
                return Err(format!("method 2 is tighter than method 1 at {}", self.name(id)));
            }
            let tight = Aabb::from_points(pts.iter().copied());
            if !pts.is_empty() && (tight.min - refit.bb.min).abs().max_element() > tol(&tight) {
                return Err(format!("the method 1 box of {} is not tight", self.name(id)));
            }
            for &c in kids {
                let cn = self.node(c);
                if cn.parent != Some(id) {
                    return Err(format!("{} has the wrong parent", self.name(c)));
                }
                if c <= id {
                    return Err(format!(
                        "{} comes before its parent {} (ids are in preorder)",
                        self.name(c),
                        self.name(id)
                    ));
                }
                let c_xf_bb = self.boxes_by(c, BoxMethod::TransformBox).xf_bb;
                if !holds(&transformed.bb, &c_xf_bb.corners()) && !c_xf_bb.is_empty() {
                    return Err(format!(
                        "the method 2 box of {} does not hold {}",
                        self.name(id),
                        self.name(c)
                    ));
                }
            }
        }
        for (i, s) in self.shapes.iter().enumerate() {
            if self.node(s.node).shape.map(|x| x.0 as usize) != Some(i) {
                return Err(format!("shape {i} and node {} disagree", self.name(s.node)));
            }
        }
        if !self.packed_agrees() {
            return Err("the ray query's packed copy disagrees with the nodes".into());
        }
        Ok(())
    }
}
