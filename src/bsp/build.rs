//! Building a BSP tree: pick a splitter, classify every other segment against
//! its line, cut the ones that span it, and repeat on each side.

use super::{Branch, BspStep, BspTree, FragId, Fragment, Node, NodeId};
use crate::geom::{orient, DVec2, Segment};
use crate::rng::SplitMix64;
use crate::trace::{NoTrace, Tracer};
use serde::Serialize;

/// How each node picks its splitter from its list of segments.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case", tag = "rule")]
pub enum SplitRule {
    /// The first segment of the current list.
    #[default]
    First,
    /// A seeded random segment of the list, as the slides suggest ("use random
    /// polygon for splitting plane"). One generator serves the whole build.
    Random { seed: u64 },
    /// The segment whose line cuts the fewest others in the list; ties go to
    /// the earliest.
    LeastSplits,
}

/// Where a segment lies relative to a splitter's line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Class {
    /// On the left of the directed splitter (or touching the line at one end).
    Front,
    /// On the right.
    Back,
    /// On the line itself: it stays at the node.
    On,
    /// Crossing the line: it is cut in two.
    Spanning,
}

/// Classifies `s` against the line through `line.a → line.b`, returning the
/// class and the orientation values of its two end points.
#[inline]
pub fn classify(line: &Segment, s: &Segment) -> (Class, f64, f64) {
    let da = orient(line.a, line.b, s.a);
    let db = orient(line.a, line.b, s.b);
    let class = if da == 0.0 && db == 0.0 {
        Class::On
    } else if da >= 0.0 && db >= 0.0 {
        Class::Front
    } else if da <= 0.0 && db <= 0.0 {
        Class::Back
    } else {
        Class::Spanning
    };
    (class, da, db)
}

/// A list still to be turned into a subtree, and where to hang it.
struct Pending {
    list: Vec<FragId>,
    parent: Option<NodeId>,
    branch: Branch,
}

impl BspTree {
    /// Builds the tree over named segments (untraced).
    pub fn build<I>(segments: I, rule: SplitRule) -> BspTree
    where
        I: IntoIterator<Item = (String, Segment)>,
    {
        Self::build_traced(segments, rule, &mut NoTrace)
    }

    /// Builds the tree, reporting each choice, classification and cut. The
    /// front side of a node is built before its back side. A tracer that is
    /// [`Tracer::full`] stops the build: cuts can make the tree grow as the
    /// square of its segments, and a refused run should not build it all.
    pub fn build_traced<I, T>(segments: I, rule: SplitRule, t: &mut T) -> BspTree
    where
        I: IntoIterator<Item = (String, Segment)>,
        T: Tracer<BspStep>,
    {
        let mut tree = BspTree::default();
        let segments = segments.into_iter();
        // Cuts add pieces: random segments end with about three fragments
        // each, and a node per fragment. Room for that up front saves the
        // arenas regrowing (and copying) several times over; past a few
        // hundred thousand, doubling costs less than room never used.
        let n = segments.size_hint().0;
        let room = (3 * n).min(n + 300_000);
        tree.frags.reserve(room);
        tree.nodes.reserve(room);
        tree.node_frags.reserve(room);
        tree.node_lines.reserve(room);
        for (i, (name, seg)) in segments.enumerate() {
            tree.frags.push(Fragment {
                name,
                seg,
                line: seg,
                source: i as u32,
                parent: None,
                pieces: None,
                node: None,
            });
        }
        let mut rng = match rule {
            SplitRule::Random { seed } => Some(SplitMix64::new(seed)),
            _ => None,
        };
        let mut work = vec![Pending {
            list: (0..tree.frags.len() as u32).map(FragId).collect(),
            parent: None,
            branch: Branch::Root,
        }];
        while let Some(Pending { list, parent, branch }) = work.pop() {
            if t.full() {
                break;
            }
            let parent_frag = parent.map(|p| tree.splitter(p));
            if list.is_empty() {
                if let Some(p) = parent_frag {
                    t.step(BspStep::Empty { node: p, branch });
                }
                continue;
            }
            let pick = match (rule, rng.as_mut()) {
                (SplitRule::Random { .. }, Some(rng)) => rng.below(list.len()),
                (SplitRule::LeastSplits, _) => tree.fewest_splits(&list, t),
                _ => 0,
            };
            let splitter = list[pick];
            let id = NodeId(tree.nodes.len() as u32);
            t.step(BspStep::Split {
                node: splitter,
                parent: parent_frag,
                branch,
                count: list.len() as u32,
            });
            let line = tree.frag(splitter).line;
            let (mut front, mut back, mut on) = (Vec::new(), Vec::new(), Vec::new());
            for (k, &f) in list.iter().enumerate() {
                if k == pick {
                    continue;
                }
                let seg = tree.frag(f).seg;
                let (class, da, db) = classify(&line, &seg);
                t.step(BspStep::Classify {
                    node: splitter,
                    frag: f,
                    class,
                    a: da,
                    b: db,
                });
                match class {
                    Class::On => on.push(f),
                    Class::Front => front.push(f),
                    Class::Back => back.push(f),
                    Class::Spanning => {
                        let ([fp, bp], at) = tree.cut(f, da, db);
                        t.spend(2 * tree.frag(fp).name.len());
                        t.step(BspStep::Cut {
                            node: splitter,
                            frag: f,
                            front: fp,
                            back: bp,
                            at,
                        });
                        front.push(fp);
                        back.push(bp);
                    }
                }
            }
            let depth = parent.map_or(0, |p| tree.node(p).depth + 1);
            let frags_start = tree.node_frags.len() as u32;
            tree.node_frags.push(splitter);
            tree.node_frags.extend_from_slice(&on);
            for &f in std::iter::once(&splitter).chain(&on) {
                tree.frags[f.0 as usize].node = Some(id);
            }
            tree.node_lines.push(tree.frags[splitter.0 as usize].line);
            tree.nodes.push(Node {
                frags_start,
                frags_len: 1 + on.len() as u32,
                front: None,
                back: None,
                parent,
                depth,
            });
            match (parent, branch) {
                (Some(p), Branch::Front) => tree.nodes[p.0 as usize].front = Some(id),
                (Some(p), Branch::Back) => tree.nodes[p.0 as usize].back = Some(id),
                _ => tree.root = Some(id),
            }
            work.push(Pending {
                list: back,
                parent: Some(id),
                branch: Branch::Back,
            });
            work.push(Pending {
                list: front,
                parent: Some(id),
                branch: Branch::Front,
            });
        }
        tree.pack_walk();
        tree
    }

    /// The index in `list` of the segment whose line cuts the fewest others.
    fn fewest_splits<T: Tracer<BspStep>>(&self, list: &[FragId], t: &mut T) -> usize {
        let mut best = (usize::MAX, 0);
        for (i, &c) in list.iter().enumerate() {
            let line = self.frag(c).line;
            let splits = list
                .iter()
                .enumerate()
                .filter(|&(j, &f)| j != i && classify(&line, &self.frag(f).seg).0 == Class::Spanning)
                .count();
            t.step(BspStep::Candidate {
                frag: c,
                splits: splits as u32,
            });
            if splits < best.0 {
                best = (splits, i);
            }
        }
        best.1
    }

    /// Cuts fragment `f` where it crosses the line, given the orientation
    /// values of its ends. Returns the front piece and the back piece (both
    /// keep the direction of `f`) and the cut point.
    fn cut(&mut self, f: FragId, da: f64, db: f64) -> ([FragId; 2], DVec2) {
        let parent = self.frag(f);
        let (seg, line, source) = (parent.seg, parent.line, parent.source);
        let p = seg.at(da / (da - db));
        let first = Segment::new(seg.a, p);
        let second = Segment::new(p, seg.b);
        let (front, back) = if da > 0.0 { (first, second) } else { (second, first) };
        let mut piece = |seg: Segment, suffix: char| {
            let id = FragId(self.frags.len() as u32);
            let mut name = String::with_capacity(self.frags[f.0 as usize].name.len() + 1);
            name.push_str(&self.frags[f.0 as usize].name);
            name.push(suffix);
            self.frags.push(Fragment {
                name,
                seg,
                line,
                source,
                parent: Some(f),
                pieces: None,
                node: None,
            });
            id
        };
        let ids = [piece(front, '+'), piece(back, '-')];
        self.frags[f.0 as usize].pieces = Some(ids);
        (ids, p)
    }
}
