//! What a BSP cursor keeps between frames: the regions its nodes own, which
//! depend only on the tree and the view, and the eye's strip, which the next
//! or previous frame changes by one fragment.

use super::geometry::{regions, strip_angles, Strip};
use crate::bsp::{BspTree, FragId};
use crate::geom::{Aabb, DVec2, Segment};
use std::sync::{Arc, Mutex};

/// Each node's region, as a convex polygon.
type Regions = Arc<super::geometry::Regions>;

#[derive(Default)]
pub struct BspMemo {
    regions: Mutex<Option<(Aabb, Regions)>>,
    strip: Mutex<Option<(usize, Strip)>>,
}

impl BspMemo {
    /// The region each node owns inside `world`.
    pub fn regions(&self, tree: &BspTree, world: &Aabb) -> Regions {
        let mut m = self.regions.lock().unwrap_or_else(|e| e.into_inner());
        match &*m {
            Some((w, r)) if w == world => r.clone(),
            _ => {
                let r = Arc::new(regions(tree, world));
                *m = Some((*world, r.clone()));
                r
            }
        }
    }

    /// Runs `f` on the strip of `columns` columns with `painted` painted. The
    /// columns sweep what the segments show the eye.
    pub fn with_strip<T>(
        &self,
        tree: &BspTree,
        eye: DVec2,
        columns: usize,
        painted: &[FragId],
        f: impl FnOnce(&Strip) -> T,
    ) -> T {
        let mut m = self.strip.lock().unwrap_or_else(|e| e.into_inner());
        let fresh = !matches!(&*m, Some((n, s)) if *n == columns && s.eye == eye);
        if fresh {
            // The final fragments see what the input segments they were cut
            // from see, and there are fewer inputs.
            let inputs: Vec<Segment> = tree
                .frags
                .iter()
                .filter(|f| f.parent.is_none())
                .map(|f| f.seg)
                .collect();
            let angles = strip_angles(&inputs, eye, columns);
            match &mut *m {
                Some((n, s)) => {
                    *n = columns;
                    s.renew(eye, &angles);
                }
                None => *m = Some((columns, Strip::new(eye, angles))),
            }
        }
        let (_, strip) = m.as_mut().expect("just made");
        strip.sync(tree, painted);
        f(strip)
    }

    /// Keeps the regions of a run with the same tree.
    pub fn adopt(&mut self, old: BspMemo) {
        let r = old.regions.into_inner().unwrap_or_else(|e| e.into_inner());
        *self.regions.get_mut().unwrap_or_else(|e| e.into_inner()) = r;
    }
}
