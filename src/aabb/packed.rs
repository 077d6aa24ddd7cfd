//! The ray query's copy of the tree: only what RayHitSubTree reads, packed
//! tight, so that a query over 100,000 boxes stays in the cache.
//!
//! A [`super::Node`] carries names, both box methods and both transforms for
//! display (hundreds of bytes). The query needs a node's children (or its
//! polygon), its transform if it has one, and each child's `xfBB`, which sits
//! beside its siblings' so that a group tests all its children from one place.

use super::{AabbTree, NodeId};
use crate::geom::{Aabb, DAffine2};

/// No transform, or no shape.
pub(super) const NONE: u32 = u32::MAX;

/// A node as the query sees it, beside its `xfBB` in [`Packed::boxes`].
/// Slots sit in `child_list` order, so a group's children are side by side:
/// testing them reads one run of memory.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Slot {
    /// A group: its children's slots. A leaf: its polygon in `points`.
    pub first: u32,
    pub len: u32,
    /// Index into `Packed::frames`, or [`NONE`] where `xf` is the identity.
    pub frame: u32,
    /// The leaf's shape, or [`NONE`] for a group.
    pub shape: u32,
}

/// The `xfBB`s of two neighbouring slots, on one 64-byte cache line: a
/// binary group's children.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(64))]
pub(super) struct BoxPair(pub [Aabb; 2]);

/// A transformed node's inverse transform and its own-frame box `BB`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Frame {
    pub inv_xf: DAffine2,
    pub bb: Aabb,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub(super) struct Packed {
    /// One slot per entry of `child_list`, then the root's.
    pub slots: Vec<Slot>,
    /// Each slot's `xfBB`, two to a cache line.
    pub boxes: Vec<BoxPair>,
    pub frames: Vec<Frame>,
}

impl Packed {
    /// The root's slot (the last), if there is a root.
    pub fn root(&self) -> Option<u32> {
        self.slots.len().checked_sub(1).map(|i| i as u32)
    }

    /// A slot's `xfBB`.
    #[inline]
    pub fn xf_bb(&self, slot: u32) -> &Aabb {
        &self.boxes[slot as usize / 2].0[slot as usize % 2]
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
        let mut frames = Vec::new();
        let mut slot = |id: NodeId| {
            let n = self.node(id);
            let boxes = self.boxes(id);
            let frame = if self.is_identity(id) {
                NONE
            } else {
                frames.push(Frame {
                    inv_xf: self.xf(id).inverse(),
                    bb: boxes.bb,
                });
                frames.len() as u32 - 1
            };
            (
                boxes.xf_bb,
                Slot {
                    first: n.first,
                    len: n.len,
                    frame,
                    shape: n.shape.map_or(NONE, |s| s.0),
                },
            )
        };
        let (xf_bbs, slots): (Vec<Aabb>, Vec<Slot>) =
            self.child_list.iter().copied().chain(self.root).map(&mut slot).unzip();
        let boxes = xf_bbs
            .chunks(2)
            .map(|c| BoxPair([c[0], c.get(1).copied().unwrap_or(Aabb::EMPTY)]))
            .collect();
        Packed { slots, boxes, frames }
    }

    /// Whether the packed copy says what the nodes say (for `validate`).
    pub(super) fn packed_agrees(&self) -> bool {
        self.packed_copy() == self.packed
    }
}

/// Asks the CPU to start loading `x` into the cache, so that a node's
/// children (or its polygon) arrive while its siblings are tested. A hint
/// only: it changes no result.
#[inline(always)]
pub(super) fn prefetch<T>(x: &T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: a prefetch reads nothing the program sees and cannot fault.
    unsafe {
        std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>((x as *const T).cast());
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = x;
}
