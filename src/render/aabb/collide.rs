//! Frames of a collide lesson: the tree descended against itself. The
//! scene shows the world boxes of the pair on top of the stack, what their
//! test decided, and the pairs of objects found to collide; the tree shows
//! the pair's two nodes; the stack holds pairs.

use super::super::canvas::{Canvas, Marker, View};
use super::super::display::{Anchor, Dash, Pt, Rect, Stroke};
use super::super::layout::{self, Layout};
use super::super::legend::{self, Swatch};
use super::super::source::{Drawn, StepCtx};
use super::super::theme::Theme;
use super::super::tree::{self, Look};
use super::panels::tree_shape;
use crate::aabb::{AabbStep, NodeId};
use crate::geom::{Aabb, DVec2};
use crate::run::CollideRun;
use crate::trace::{Effect, Facts};

/// The slides' recursion, as the descent runs it on a stack of pairs.
const COLLIDE: &[&str] = &[
    "CollideSubTrees(A, B)",
    "  If A is B",
    "    If A is group",
    "      Foreach two children c1, c2: CollideSubTrees(c1, c2)",
    "      Foreach child c: CollideSubTrees(c, c)",
    "  Else If BoxesOverlap(A.box, B.box)",
    "    If A and B are leaves",
    "      If ShapesOverlap(A.geom, B.geom): report (A, B)",
    "    Else Foreach child c of the larger box:",
    "      CollideSubTrees(c, the other)",
];

/// The tests so far.
#[derive(Default)]
pub struct CollideFacts {
    box_tests: usize,
    shape_tests: usize,
    /// The pairs found so far, as their nodes.
    found: Vec<(NodeId, NodeId)>,
}

pub enum CollideUndo {
    Nothing,
    Box,
    Shapes(bool),
}

impl Facts<AabbStep> for CollideFacts {
    type Undo = CollideUndo;

    fn apply(&mut self, _: usize, step: &AabbStep) -> CollideUndo {
        match *step {
            AabbStep::TestPairBox { .. } => {
                self.box_tests += 1;
                CollideUndo::Box
            }
            AabbStep::TestPairShapes { a, b, hit, .. } => {
                self.shape_tests += 1;
                if hit {
                    self.found.push((a, b));
                }
                CollideUndo::Shapes(hit)
            }
            _ => CollideUndo::Nothing,
        }
    }

    fn undo(&mut self, u: CollideUndo) {
        match u {
            CollideUndo::Nothing => {}
            CollideUndo::Box => self.box_tests -= 1,
            CollideUndo::Shapes(hit) => {
                self.shape_tests -= 1;
                if hit {
                    self.found.pop();
                }
            }
        }
    }
}

impl CollideFacts {
    /// Box pair tests and shape pair tests so far.
    pub fn counts(&self) -> (usize, usize) {
        (self.box_tests, self.shape_tests)
    }

    /// The pairs found so far, as their leaves.
    pub fn found(&self) -> &[(NodeId, NodeId)] {
        &self.found
    }
}

/// The pair a step is about.
fn pair_of(step: Option<&AabbStep>) -> Option<(NodeId, NodeId)> {
    match *step? {
        AabbStep::PushPair { a, b, .. }
        | AabbStep::PopPair { a, b, .. }
        | AabbStep::TestPairBox { a, b, .. }
        | AabbStep::TestPairShapes { a, b, .. } => Some((a, b)),
        _ => None,
    }
}

impl Drawn for CollideRun {
    type Step = AabbStep;
    type Facts = CollideFacts;
    type Memo = super::WorldPolys;

    fn question(&self, _: Effect) -> &'static str {
        "Which two objects are found to collide next?"
    }

    fn answer_hint(&self) -> &'static str {
        "Click either of them, in the scene or the tree."
    }

    /// A pair's pops only follow the stack, which shows them; which pairs
    /// collide is the lesson's question.
    fn predicts_pops(&self) -> bool {
        false
    }

    /// The pair, or either of its objects.
    fn accepts(&self, answer: u32, code: u32) -> bool {
        code == answer || self.pair(answer).is_some_and(|(a, b)| code == a.0 || code == b.0)
    }

    fn item_name(&self, code: u32) -> String {
        match self.pair(code) {
            Some((a, b)) => format!("{}|{}", self.tree.name(a), self.tree.name(b)),
            None if (code as usize) < self.tree.nodes.len() => self.tree.name(NodeId(code)).to_string(),
            None => format!("#{code}"),
        }
    }

    /// The frames start from the built tree (built as in the median-split
    /// lessons); the trace keeps its build.
    fn build(&self) -> &[AabbStep] {
        &[]
    }

    fn query(&self) -> &[AabbStep] {
        &self.query
    }

    fn caption(&self, cx: &StepCtx<'_, Self>) -> String {
        caption(self, cx)
    }

    fn draw(&self, c: &mut Canvas, lay: &Layout, cx: &StepCtx<'_, Self>, hot: Option<u32>) {
        draw(c, lay, self, cx, hot)
    }

    fn tree_shape(&self) -> tree::Shape {
        tree_shape(&self.tree)
    }
}

fn caption(run: &CollideRun, cx: &StepCtx<CollideRun>) -> String {
    let tree = &run.tree;
    let n = |id: NodeId| tree.name(id).to_string();
    let leaf = |id: NodeId| tree.children(id).is_empty();
    let mut s = match cx.step.copied() {
        None => return String::new(),
        Some(AabbStep::PushPair { a, b, .. }) if a == b => {
            format!("Push {}|{}: {} against itself comes later.", n(a), n(b), n(a))
        }
        Some(AabbStep::PushPair { a, b, .. }) => format!("Push {}|{}: CollideSubTrees({}, {}) comes later.", n(a), n(b), n(a), n(b)),
        Some(AabbStep::PopPair { a, b, .. }) if a == b => {
            if leaf(a) {
                format!("Pop {}|{}: a single object cannot collide with itself.", n(a), n(b))
            } else {
                format!(
                    "Pop {}|{}: {} against itself. Pair up its children, each two and each with itself.",
                    n(a),
                    n(b),
                    n(a)
                )
            }
        }
        Some(AabbStep::PopPair { a, b, .. }) => format!("Pop {}|{}: CollideSubTrees({}, {}).", n(a), n(b), n(a), n(b)),
        Some(AabbStep::TestPairBox { a, b, hit: false, .. }) => format!(
            "BoxesOverlap({}, {}): no. Two objects cannot collide if their bounding shapes don't overlap: no pair below {} and {} is tested.",
            n(a),
            n(b),
            n(a),
            n(b)
        ),
        Some(AabbStep::TestPairBox { a, b, hit: true, .. }) => {
            if leaf(a) && leaf(b) {
                format!(
                    "BoxesOverlap({}, {}): yes, and both are objects: test their shapes.",
                    n(a),
                    n(b)
                )
            } else {
                let boxes = &run.boxes;
                let (ba, bb) = (boxes[a.0 as usize], boxes[b.0 as usize]);
                let larger = if leaf(b) || (!leaf(a) && ba.area() >= bb.area()) { a } else { b };
                format!(
                    "BoxesOverlap({}, {}): yes. Descend into the larger box, {}: each of its children against the other.",
                    n(a),
                    n(b),
                    n(larger)
                )
            }
        }
        Some(AabbStep::TestPairShapes { a, b, hit: true, .. }) => {
            format!("ShapesOverlap({}, {}): yes, they collide. Report the pair.", n(a), n(b))
        }
        Some(AabbStep::TestPairShapes { a, b, hit: false, .. }) => format!(
            "ShapesOverlap({}, {}): no. Their boxes overlap, but the shapes do not touch.",
            n(a),
            n(b)
        ),
        Some(_) => String::new(),
    };
    if cx.is_last() {
        let (boxes, shapes) = cx.query_facts.counts();
        let found = cx.query_facts.found().len();
        s.push_str(&format!(
            " Done: {} found with {} and {}; testing every pair of objects would take {} shape tests.",
            super::super::text::count(found, "colliding pair"),
            super::super::text::count(boxes, "box pair test"),
            super::super::text::count(shapes, "shape pair test"),
            run.brute_force_pair_tests()
        ));
    }
    s
}

/// The leaves below `id`, by their nodes.
fn leaves_under(run: &CollideRun, id: NodeId, out: &mut Vec<NodeId>) {
    let kids = run.tree.children(id);
    if kids.is_empty() {
        out.push(id);
    }
    for &k in kids {
        leaves_under(run, k, out);
    }
}

/// What every layer of a collision frame reads.
struct Frame<'a> {
    th: Theme,
    run: &'a CollideRun,
    cx: &'a StepCtx<'a, CollideRun>,
    hot: Option<u32>,
    /// The pair of nodes the step is about.
    pair: Option<(NodeId, NodeId)>,
    /// The objects in a colliding pair found so far.
    found: std::collections::HashSet<NodeId>,
}

/// The frame as layers: the panel with its counter, the legend and the
/// view; the objects with their boxes, the pairs found, the step's pair,
/// the names; then the tree, the stack of pairs, the pairs found and the
/// pseudo-code.
fn draw(c: &mut Canvas, lay: &Layout, run: &CollideRun, cx: &StepCtx<CollideRun>, hot: Option<u32>) {
    let f = Frame {
        th: c.theme.clone(),
        run,
        cx,
        hot,
        pair: pair_of(cx.step),
        found: cx.query_facts.found().iter().flat_map(|&(a, b)| [a, b]).collect(),
    };
    let (box_tests, shape_tests) = cx.query_facts.counts();
    let counter = format!(
        "box pair tests {box_tests} · shape pair tests {shape_tests} · all pairs: {}",
        run.brute_force_pair_tests()
    );
    let area = layout::counted_panel(c, lay.scene, "Scene (world frame)", &[counter], cx.frames);
    let world = run
        .boxes
        .get(run.tree.root.map_or(0, |r| r.0 as usize))
        .copied()
        .filter(|w| !w.is_empty())
        .unwrap_or(Aabb::new(DVec2::ZERO, DVec2::ONE));
    let (view_r, lay) = f.legend(c, lay, area, world);
    let view = c.scene_view(world, view_r, 0.05);
    c.list.scene = Some(view.map());
    let polys = super::world_polys(cx.memo, &run.tree);
    f.objects(c, &view, polys);
    f.pairs(c, &view, view_r);
    // Each object's name inside it, where it fits: a name over a small
    // object would hide it (the pair's A and B are named by their boxes).
    for (node, poly) in polys {
        let q: Vec<Pt> = poly.iter().map(|&p| view.to_screen(p)).collect();
        c.label_inside(&q, run.tree.name(*node), 12.0, f.th.text, &view_r);
    }
    if let Some(tree_r) = lay.tree {
        f.tree_panel(c, tree_r);
    }
    let name = |code: u32| run.item_name(code);
    layout::stack_of(c, lay.stack, "Stack of pairs (top first)", "top", &cx.query.stack, name);
    let out = &cx.query.output;
    let item = |k: usize| run.item_name(out[k]);
    let last = matches!(cx.step, Some(AabbStep::TestPairShapes { hit: true, .. }));
    layout::output_lazy(c, lay.output, "Colliding pairs", out.len(), &item, &|_| None, last);
    let line = cx.step.map(|s| code_line(run, s));
    layout::code(c, lay.code, "Pseudo-code: which objects collide", COLLIDE, line);
}

/// The pseudo-code line a step is at.
fn code_line(run: &CollideRun, s: &AabbStep) -> usize {
    let tree = &run.tree;
    match *s {
        AabbStep::PopPair { a, b, .. } if a == b => 2,
        AabbStep::PushPair { a, b, .. } if a == b => 4,
        // Two children of one node are paired by its pop; a child and
        // another node by the descent.
        AabbStep::PushPair { a, b, .. } if tree.node(a).parent == tree.node(b).parent => 3,
        AabbStep::PushPair { .. } => 9,
        AabbStep::TestPairBox { hit: false, .. } => 5,
        AabbStep::TestPairBox { a, b, .. } => {
            if tree.children(a).is_empty() && tree.children(b).is_empty() {
                6
            } else {
                8
            }
        }
        AabbStep::TestPairShapes { .. } => 7,
        _ => 0,
    }
}

impl Frame<'_> {
    /// The pair's two strokes. (Colours that keep 3:1 on the panel, as
    /// lines must.)
    fn pair_strokes(&self) -> (Stroke, Stroke) {
        let th = &self.th;
        (
            Stroke::new(th.active, 2.6),
            Stroke::new(th.current, 2.6).dashed(Dash::Dashed),
        )
    }

    fn legend(&self, c: &mut Canvas, lay: &Layout, area: Rect, world: Aabb) -> (Rect, Layout) {
        let th = &self.th;
        let (a_st, b_st) = self.pair_strokes();
        let rows: Vec<(Swatch, &str)> = vec![
            (Swatch::Line(a_st, None), "box of A, the pair's first"),
            (Swatch::Line(b_st, None), "box of B, its second"),
            (
                Swatch::Line(Stroke::new(th.ink, 1.0).dashed(Dash::Dotted), None),
                "an object's box",
            ),
            (
                Swatch::Line(Stroke::new(th.done, 2.4), Some(Marker::Dot)),
                "a pair found to collide",
            ),
        ];
        let pair = self.pair;
        let present = || {
            vec![
                pair.is_some(),
                pair.is_some_and(|(a, b)| a != b),
                true,
                !self.cx.query_facts.found().is_empty(),
            ]
        };
        legend::place_in(c, lay, area, rows, &present, world.size())
    }

    /// The objects, tinted by the pair's node they are under (or found to
    /// collide), each with its box.
    fn objects(&self, c: &mut Canvas, view: &View, polys: &[(NodeId, Vec<DVec2>)]) {
        let (th, run) = (&self.th, self.run);
        let (mut under_a, mut under_b) = (Vec::new(), Vec::new());
        if let Some((a, b)) = self.pair {
            leaves_under(run, a, &mut under_a);
            if a != b {
                leaves_under(run, b, &mut under_b);
            }
        }
        for (node, poly) in polys {
            let pts: Vec<Pt> = poly.iter().map(|&p| view.to_screen(p)).collect();
            let fill = if self.found.contains(node) {
                th.tint(th.hit, 0.45)
            } else if under_a.contains(node) {
                th.tint(th.active, 0.3)
            } else if under_b.contains(node) {
                th.tint(th.current, 0.3)
            } else {
                th.tint(th.ink, 0.12)
            };
            super::object(c, pts, fill, node.0, self.hot);
            let bx = quad(view, &run.boxes[node.0 as usize]);
            c.polyline(bx, true, Stroke::new(th.ink, 1.0).dashed(Dash::Dotted));
        }
    }

    /// The pairs found so far, each a link between the two; and on top
    /// the step's pair: its two boxes, named A and B.
    fn pairs(&self, c: &mut Canvas, view: &View, view_r: Rect) {
        let (th, run) = (&self.th, self.run);
        let centre = |id: NodeId| run.boxes[id.0 as usize].center();
        for &(a, b) in self.cx.query_facts.found() {
            let (p, q) = (view.to_screen(centre(a)), view.to_screen(centre(b)));
            c.line(p, q, Stroke::new(th.done, 2.4));
            c.marker(Marker::Dot, p, 3.5, th.done);
            c.marker(Marker::Dot, q, 3.5, th.done);
        }
        let Some((a, b)) = self.pair else { return };
        let (a_st, b_st) = self.pair_strokes();
        c.polyline(quad(view, &run.boxes[a.0 as usize]), true, a_st);
        if a != b {
            c.polyline(quad(view, &run.boxes[b.0 as usize]), true, b_st);
        }
        let lab = |id: NodeId, tag: &str| format!("{tag} = {}", run.tree.name(id));
        // Above the box's top left corner, or else below its bottom right.
        let spots = |id: NodeId| {
            let q = quad(view, &run.boxes[id.0 as usize]);
            let (lo, hi) = q.iter().fold((q[0], q[0]), |(a, b), &p| (a.min(p), b.max(p)));
            [
                (Pt::new(lo.x, lo.y - 18.0), Anchor::TopLeft),
                (Pt::new(hi.x, hi.y + 3.0), Anchor::TopRight),
                (Pt::new(lo.x, hi.y + 3.0), Anchor::TopLeft),
                (Pt::new(hi.x, lo.y - 18.0), Anchor::TopRight),
            ]
        };
        c.label(&spots(a), &lab(a, "A"), 13.0, th.text, &view_r);
        if a != b {
            c.label(&spots(b), &lab(b, "B"), 13.0, th.text, &view_r);
        }
    }

    /// The tree, with the pair's two nodes and those found to collide.
    fn tree_panel(&self, c: &mut Canvas, tree_r: Rect) {
        let (th, run, pair) = (&self.th, self.run, self.pair);
        let area = layout::panel(c, tree_r, "AABB tree, against itself");
        let plain = Look::plain(th);
        let look = |i: usize| {
            let id = NodeId(i as u32);
            let (fill, ring) = match pair {
                Some((a, _)) if a == id => (th.tint(th.active, 0.45), Stroke::new(th.active, 2.4)),
                Some((_, b)) if b == id => (th.tint(th.current, 0.45), Stroke::new(th.current, 2.4)),
                _ if self.found.contains(&id) => (th.tint(th.hit, 0.45), Stroke::new(th.hit, 2.0)),
                _ => (plain.fill, plain.ring),
            };
            Look {
                fill,
                ring,
                current: pair.is_some_and(|(a, b)| a == id || b == id),
                hot: self.hot == Some(i as u32),
                ..plain
            }
        };
        let label = |i: usize| run.tree.name(NodeId(i as u32)).to_string();
        let focus = tree::Focus {
            current: pair.map(|(a, _)| a.0 as usize),
            hot: self.hot.map(|h| h as usize),
        };
        tree::draw(c, area, self.cx.shape, true, focus, &look, &label);
    }
}

/// A box's corners on the screen.
fn quad(view: &View, b: &Aabb) -> Vec<Pt> {
    b.corners().iter().map(|&p| view.to_screen(p)).collect()
}
