//! Getting an AABB tree: from a scene hierarchy as given, or built over a flat
//! list of shapes by median split ("sort (or quickselect) and split on one
//! axis, repeat for the other").

use super::packed::NONE;
use super::select::{select_nth, Select};
use super::{AabbStep, AabbTree, Axis, BoxMethod, Node, NodeFrame, NodeId, Shape, ShapeId};
use crate::geom::{is_identity, Aabb, DAffine2, DVec2};
use crate::prefetch::prefetch;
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

/// A shape as stored before its node exists, on one cache line: where its
/// name lies, its transform's frame, its own box and its input points
/// (`None`: the corners of `bb`, for a tree over plain boxes).
#[repr(align(64))]
struct Leaf<'a> {
    name: (u32, u32),
    frame: u32,
    bb: Aabb,
    polygon: Option<&'a [DVec2]>,
}

/// What the median split reads.
struct Median<'a> {
    leaves: &'a [Leaf<'a>],
    rule: SplitAxis,
    select: Select,
    /// Groups named so far.
    groups: u32,
}

/// A shape's centroid as the split sorts it: each coordinate's bits mapped
/// to an integer in the same order, and the shape's input index.
#[derive(Clone, Copy)]
struct Centroid {
    key: [u64; 2],
    shape: u32,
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
            SceneNode::Shape { name, xf, polygon } => {
                let sid = ShapeId(self.shapes.len() as u32);
                let leaf = self.store_shape(name, polygon, *xf);
                self.push_leaf(&leaf, sid, parent, depth)
            }
            SceneNode::Group { name, xf, children } => {
                let name = self.push_name(name);
                let frame = self.push_frame(*xf);
                let id = self.push_node(name, frame, parent, depth);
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
        Self::build_median_traced(shapes, rule, Select::Quickselect, method, &mut NoTrace)
    }

    /// As [`AabbTree::build_median`], finding each median by `select`, with
    /// every split and fit traced.
    pub fn build_median_traced<T: Tracer<AabbStep>>(
        shapes: &[ShapeDesc],
        rule: SplitAxis,
        select: Select,
        method: BoxMethod,
        t: &mut T,
    ) -> AabbTree {
        let points = shapes.iter().map(|s| s.polygon.len()).sum();
        Self::median_over(shapes.len(), points, rule, select, method, t, |tree, i| {
            let s = &shapes[i];
            let c = Aabb::from_points(s.polygon.iter().map(|&p| s.xf.transform_point2(p))).center();
            (tree.store_shape(&s.name, &s.polygon, s.xf), c)
        })
    }

    /// A tree over plain boxes, as a ray tracer or a physics engine has them:
    /// the same tree as [`AabbTree::build_median`] over each box as a
    /// rectangle named `b0`, `b1`, ... with no transform, without making
    /// those rectangles first.
    pub fn build_median_boxes(boxes: &[Aabb], rule: SplitAxis, method: BoxMethod) -> AabbTree {
        Self::median_over(
            boxes.len(),
            4 * boxes.len(),
            rule,
            Select::Quickselect,
            method,
            &mut NoTrace,
            |tree, i| {
                let b = boxes[i];
                let c = Aabb::from_points(b.corners().iter().map(|&p| DAffine2::IDENTITY.transform_point2(p))).center();
                (tree.store_box(i as u32, b), c)
            },
        )
    }

    /// The median build over `n` shapes, each stored by `store` (its leaf
    /// and the centroid the split sorts), `points` points in all.
    fn median_over<'a, T: Tracer<AabbStep>>(
        n: usize,
        points: usize,
        rule: SplitAxis,
        select: Select,
        method: BoxMethod,
        t: &mut T,
        mut store: impl FnMut(&mut AabbTree, usize) -> (Leaf<'a>, DVec2),
    ) -> AabbTree {
        let mut tree = AabbTree {
            method,
            ..AabbTree::default()
        };
        let nodes = (2 * n).saturating_sub(1);
        tree.nodes.reserve_exact(nodes);
        tree.bbs.reserve_exact(nodes);
        tree.child_list.reserve_exact(nodes.saturating_sub(1));
        tree.points.reserve_exact(points);
        tree.shapes.reserve_exact(n);
        // One pass over the shapes in input order stores each one's name and
        // transform and sums it up on one line, so that the split, which
        // meets the shapes in tree order, reads one line per leaf.
        let (leaves, mut centroids): (Vec<Leaf>, Vec<Centroid>) = (0..n)
            .map(|i| {
                let (leaf, c) = store(&mut tree, i);
                let key = [total_order(c.x), total_order(c.y)];
                (leaf, Centroid { key, shape: i as u32 })
            })
            .unzip();
        if n > 0 {
            // Shapes keep their input order in `shapes`, whatever the tree does.
            let mut m = Median {
                leaves: &leaves,
                rule,
                select,
                groups: 0,
            };
            tree.root = Some(tree.split(&mut m, &mut centroids, None, 0, t));
        }
        tree.fit(t);
        tree
    }

    fn split<T: Tracer<AabbStep>>(
        &mut self,
        m: &mut Median,
        idx: &mut [Centroid],
        parent: Option<NodeId>,
        depth: u32,
        t: &mut T,
    ) -> NodeId {
        if let [only] = *idx {
            return self.push_leaf(&m.leaves[only.shape as usize], ShapeId(only.shape), parent, depth);
        }
        // These shapes' leaves come soon, in an order the input does not
        // know: start loading them a few levels ahead, then their points.
        if idx.len() <= 32 {
            for c in idx.iter() {
                prefetch(&m.leaves[c.shape as usize]);
            }
        }
        if idx.len() <= 8 {
            for c in idx.iter() {
                m.leaves[c.shape as usize].polygon.and_then(|p| p.first()).map(prefetch);
            }
        }
        let id = self.add_group(m.groups, parent, depth);
        m.groups += 1;
        let axis = match m.rule {
            SplitAxis::Alternate if depth % 2 == 0 => Axis::X,
            SplitAxis::Alternate => Axis::Y,
            SplitAxis::LongestAxis => {
                let (lo, hi) = idx.iter().fold(([u64::MAX; 2], [0; 2]), |(lo, hi), c| {
                    (
                        [lo[0].min(c.key[0]), lo[1].min(c.key[1])],
                        [hi[0].max(c.key[0]), hi[1].max(c.key[1])],
                    )
                });
                let size = |a: usize| from_total_order(hi[a]) - from_total_order(lo[a]);
                if size(1) > size(0) {
                    Axis::Y
                } else {
                    Axis::X
                }
            }
        };
        let a = axis as usize;
        let mid = idx.len() / 2;
        // The median by (coordinate, input index), a total order, so the
        // halves do not depend on how the selection shuffles: quickselect and
        // sort give the same tree. The centroids move with their keys, so the
        // selection reads them side by side in memory.
        let comparisons = select_nth(idx, mid, m.select, |p, q| (p.key[a], p.shape) < (q.key[a], q.shape));
        t.step(AabbStep::Split {
            node: id,
            axis,
            at: from_total_order(idx[mid].key[a]),
            left: mid as u32,
            right: (idx.len() - mid) as u32,
            comparisons,
        });
        // A subtree over k shapes has 2k - 1 nodes, in preorder: the children's
        // ids are known now, and listing them before the subtrees keeps
        // `child_list` in the order of the nodes.
        let (l, r) = (NodeId(id.0 + 1), NodeId(id.0 + 2 * mid as u32));
        self.set_children(id, &[l, r]);
        let (lo, hi) = idx.split_at_mut(mid);
        let l2 = self.split(m, lo, Some(id), depth + 1, t);
        let r2 = self.split(m, hi, Some(id), depth + 1, t);
        debug_assert_eq!((l, r), (l2, r2));
        id
    }

    /// A group a median split made, named `#k`.
    fn add_group(&mut self, k: u32, parent: Option<NodeId>, depth: u32) -> NodeId {
        let start = self.names.len() as u32;
        self.names.push('#');
        push_decimal(&mut self.names, k);
        self.push_node((start, self.names.len() as u32), NONE, parent, depth)
    }

    fn push_node(&mut self, name: (u32, u32), frame: u32, parent: Option<NodeId>, depth: u32) -> NodeId {
        let id = NodeId(self.nodes.len() as u32);
        self.nodes.push(Node {
            name,
            parent,
            depth,
            first: 0,
            len: 0,
            shape: None,
            frame,
        });
        self.bbs.push([Aabb::EMPTY; 2]);
        id
    }

    /// Stores a transform that is not the identity, returning its frame (or
    /// [`NONE`]).
    fn push_frame(&mut self, xf: DAffine2) -> u32 {
        if is_identity(&xf) {
            return NONE;
        }
        self.frames.push(NodeFrame {
            xf,
            xf_bb: [Aabb::EMPTY; 2],
        });
        self.frames.len() as u32 - 1
    }

    /// Appends a name to `names`, returning where it lies.
    fn push_name(&mut self, name: &str) -> (u32, u32) {
        let start = self.names.len() as u32;
        self.names.push_str(name);
        (start, self.names.len() as u32)
    }

    /// Stores the next shape's name and transform; its node and its points
    /// come later, from [`Self::push_leaf`], so that points lie in tree order
    /// (a ray that tests one leaf often tests its sibling).
    fn store_shape<'a>(&mut self, name: &str, polygon: &'a [DVec2], xf: DAffine2) -> Leaf<'a> {
        let leaf = Leaf {
            name: self.push_name(name),
            frame: self.push_frame(xf),
            // The polygon's own box, found here while its points are at hand.
            bb: Aabb::from_points(polygon.iter().copied()),
            polygon: Some(polygon),
        };
        self.shapes.push(Shape {
            node: NodeId(u32::MAX),
            world: 0,
        });
        leaf
    }

    /// Stores box `k` as the rectangle `b<k>`, with no transform.
    fn store_box<'a>(&mut self, k: u32, b: Aabb) -> Leaf<'a> {
        let start = self.names.len() as u32;
        self.names.push('b');
        push_decimal(&mut self.names, k);
        self.shapes.push(Shape {
            node: NodeId(u32::MAX),
            world: 0,
        });
        Leaf {
            name: (start, self.names.len() as u32),
            frame: NONE,
            // The corners' box: the box itself.
            bb: Aabb::from_points(b.corners()),
            polygon: None,
        }
    }

    /// The geometry node of a stored shape.
    fn push_leaf(&mut self, leaf: &Leaf, sid: ShapeId, parent: Option<NodeId>, depth: u32) -> NodeId {
        let id = self.push_node(leaf.name, leaf.frame, parent, depth);
        let n = &mut self.nodes[id.0 as usize];
        let first = self.points.len() as u32;
        match leaf.polygon {
            Some(p) => self.points.extend_from_slice(p),
            None => self.points.extend_from_slice(&leaf.bb.corners()),
        }
        (n.first, n.len, n.shape) = (first, self.points.len() as u32 - first, Some(sid));
        self.bbs[id.0 as usize] = [leaf.bb; 2];
        self.shapes[sid.0 as usize].node = id;
        id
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
            s.world = world[s.node.0 as usize];
        }
        self.world_maps = maps.iter().map(|m| m.inverse()).collect();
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

/// The inverse of [`total_order`].
#[inline]
fn from_total_order(k: u64) -> f64 {
    let b = (k ^ (1 << 63)) as i64;
    f64::from_bits((b ^ ((((b >> 63) as u64) >> 1) as i64)) as u64)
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
                assert_eq!(super::from_total_order(super::total_order(a)).to_bits(), a.to_bits());
            }
        }
    }
}
