//! The invariants of a built BSP tree.

use super::{BspTree, FragId, NodeId};
use crate::geom::{orient, Segment};

impl BspTree {
    /// Checks the tree: every fragment lies on the correct side of every
    /// ancestor's line, collinear fragments lie on their node's line, each
    /// uncut fragment sits at exactly one node, and each cut fragment's pieces
    /// join up to it.
    pub fn validate(&self) -> Result<(), String> {
        let mut held = vec![0u32; self.frags.len()];
        for (i, node) in self.nodes.iter().enumerate() {
            let id = NodeId(i as u32);
            let line = self.line(id);
            if line != self.frag(self.splitter(id)).line {
                return Err(format!(
                    "node {} keeps a line that is not its splitter's",
                    self.node_name(id)
                ));
            }
            for &f in self.node_frags(id) {
                held[f.0 as usize] += 1;
                let (s, size) = (self.frag(f).seg, self.source_size(f));
                if !near_zero(&line, &s, size, orient(line.a, line.b, s.a))
                    || !near_zero(&line, &s, size, orient(line.a, line.b, s.b))
                {
                    return Err(format!(
                        "{} is not on the line of node {}",
                        self.frag(f).name,
                        self.node_name(id)
                    ));
                }
                if self.frag(f).node != Some(id) {
                    return Err(format!("{} does not know its node", self.frag(f).name));
                }
            }
            for (child, sign) in [(node.front, 1.0), (node.back, -1.0)] {
                let Some(child) = child else { continue };
                if self.node(child).parent != Some(id) {
                    return Err(format!("node {} has the wrong parent", self.node_name(child)));
                }
                let mut stack = vec![child];
                while let Some(n) = stack.pop() {
                    for &f in self.node_frags(n) {
                        let (s, size) = (self.frag(f).seg, self.source_size(f));
                        for p in [s.a, s.b] {
                            let v = orient(line.a, line.b, p) * sign;
                            if v < 0.0 && !near_zero(&line, &s, size, v) {
                                return Err(format!(
                                    "{} is on the wrong side of node {}: its end {p} is {:e} off the line",
                                    self.frag(f).name,
                                    self.node_name(id),
                                    -v / line.length()
                                ));
                            }
                        }
                    }
                    stack.extend(self.node(n).front);
                    stack.extend(self.node(n).back);
                }
            }
        }
        for (i, f) in self.frags.iter().enumerate() {
            match f.pieces {
                None if held[i] != 1 => return Err(format!("{} is held by {} nodes", f.name, held[i])),
                Some(_) if held[i] != 0 => return Err(format!("{} was cut but is still held", f.name)),
                Some([a, b]) => self.check_pieces(FragId(i as u32), a, b)?,
                None => {}
            }
        }
        if !self.parents_first() {
            return Err("a node comes before its parent".into());
        }
        if self.walk_copy() != self.walk {
            return Err("the traversal's packed copy disagrees with the nodes".into());
        }
        Ok(())
    }

    /// The largest coordinate of the lesson's segment that `f` is a piece of.
    fn source_size(&self, f: FragId) -> f64 {
        let src = self.frags[self.frag(f).source as usize].seg;
        src.a.abs().max(src.b.abs()).max_element()
    }

    fn check_pieces(&self, f: FragId, a: FragId, b: FragId) -> Result<(), String> {
        let (whole, pa, pb) = (self.frag(f).seg, self.frag(a).seg, self.frag(b).seg);
        // In either order along the segment: a cut that rounds onto an end
        // leaves a piece of length zero at it, and which piece that is tells
        // nothing about the order.
        let joins = |p: Segment, q: Segment| p.a == whole.a && p.b == q.a && q.b == whole.b;
        let joined = joins(pa, pb) || joins(pb, pa);
        if !joined {
            return Err(format!("the pieces of {} do not join up to it", self.frag(f).name));
        }
        Ok(())
    }
}

/// Whether an orientation value is zero up to rounding, relative to the sizes
/// involved.
/// Whether an orientation value `v` of an end of `s` against `line` is zero
/// but for rounding. A cut piece's end is computed on the segment it came
/// from, so it is off by rounding in proportion to that segment's
/// coordinates (`size`), however close the end lies to the line.
fn near_zero(line: &Segment, s: &Segment, size: f64, v: f64) -> bool {
    let reach = (s.a - line.a).length().max((s.b - line.a).length());
    // As a distance from the line: a product of the line's length and the
    // tolerance underflows for a line 1e-316 long.
    v == 0.0 || v.abs() / line.length() <= 1e-9 * reach.max(size).max(1.0)
}
