//! Getting an AABB tree: from a scene hierarchy as given, or built over a flat
//! list of shapes by median split ("sort (or quickselect) and split on one
//! axis, repeat for the other").

use super::packed::NONE;
use super::{AabbStep, AabbTree, Axis, BoxMethod, Node, NodeFrame, NodeId, Shape, ShapeId};
use crate::geom::{is_identity, Aabb, DAffine2, DVec2};
use crate::trace::{NoTrace, Tracer};
use serde::{Deserialize, Serialize};

/// A polygon with the transform that places it in the world.
#[derive(Clone, Debug, PartialEq)]
pub struct ShapeDesc {
    pub name: String,
    pub polygon: Vec<DVec2>,
    pub xf: DAffine2,
}

/// A node of a scene hierarchy: a group of children or a polygon, with the
/// transform that maps it into its parent's frame.
#[derive(Clone, Debug, PartialEq)]
pub enum SceneNode {
    Group {
        name: String,
        xf: DAffine2,
        children: Vec<SceneNode>,
    },
    Shape {
        name: String,
        xf: DAffine2,
        polygon: Vec<DVec2>,
    },
}

/// Which axis a median split cuts at each level.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SplitAxis {
    /// x at even depths, y at odd ones.
    #[default]
    Alternate,
    /// The longer side of the box around the centroids (x on a tie).
    LongestAxis,
}

impl AabbTree {
    /// The tree of a scene hierarchy, node for node.
    pub fn from_hierarchy(root: &SceneNode, method: BoxMethod) -> AabbTree {
        Self::from_hierarchy_traced(root, method, &mut NoTrace)
    }

    pub fn from_hierarchy_traced<T: Tracer<AabbStep>>(root: &SceneNode, method: BoxMethod, t: &mut T) -> AabbTree {
        let mut tree = AabbTree {
            method,
            ..AabbTree::default()
        };
        tree.root = Some(tree.add_scene(root, None, 0));
        tree.fit(t);
        tree
    }

    fn add_scene(&mut self, s: &SceneNode, parent: Option<NodeId>, depth: u32) -> NodeId {
        match s {
            SceneNode::Shape { name, xf, polygon } => self.add_leaf(name, *xf, polygon, parent, depth),
            SceneNode::Group { name, xf, children } => {
                let id = self.add_node(name, *xf, parent, depth);
                let kids: Vec<NodeId> = children
                    .iter()
                    .map(|c| self.add_scene(c, Some(id), depth + 1))
                    .collect();
                self.set_children(id, &kids);
                id
            }
        }
    }

    /// Builds a tree over a flat list of shapes by median split of their
    /// centroids (the centres of their world boxes). Leaves are the shapes,
    /// with their transforms; groups have the identity and are named `#0`,
    /// `#1`, ... in preorder.
    pub fn build_median(shapes: &[ShapeDesc], rule: SplitAxis, method: BoxMethod) -> AabbTree {
        Self::build_median_traced(shapes, rule, method, &mut NoTrace)
    }

    pub fn build_median_traced<T: Tracer<AabbStep>>(
        shapes: &[ShapeDesc],
        rule: SplitAxis,
        method: BoxMethod,
        t: &mut T,
    ) -> AabbTree {
        let mut tree = AabbTree {
            method,
            ..AabbTree::default()
        };
        let nodes = (2 * shapes.len()).saturating_sub(1);
        tree.nodes.reserve_exact(nodes);
        tree.bbs.reserve_exact(nodes);
        tree.child_list.reserve_exact(nodes.saturating_sub(1));
        tree.points.reserve_exact(shapes.iter().map(|s| s.polygon.len()).sum());
        tree.shapes.reserve_exact(shapes.len());
        let centroids: Vec<DVec2> = shapes
            .iter()
            .map(|s| Aabb::from_points(s.polygon.iter().map(|&p| s.xf.transform_point2(p))).center())
            .collect();
        // Shapes keep their input order in `shapes`, whatever the tree does.
        let mut order: Vec<u32> = (0..shapes.len() as u32).collect();
        let mut groups = 0;
        if !shapes.is_empty() {
            let mut leaf_of = vec![NodeId(0); shapes.len()];
            let root = tree.split(
                &centroids,
                &mut order,
                rule,
                None,
                0,
                &mut groups,
                &mut leaf_of,
                &mut Vec::with_capacity(shapes.len()),
                t,
            );
            tree.root = Some(root);
            for (i, s) in shapes.iter().enumerate() {
                tree.place_leaf(leaf_of[i], &s.name, s.xf);
                tree.attach_shape(leaf_of[i], ShapeId(i as u32), &s.polygon);
            }
        }
        tree.fit(t);
        tree
    }

    #[allow(clippy::too_many_arguments)]
    fn split<T: Tracer<AabbStep>>(
        &mut self,
        centroids: &[DVec2],
        idx: &mut [u32],
        rule: SplitAxis,
        parent: Option<NodeId>,
        depth: u32,
        groups: &mut u32,
        leaf_of: &mut [NodeId],
        keys: &mut Vec<u128>,
        t: &mut T,
    ) -> NodeId {
        if let [only] = *idx {
            // Named and placed by the pass over the shapes that follows, which
            // reads them in input order.
            let id = self.add_node("", DAffine2::IDENTITY, parent, depth);
            leaf_of[only as usize] = id;
            return id;
        }
        let id = self.add_group(*groups, parent, depth);
        *groups += 1;
        let axis = match rule {
            SplitAxis::Alternate if depth % 2 == 0 => Axis::X,
            SplitAxis::Alternate => Axis::Y,
            SplitAxis::LongestAxis => {
                let b = Aabb::from_points(idx.iter().map(|&i| centroids[i as usize]));
                if b.size().y > b.size().x {
                    Axis::Y
                } else {
                    Axis::X
                }
            }
        };
        let a = axis as usize;
        let mid = idx.len() / 2;
        // Quickselect: the median by (coordinate, input index), a total order,
        // so the halves do not depend on how the selection shuffles. Each key
        // is that pair in one integer, so the selection compares integers
        // side by side in memory.
        keys.clear();
        keys.extend(
            idx.iter()
                .map(|&i| (total_order(centroids[i as usize][a]) as u128) << 32 | i as u128),
        );
        keys.select_nth_unstable(mid);
        for (i, &k) in idx.iter_mut().zip(keys.iter()) {
            *i = k as u32;
        }
        t.step(AabbStep::Split {
            node: id,
            axis,
            at: centroids[idx[mid] as usize][a],
            left: mid as u32,
            right: (idx.len() - mid) as u32,
        });
        // A subtree over k shapes has 2k - 1 nodes, in preorder: the children's
        // ids are known now, and listing them before the subtrees keeps
        // `child_list` in the order of the nodes.
        let (l, r) = (NodeId(id.0 + 1), NodeId(id.0 + 2 * mid as u32));
        self.set_children(id, &[l, r]);
        let (lo, hi) = idx.split_at_mut(mid);
        let next = depth + 1;
        let l2 = self.split(centroids, lo, rule, Some(id), next, groups, leaf_of, keys, t);
        let r2 = self.split(centroids, hi, rule, Some(id), next, groups, leaf_of, keys, t);
        debug_assert_eq!((l, r), (l2, r2));
        id
    }

    fn add_node(&mut self, name: &str, xf: DAffine2, parent: Option<NodeId>, depth: u32) -> NodeId {
        let name = self.push_name(name);
        self.push_node(name, xf, parent, depth)
    }

    /// A group a median split made, named `#k`.
    fn add_group(&mut self, k: u32, parent: Option<NodeId>, depth: u32) -> NodeId {
        let start = self.names.len() as u32;
        self.names.push('#');
        push_decimal(&mut self.names, k);
        self.push_node((start, self.names.len() as u32), DAffine2::IDENTITY, parent, depth)
    }

    fn push_node(&mut self, name: (u32, u32), xf: DAffine2, parent: Option<NodeId>, depth: u32) -> NodeId {
        let id = NodeId(self.nodes.len() as u32);
        self.nodes.push(Node {
            name,
            parent,
            depth,
            first: 0,
            len: 0,
            shape: None,
            frame: NONE,
        });
        self.bbs.push([Aabb::EMPTY; 2]);
        self.set_xf(id, xf);
        id
    }

    /// Gives a node its transform; only one that is not the identity is
    /// stored.
    fn set_xf(&mut self, id: NodeId, xf: DAffine2) {
        let n = &mut self.nodes[id.0 as usize];
        if is_identity(&xf) {
            n.frame = NONE;
        } else {
            n.frame = self.frames.len() as u32;
            self.frames.push(NodeFrame {
                xf,
                xf_bb: [Aabb::EMPTY; 2],
            });
        }
    }

    /// Appends a name to `names`, returning where it lies.
    fn push_name(&mut self, name: &str) -> (u32, u32) {
        let start = self.names.len() as u32;
        self.names.push_str(name);
        (start, self.names.len() as u32)
    }

    /// Names a leaf that `split` made and gives it its transform.
    fn place_leaf(&mut self, id: NodeId, name: &str, xf: DAffine2) {
        self.nodes[id.0 as usize].name = self.push_name(name);
        self.set_xf(id, xf);
    }

    fn add_leaf(&mut self, name: &str, xf: DAffine2, polygon: &[DVec2], parent: Option<NodeId>, depth: u32) -> NodeId {
        let id = self.add_node(name, xf, parent, depth);
        let sid = ShapeId(self.shapes.len() as u32);
        self.attach_shape(id, sid, polygon);
        id
    }

    /// Gives node `id` the polygon of shape `sid` (shapes are attached in
    /// ShapeId order).
    fn attach_shape(&mut self, id: NodeId, sid: ShapeId, polygon: &[DVec2]) {
        debug_assert_eq!(sid.0 as usize, self.shapes.len());
        self.shapes.push(Shape {
            node: id,
            world_to_local: DAffine2::IDENTITY,
        });
        let n = &mut self.nodes[id.0 as usize];
        (n.first, n.len) = (self.points.len() as u32, polygon.len() as u32);
        n.shape = Some(sid);
        self.points.extend_from_slice(polygon);
        // The polygon's own box, found here while its points are at hand.
        self.bbs[id.0 as usize] = [Aabb::from_points(polygon.iter().copied()); 2];
    }

    fn set_children(&mut self, id: NodeId, kids: &[NodeId]) {
        let n = &mut self.nodes[id.0 as usize];
        n.first = self.child_list.len() as u32;
        n.len = kids.len() as u32;
        self.child_list.extend_from_slice(kids);
    }

    /// Fits every node's boxes by both methods, children before parents, and
    /// records each shape's world-to-local map.
    fn fit<T: Tracer<AabbStep>>(&mut self, t: &mut T) {
        let mut scratch = Vec::new();
        for i in (0..self.nodes.len()).rev() {
            let id = NodeId(i as u32);
            let bb = match self.nodes[i].shape {
                // Boxed when the polygon was attached.
                Some(_) => self.bbs[i],
                None => self.children(id).iter().fold([Aabb::EMPTY; 2], |[r, s], &c| {
                    let xf_bb = self.frame(c).map_or(self.bbs[c.0 as usize], |f| f.xf_bb);
                    [r.union(&xf_bb[0]), s.union(&xf_bb[1])]
                }),
            };
            self.bbs[i] = bb;
            let xf_bb = match self.frame(id) {
                None => bb,
                Some(f) => {
                    let xf = f.xf;
                    scratch.clear();
                    self.gather(id, xf, &mut scratch);
                    let xf_bb = [Aabb::from_points(scratch.iter().copied()), bb[1].transformed(&xf)];
                    self.frames[self.nodes[i].frame as usize].xf_bb = xf_bb;
                    xf_bb
                }
            };
            t.step(AabbStep::Fit {
                node: id,
                refit_area: xf_bb[0].area(),
                transformed_area: xf_bb[1].area(),
            });
        }
        // Each node's map to the world, parents first (ids are in preorder),
        // as an index into the distinct maps: a node whose transform is the
        // identity shares its parent's.
        let mut maps = vec![DAffine2::IDENTITY];
        let mut world: Vec<u32> = Vec::with_capacity(self.nodes.len());
        for n in &self.nodes {
            let up = n.parent.map_or(0, |p| world[p.0 as usize]);
            world.push(match self.frames.get(n.frame as usize) {
                None => up,
                Some(f) => {
                    maps.push(maps[up as usize] * f.xf);
                    maps.len() as u32 - 1
                }
            });
        }
        for s in &mut self.shapes {
            s.world_to_local = maps[world[s.node.0 as usize] as usize].inverse();
        }
        self.pack();
    }

    /// All geometry points below `id`, mapped by `m` from `id`'s frame.
    pub(super) fn gather(&self, id: NodeId, m: DAffine2, out: &mut Vec<DVec2>) {
        match self.node(id).shape {
            Some(s) => out.extend(self.polygon(s).iter().map(|&p| m.transform_point2(p))),
            None => {
                for &c in self.children(id) {
                    let cm = self.frame(c).map_or(m, |f| m * f.xf);
                    self.gather(c, cm, out);
                }
            }
        }
    }
}

/// Appends `k` in decimal.
fn push_decimal(s: &mut String, k: u32) {
    let mut digits = [0u8; 10];
    let mut i = digits.len();
    let mut k = k;
    loop {
        i -= 1;
        digits[i] = b'0' + (k % 10) as u8;
        k /= 10;
        if k == 0 {
            break;
        }
    }
    s.extend(digits[i..].iter().map(|&d| d as char));
}

/// `x`'s bits, mapped so that unsigned order is `f64::total_cmp`'s order.
#[inline]
fn total_order(x: f64) -> u64 {
    let b = x.to_bits() as i64;
    let b = b ^ ((((b >> 63) as u64) >> 1) as i64);
    (b as u64) ^ (1 << 63)
}

#[cfg(test)]
mod tests {
    #[test]
    fn total_order_agrees_with_total_cmp() {
        let xs = [
            f64::NEG_INFINITY,
            -1e300,
            -2.5,
            -1e-310,
            -0.0,
            0.0,
            1e-310,
            3.0,
            1e300,
            f64::INFINITY,
        ];
        for a in xs {
            for b in xs {
                assert_eq!(
                    super::total_order(a).cmp(&super::total_order(b)),
                    a.total_cmp(&b),
                    "{a} vs {b}"
                );
            }
        }
    }
}
