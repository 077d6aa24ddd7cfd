//! The ray query's copy of the tree: only what RayHitSubTree reads, packed
//! tight, so that a query over 100,000 boxes stays in the cache.
//!
//! The tree keeps names, links and both box methods for display. The query
//! needs a node's children (or its polygon), its transform if it has one, and
//! each child's `xfBB`, which sits beside its siblings' so that a group tests
//! all its children from one place. Shapes and transforms, needed only for a
//! hit or a transformed node, sit apart.

use super::{AabbTree, NodeId};
use crate::geom::{Aabb, DAffine2, DVec2};

/// No transform, or no shape.
pub(super) const NONE: u32 = u32::MAX;

/// A node as the query sees it, 8 bytes, beside its sibling's in a [`Pair`].
/// Slots sit in `child_list` order, so a group's children are side by side:
/// testing them reads one run of memory.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Slot {
    /// A group: its children's slots. A leaf: its polygon in `points`.
    pub first: u32,
    /// How many, with the [`LEAF`] and [`FRAMED`] flags.
    meta: u32,
}

/// The slot is a leaf: `first` counts points, not slots.
const LEAF: u32 = 1 << 31;
/// The slot's transform is not the identity (see [`Packed::frame`]).
const FRAMED: u32 = 1 << 30;
/// A leaf whose polygon is its own `xfBB`'s corners, counter-clockwise
/// (from any corner), with no transform: the ray crosses the same directed
/// edges whether they are read from the polygon or from the box beside the
/// slot, so the box's corners stand in for the polygon and the query does not
/// fetch it.
const BOXED: u32 = 1 << 29;

impl Slot {
    #[inline]
    pub fn len(&self) -> u32 {
        self.meta & (BOXED - 1)
    }

    #[inline]
    pub fn is_leaf(&self) -> bool {
        self.meta & LEAF != 0
    }

    #[inline]
    pub fn is_framed(&self) -> bool {
        self.meta & FRAMED != 0
    }

    /// A leaf whose polygon is its box (see [`BOXED`]).
    #[inline]
    pub fn is_boxed(&self) -> bool {
        self.meta & BOXED != 0
    }
}

/// Two neighbouring slots with their `xfBB`s (a binary group's children):
/// 80 bytes, what one pop of a group reads.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(16))]
pub(super) struct Pair {
    pub boxes: [Aabb; 2],
    pub slots: [Slot; 2],
}

/// A transformed node's inverse transform and its own-frame box `BB`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Frame {
    pub inv_xf: DAffine2,
    pub bb: Aabb,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub(super) struct Packed {
    /// One slot per entry of `child_list`, then the root's, two to a pair.
    pub pairs: Vec<Pair>,
    /// How many slots there are.
    len: u32,
    /// Each slot's shape, or [`NONE`]; read only for a hit.
    shapes: Vec<u32>,
    /// Each slot's index into `frames`, or [`NONE`].
    slot_frames: Vec<u32>,
    pub frames: Vec<Frame>,
}

impl Packed {
    /// The root's slot (the last), if there is a root.
    pub fn root(&self) -> Option<u32> {
        self.len.checked_sub(1)
    }

    #[inline]
    pub fn slot(&self, slot: u32) -> Slot {
        self.pairs[slot as usize / 2].slots[slot as usize % 2]
    }

    /// A slot's `xfBB`.
    #[inline]
    pub fn xf_bb(&self, slot: u32) -> &Aabb {
        &self.pairs[slot as usize / 2].boxes[slot as usize % 2]
    }

    /// A leaf slot's shape.
    #[inline]
    pub fn shape(&self, slot: u32) -> u32 {
        self.shapes[slot as usize]
    }

    /// A framed slot's inverse transform and `BB`.
    #[inline]
    pub fn frame(&self, slot: u32) -> &Frame {
        &self.frames[self.slot_frames[slot as usize] as usize]
    }
}

impl AabbTree {
    /// The node in a packed slot.
    #[inline]
    pub(super) fn slot_node(&self, slot: u32) -> NodeId {
        // No panic path, so that an untraced query that never needs the
        // node does not load it.
        let root = self.root.unwrap_or(NodeId(u32::MAX));
        self.child_list.get(slot as usize).copied().unwrap_or(root)
    }

    /// Packs the query's copy, once the boxes are fitted.
    pub(super) fn pack(&mut self) {
        self.packed = self.packed_copy();
    }

    fn packed_copy(&self) -> Packed {
        let ids: Vec<NodeId> = self.child_list.iter().copied().chain(self.root).collect();
        let mut p = Packed {
            pairs: Vec::with_capacity(ids.len().div_ceil(2)),
            len: ids.len() as u32,
            shapes: Vec::with_capacity(ids.len()),
            slot_frames: Vec::with_capacity(ids.len()),
            frames: Vec::new(),
        };
        let mut slot = |id: NodeId| {
            let n = self.node(id);
            let boxes = self.boxes(id);
            let mut meta = n.len;
            assert!(meta < BOXED, "a node with over 2^29 children or points");
            if self.is_identity(id) {
                p.slot_frames.push(NONE);
            } else {
                meta |= FRAMED;
                p.slot_frames.push(p.frames.len() as u32);
                p.frames.push(Frame {
                    inv_xf: self.xf(id).inverse(),
                    bb: boxes.bb,
                });
            }
            if n.shape.is_some() {
                meta |= LEAF;
                let polygon = &self.points[n.first as usize..(n.first + n.len) as usize];
                if meta & FRAMED == 0 && is_box_outline(polygon, &boxes.xf_bb) {
                    meta |= BOXED;
                }
            }
            p.shapes.push(n.shape.map_or(NONE, |s| s.0));
            (boxes.xf_bb, Slot { first: n.first, meta })
        };
        let none = (Aabb::EMPTY, Slot { first: 0, meta: LEAF });
        for two in ids.chunks(2) {
            let a = slot(two[0]);
            let b = two.get(1).map_or(none, |&id| slot(id));
            p.pairs.push(Pair {
                boxes: [a.0, b.0],
                slots: [a.1, b.1],
            });
        }
        p
    }

    /// Whether the packed copy says what the nodes say (for `validate`).
    pub(super) fn packed_agrees(&self) -> bool {
        self.packed_copy() == self.packed
    }
}

/// Whether `polygon` is `bx`'s corners in [`Aabb::corners`]' order, starting
/// at any of them, bit for bit: then its edges, each from one point to the
/// next, are the box's.
fn is_box_outline(polygon: &[DVec2], bx: &Aabb) -> bool {
    let c = bx.corners();
    let same = |a: DVec2, b: DVec2| a.x.to_bits() == b.x.to_bits() && a.y.to_bits() == b.y.to_bits();
    polygon.len() == 4 && (0..4).any(|r| (0..4).all(|i| same(polygon[i], c[(i + r) % 4])))
}

// The query's memory traffic is these sizes: a change that grows them must
// be a decision, not an accident (see docs/architecture.md).
const _: () = assert!(std::mem::size_of::<Slot>() == 8);
const _: () = assert!(std::mem::size_of::<Pair>() == 80);
const _: () = assert!(std::mem::size_of::<crate::aabb::Node>() == 40);
