//! Frames of a point quadtree lesson: the cells, the points, the query, and
//! the stack or the priority queue.

use super::super::canvas::{Canvas, Marker, Patches, View};
use super::super::display::{Anchor, Dash, Font, Pt, Rect, Stroke};
use super::super::layout::{self, fmt_num, Entry, Layout};
use super::super::legend::{self, Swatch};
use super::super::source::{Phase, StepCtx};
use super::super::theme::Theme;
use super::super::tree::{self, Look};
use super::*;
use crate::geom::DVec2;
use crate::lesson::QueryIn;
use crate::quadtree::{NodeId, PointQuadtree, QuadStep, POINT_ITEM};
use crate::run::PointsRun;
use crate::trace::Mark;

pub(super) const BUILD: &[&str] = &[
    "Build(cell)   // all points start in the root",
    "  if cell holds <= capacity points",
    "     or cell is at the maximum depth: a leaf",
    "  else split it into NW, NE, SW, SE",
    "    (east: x >= mid, north: y >= mid)",
    "    move each point into its quadrant",
    "    Build each quadrant",
];
pub(super) const RANGE: &[&str] = &[
    "RangeQuery(rect)",
    "  push root",
    "  while the stack is not empty",
    "    cell = pop",
    "    if cell does not overlap rect: skip it",
    "    if cell is a leaf",
    "      for each point: inside rect? output it",
    "    else push its non-empty children",
];
pub(super) const NEAREST: &[&str] = &[
    "Nearest(q)   // best first",
    "  enqueue root at its distance from q",
    "  while the queue is not empty",
    "    item = dequeue the nearest",
    "    if item is a point: it is the answer",
    "    if item is a leaf: enqueue its points",
    "    else enqueue its children (box distance)",
];
pub(super) const LOCATE: &[&str] = &[
    "Locate(q)",
    "  cell = root",
    "  while cell is split",
    "    cell = the quadrant that holds q",
    "  report cell and its points",
];

pub(super) fn item_name(tree: &PointQuadtree, names: &[String], code: u32) -> String {
    if code & POINT_ITEM != 0 {
        format!("point {}", names[(code & !POINT_ITEM) as usize])
    } else {
        tree.node(NodeId(code)).name()
    }
}

pub fn caption(run: &PointsRun, cx: &StepCtx<PointsRun>) -> String {
    let (tree, names) = (&run.tree, &run.names);
    let p = &run.scene;
    let n = |id: NodeId| tree.node(id).name();
    let Some(step) = cx.step else {
        return String::new();
    };
    let mut s = match *step {
        QuadStep::Split { node, count } => format!(
            "Cell {} holds {count} points, more than its capacity of {}: split it into four quadrants.",
            n(node),
            p.capacity
        ),
        QuadStep::Leaf { node, count } => {
            if count as usize > p.capacity as usize {
                format!(
                    "Cell {} is at the maximum depth {}: it stays a leaf with {count} points.",
                    n(node),
                    p.max_depth
                )
            } else {
                format!(
                    "Cell {} holds {count} point{}: a leaf.",
                    n(node),
                    if count == 1 { "" } else { "s" }
                )
            }
        }
        QuadStep::Push { node } => format!("Push cell {}.", n(node)),
        QuadStep::Pop { node } => format!("Pop cell {}.", n(node)),
        QuadStep::TestCell { node, hit } => match (p.query, hit) {
            (QueryIn::Range(_), true) => format!("Cell {} overlaps the query rectangle: look inside.", n(node)),
            (QueryIn::Range(_), false) => format!(
                "Cell {} does not overlap the query rectangle: skip it and all it holds.",
                n(node)
            ),
            (_, true) => format!("Cell {} holds the query point.", n(node)),
            (_, false) => format!("Cell {} does not hold the query point.", n(node)),
        },
        QuadStep::TestPoint { point, inside } => format!(
            "Point {} is {} the rectangle{}",
            names[point as usize],
            if inside { "inside" } else { "outside" },
            if inside { ": output it." } else { "." }
        ),
        QuadStep::Descend { node } => format!("The query point lies in quadrant {}: go down into it.", n(node)),
        QuadStep::Enqueue { item, distance } => format!(
            "Enqueue {} at distance {}.",
            item_name(tree, names, code(item)),
            fmt_num(distance)
        ),
        QuadStep::Dequeue { item, distance } => match item {
            crate::quadtree::QuadItem::Point(pt) => format!(
                "Dequeue point {} at distance {}: nothing left in the queue is nearer, so it is the nearest point.",
                names[pt as usize],
                fmt_num(distance)
            ),
            crate::quadtree::QuadItem::Node(id) => format!(
                "Dequeue cell {}, the nearest item at distance {}: open it.",
                n(id),
                fmt_num(distance)
            ),
        },
        QuadStep::Seed { leaf, point, distance } => format!(
            "The query point lies in cell {}, whose nearest point {} is at distance {}: the answer is no farther.",
            n(leaf),
            names[point as usize],
            fmt_num(distance)
        ),
        QuadStep::Skip { item, distance } => format!(
            "Skip {} at distance {}: a nearer point is already queued and comes off first, so it is never queued.",
            item_name(tree, names, code(item)),
            fmt_num(distance)
        ),
    };
    if cx.is_last() && cx.phase == Phase::Query {
        s.push_str(&match p.query {
            QueryIn::Range(_) => format!(" Done: {} points found.", cx.query.output.len()),
            QueryIn::Nearest(_) => " Done.".into(),
            QueryIn::Locate(_) => " Done.".into(),
        });
    }
    s
}

fn code(i: crate::quadtree::QuadItem) -> u32 {
    match i {
        crate::quadtree::QuadItem::Node(n) => n.0,
        crate::quadtree::QuadItem::Point(p) => p | POINT_ITEM,
    }
}

/// What every layer of a point quadtree frame reads: the run, the step, and
/// what the frame's replay has made of them.
struct Frame<'a> {
    th: Theme,
    run: &'a PointsRun,
    cx: &'a StepCtx<'a, PointsRun>,
    hot: Option<u32>,
    /// Which cells exist in this frame: the root and the children of every
    /// split so far.
    exists: Vec<bool>,
    /// The step's cell or point, by its replay code.
    step_item: Option<u32>,
    /// In the build, the points of the step's cell: what its caption counts.
    in_step_cell: Vec<u32>,
}

/// Cells too small to see on the screen are left to their parents:
/// outlines under 5 px, fills under 2.
const MIN_OUTLINE: f32 = 5.0;
const MIN_FILL: f32 = 2.0;

/// The frame as layers: the legend and the view, the cells, the query, the
/// points and their labels; then the tree, the lists and the pseudo-code.
pub fn draw(c: &mut Canvas, lay: &Layout, run: &PointsRun, cx: &StepCtx<PointsRun>, hot: Option<u32>) {
    let f = Frame::new(c, run, cx, hot);
    let inner = layout::panel(c, lay.scene, "Scene");
    let (inner, lay) = f.legend(c, lay, inner);
    let root = run.tree.node(run.tree.root()).bounds;
    let view = c.scene_view(root, inner, 0.03);
    c.list.scene = Some(view.map());
    f.cells(c, &view);
    let query_pt = f.query(c, &view, inner);
    f.points(c, &view);
    if let Some(q) = query_pt {
        let s = view.to_screen(q);
        c.marker(Marker::Diamond, s, 5.0, f.th.ray);
        c.reserve(Rect::from_min_max(s - Pt::splat(7.0), s + Pt::splat(7.0)));
        c.label(&Canvas::spots_around(s, 10.0), "q", 13.0, f.th.ray, &inner);
    }
    if run.tree.points.len() <= 200 {
        let unplaced = f.point_labels(c, &view, inner);
        list_unplaced(c, inner, &unplaced);
    }
    f.tree_panel(c, &lay);
    f.lists(c, &lay);
    f.code_panel(c, &lay);
}

impl<'a> Frame<'a> {
    fn new(c: &Canvas, run: &'a PointsRun, cx: &'a StepCtx<'a, PointsRun>, hot: Option<u32>) -> Self {
        let tree = &run.tree;
        let mut exists = vec![cx.built; tree.nodes.len()];
        exists[0] = true;
        if !cx.built {
            for &node in cx.build_facts.split() {
                for k in tree.node(node).children().into_iter().flatten() {
                    exists[k.0 as usize] = true;
                }
            }
        }
        let in_step_cell = match cx.step {
            Some(QuadStep::Split { node, .. } | QuadStep::Leaf { node, .. }) if cx.phase == Phase::Build => {
                tree.points_in(*node).to_vec()
            }
            _ => Vec::new(),
        };
        Frame {
            th: c.theme.clone(),
            run,
            cx,
            hot,
            exists,
            step_item: cx.step.and_then(crate::trace::TraceStep::item),
            in_step_cell,
        }
    }

    fn is_answer(&self, i: usize) -> bool {
        self.cx.query_facts.is_found(i as u32) || self.cx.query_facts.nearest() == Some(i as u32)
    }

    /// The points in drawing order: the step's point first, so that its
    /// neighbours' labels give way.
    fn order(&self) -> impl Iterator<Item = usize> + '_ {
        let cur = self
            .step_item
            .filter(|&c| c & POINT_ITEM != 0)
            .map(|c| (c & !POINT_ITEM) as usize);
        cur.into_iter()
            .chain((0..self.run.tree.points.len()).filter(move |&i| Some(i) != cur))
    }

    /// Whether the frame draws each of `states`' styles.
    fn present(&self, states: &[State]) -> Vec<bool> {
        let (tree, q, facts) = (&self.run.tree, self.cx.query, self.cx.query_facts);
        let cells = || (0..tree.nodes.len()).filter(|&i| self.exists[i]).map(|i| i as u32);
        let points = || (0..tree.points.len() as u32).map(|i| (i, q.mark(i | POINT_ITEM)));
        states
            .iter()
            .map(|&st| match st {
                State::Cell | State::Query | State::Point => true,
                State::Looked => cells().any(|k| matches!(q.mark(k), Mark::Hit | Mark::Visited) || facts.is_opened(k)),
                State::Skipped => cells().any(|k| q.mark(k) == Mark::Miss),
                State::Waiting => cells().any(|k| q.is_pending(k)),
                State::Step => self.step_item.is_some_and(|c| c & POINT_ITEM == 0),
                State::InStep => !self.in_step_cell.is_empty(),
                State::Radius => facts.radius().is_some_and(|d| d > 0.0),
                State::Found => points().any(|(i, _)| self.is_answer(i as usize)),
                State::Outside => points().any(|(i, m)| m == Mark::Miss && !self.is_answer(i as usize)),
            })
            .collect()
    }

    /// The scene's legend beside or under the view (in a hall, laid out
    /// for the build's legend and the query's); returns the view's area.
    fn legend(&self, c: &mut Canvas, lay: &Layout, inner: Rect) -> (Rect, Layout) {
        let query = self.run.scene.query;
        let size = self.run.tree.node(self.run.tree.root()).bounds.size();
        let rows = legend_rows(&self.th, query, self.cx.phase);
        let states: Vec<State> = rows.iter().map(|r| r.2).collect();
        let rows: Vec<(Swatch, &str)> = rows.into_iter().map(|(sw, s, _)| (sw, s)).collect();
        if c.hall {
            let sets = [Phase::Build, Phase::Query].map(|ph| {
                legend_rows(&self.th, query, ph)
                    .into_iter()
                    .map(|(sw, s, _)| (sw, s))
                    .collect()
            });
            legend::place_held(c, lay, inner, &sets, &rows, size)
        } else {
            legend::place_in(c, lay, inner, rows, &|| self.present(&states), size)
        }
    }

    /// The cells, shaded by the query's marks and outlined by state; the
    /// step's (or the hovered) cell ringed.
    fn cells(&self, c: &mut Canvas, view: &View) {
        let (th, tree, q) = (&self.th, &self.run.tree, self.cx.query);
        let opened = self.cx.query_facts;
        for (i, n) in tree.nodes.iter().enumerate() {
            let r = view.rect(&n.bounds);
            if !self.exists[i] || r.width().min(r.height()) < MIN_FILL {
                continue;
            }
            let code = i as u32;
            let fill = match q.mark(code) {
                Mark::Hit | Mark::Visited => Some(th.tint(th.front, 0.28)),
                Mark::Miss => Some(th.tint(th.miss, 0.12)),
                _ if opened.is_opened(code) => Some(th.tint(th.front, 0.28)),
                _ => None,
            };
            // Shade leaves (and skipped cells); a split cell is seen through its leaves.
            if let Some(f) = fill.filter(|_| n.is_leaf() || q.mark(code) == Mark::Miss) {
                c.rect(r, Some(f), None);
            }
            if r.width().min(r.height()) >= MIN_OUTLINE {
                c.list.targets.push((r, code));
            }
        }
        for (i, n) in tree.nodes.iter().enumerate() {
            let r = view.rect(&n.bounds);
            if self.exists[i] && (i == 0 || r.width().min(r.height()) >= MIN_OUTLINE) {
                let st = if q.mark(i as u32) == Mark::Miss {
                    Stroke::new(th.miss, 1.2).dashed(Dash::Dashed)
                } else if q.is_pending(i as u32) {
                    Stroke::new(th.active, 2.0).dashed(Dash::Dashed)
                } else {
                    Stroke::new(th.muted, 1.0)
                };
                c.rect(r, None, Some(st));
            }
        }
        let ringed = self.step_item.filter(|&c| c & POINT_ITEM == 0);
        if let Some(code) = ringed.or(self.hot.filter(|&h| h & POINT_ITEM == 0)) {
            if let Some(n) = tree.nodes.get(code as usize) {
                c.rect(view.rect(&n.bounds), None, Some(Stroke::new(th.current, 3.0)));
            }
        }
    }

    /// The query: a range's rectangle (whose edges point labels keep off),
    /// or a nearest search's radius. Returns the query point, if it has one.
    fn query(&self, c: &mut Canvas, view: &View, inner: Rect) -> Option<DVec2> {
        let th = &self.th;
        match self.run.scene.query {
            QueryIn::Range(r) => {
                let rr = view.rect(&r.0);
                c.rect(rr, None, Some(Stroke::new(th.background, 5.0)));
                c.rect(rr, None, Some(Stroke::new(th.ray, 3.0)));
                for p in [rr.min, rr.max, Pt::new(rr.min.x, rr.max.y), Pt::new(rr.max.x, rr.min.y)] {
                    c.rect(
                        Rect::from_min_max(p - Pt::splat(3.5), p + Pt::splat(3.5)),
                        Some(th.ray),
                        None,
                    );
                }
                let h = super::super::text::line_height(Font::Sans, 12.0);
                let spots = [
                    (Pt::new(rr.min.x, rr.min.y - 6.0) - Pt::new(0.0, h), Anchor::TopLeft),
                    (Pt::new(rr.min.x, rr.max.y + 6.0), Anchor::TopLeft),
                ];
                c.label(&spots, "query", 12.0, th.ray, &inner);
                for (a, b) in [
                    (rr.min, Pt::new(rr.max.x, rr.min.y)),
                    (Pt::new(rr.min.x, rr.max.y), rr.max),
                    (rr.min, Pt::new(rr.min.x, rr.max.y)),
                    (Pt::new(rr.max.x, rr.min.y), rr.max),
                ] {
                    c.reserve(Rect::from_min_max(a - Pt::splat(4.0), b + Pt::splat(4.0)));
                }
                None
            }
            QueryIn::Nearest(q) => {
                // The search radius: the distance of the last item dequeued.
                if let Some(d) = self.cx.query_facts.radius().filter(|&d| d > 0.0) {
                    let st = Stroke::new(th.ray, 1.4).dashed(Dash::Dashed);
                    c.circle(view.to_screen(q.0), (d * view.scale) as f32, None, Some(st));
                }
                Some(q.0)
            }
            QueryIn::Locate(q) => Some(q.0),
        }
    }

    /// The points: found, tested and missed, or not tested; the step's
    /// point and those of the step's cell ringed.
    fn points(&self, c: &mut Canvas, view: &View) {
        let (th, tree, cx) = (&self.th, &self.run.tree, self.cx);
        if tree.points.len() > DENSE {
            draw_dense(c, tree, view, cx, self.step_item.or(self.hot));
            return;
        }
        for i in self.order() {
            let q = view.to_screen(tree.points[i]);
            let code = i as u32 | POINT_ITEM;
            if self.step_item == Some(code) || self.hot == Some(code) {
                c.circle(q, 8.0, None, Some(Stroke::new(th.current, 2.5)));
            } else if self.in_step_cell.contains(&(i as u32)) {
                c.circle(q, 7.0, None, Some(Stroke::new(th.current, 2.0)));
            }
            if self.is_answer(i) {
                c.marker(Marker::Dot, q, 5.0, th.done);
            } else if cx.query.mark(code) == Mark::Miss {
                c.marker(Marker::Cross, q, 4.5, th.miss);
            } else {
                c.circle(q, 3.6, Some(th.background), Some(Stroke::new(th.ink, 1.6)));
            }
            c.reserve(Rect::from_min_max(q - Pt::splat(4.0), q + Pt::splat(4.0)));
            c.list
                .targets
                .push((Rect::from_min_max(q - Pt::splat(6.0), q + Pt::splat(6.0)), code));
        }
    }

    /// Each point's name beside it, or a little way off on a leader line
    /// where points crowd: the step's point first, then those the caption
    /// names, then the answer, then the rest. Returns the names that fit
    /// nowhere, each with whether it must be said (named, or the answer).
    fn point_labels(&self, c: &mut Canvas, view: &View, inner: Rect) -> Vec<(&'a str, bool)> {
        let (th, tree, names) = (&self.th, &self.run.tree, &self.run.names);
        let mut unplaced = Vec::new();
        let mut by_need: Vec<usize> = self.order().collect();
        by_need.sort_by_key(|&i| {
            (
                self.step_item != Some(i as u32 | POINT_ITEM),
                !c.is_named(&names[i]),
                !self.is_answer(i),
            )
        });
        for i in by_need {
            let q = view.to_screen(tree.points[i]);
            let col = if self.step_item == Some(i as u32 | POINT_ITEM) {
                th.current
            } else {
                th.text
            };
            if c.label(&Canvas::spots_around(q, 7.0), &names[i], 12.0, col, &inner)
                .is_some()
            {
                continue;
            }
            let far: Vec<(Pt, Anchor)> = [20.0, 32.0].iter().flat_map(|&d| Canvas::spots_around(q, d)).collect();
            match c.label(&far, &names[i], 12.0, col, &inner) {
                Some(r) => {
                    let end = Pt::new(q.x.clamp(r.min.x, r.max.x), q.y.clamp(r.min.y, r.max.y));
                    let dir = (end - q).normalize_or_zero();
                    c.line(q + dir * 4.5, end, Stroke::new(th.muted, 1.0));
                }
                None => unplaced.push((self.run.names[i].as_str(), c.is_named(&names[i]) || self.is_answer(i))),
            }
        }
        unplaced
    }

    /// The quadtree, its cells in their query states, with their legend.
    fn tree_panel(&self, c: &mut Canvas, lay: &Layout) {
        let (th, tree, cx) = (&self.th, &self.run.tree, self.cx);
        let Some(mut area) = lay
            .tree
            .map(|r| layout::panel(c, r, "Quadtree   (children NW, NE, SW, SE)"))
        else {
            return;
        };
        let label = |i: usize| {
            let n = tree.node(NodeId(i as u32));
            short(n.depth, n.path)
        };
        let leaves_made = cx.build.output_places();
        let look = |i: usize| {
            let code = i as u32;
            let q = cx.query;
            let (fill, ring, marker) = match q.mark(code) {
                Mark::Hit | Mark::Visited => Look::looked(th).parts(),
                Mark::Miss => Look::missed(th).parts(),
                _ if q.is_pending(code) => Look::waiting(th).parts(),
                _ if cx.query_facts.is_opened(code) => Look::looked(th).parts(),
                _ if cx.phase != Phase::Query && leaves_made.contains_key(&code) => {
                    (th.tint(th.ink, 0.2), Stroke::new(th.ink, 1.4), None)
                }
                _ => (th.background, Stroke::new(th.ink, 1.4), None),
            };
            Look {
                visible: self.exists[i],
                fill,
                ring,
                marker,
                current: self.step_item == Some(code),
                hot: self.hot == Some(code),
            }
        };
        let focus = tree::Focus {
            current: self.step_item.filter(|&c| c & POINT_ITEM == 0).map(|c| c as usize),
            hot: self.hot.filter(|&c| c & POINT_ITEM == 0).map(|c| c as usize),
        };
        area = legend::nodes(
            c,
            area,
            &tree_legend(th, cx.phase == Phase::Query, self.run.scene.query),
        );
        tree::draw(c, area, cx.shape, cx.built, focus, &look, &label);
    }

    /// The stack or the queue, and the output: the points found, the
    /// nearest, the cells on the way down, or the leaves made.
    fn lists(&self, c: &mut Canvas, lay: &Layout) {
        let (tree, names, cx) = (&self.run.tree, &self.run.names, self.cx);
        let query = self.run.scene.query;
        if matches!(query, QueryIn::Nearest(_)) {
            let mut q = cx.query.queue.clone();
            q.sort_by(|a, b| a.1.total_cmp(&b.1));
            let entries: Vec<Entry> = q
                .iter()
                .map(|&(code, d)| Entry {
                    name: item_name(tree, names, code),
                    key: Some(d),
                    code: Some(code),
                })
                .collect();
            layout::stack(c, lay.stack, "Queue (nearest first)", "next", &entries);
        } else {
            let title = if matches!(query, QueryIn::Locate(_)) {
                "Stack (not used)"
            } else {
                "Stack (top first)"
            };
            layout::stack_of(c, lay.stack, title, "top", &cx.query.stack, |code| {
                tree.node(NodeId(code)).name()
            });
        }
        if cx.phase != Phase::Query {
            let out = &cx.build.output;
            let item = |k: usize| tree.node(NodeId(out[k])).name();
            let last = matches!(cx.step, Some(QuadStep::Leaf { .. }));
            layout::output_lazy(c, lay.output, "Leaves made", out.len(), &item, &|_| None, last);
            return;
        }
        let facts = cx.query_facts;
        let (found, nearest) = (facts.found(), facts.nearest());
        let (title, n, item): (&str, usize, &dyn Fn(usize) -> String) = match query {
            QueryIn::Range(_) => ("Points found", found.len(), &|k| names[found[k] as usize].clone()),
            QueryIn::Nearest(_) => ("Nearest point", usize::from(nearest.is_some()), &|_| {
                nearest.map(|i| names[i as usize].clone()).unwrap_or_default()
            }),
            QueryIn::Locate(_) => ("Cells on the way down", facts.descended().len(), &|k| {
                tree.node(facts.descended()[k]).name()
            }),
        };
        layout::output_lazy(c, lay.output, title, n, item, &|_| None, true);
    }

    /// The pseudo-code of the build or the query, at the step's line.
    fn code_panel(&self, c: &mut Canvas, lay: &Layout) {
        let cx = self.cx;
        let (lines, title): (&[&str], &str) = match (cx.phase == Phase::Query, self.run.scene.query) {
            (false, _) => (BUILD, "Pseudo-code: building the quadtree"),
            (true, QueryIn::Range(_)) => (RANGE, "Pseudo-code: range query"),
            (true, QueryIn::Nearest(_)) => (NEAREST, "Pseudo-code: nearest neighbour, best first"),
            (true, QueryIn::Locate(_)) => (LOCATE, "Pseudo-code: locate a point"),
        };
        let line = cx
            .step
            .map(|s| code_line(s, cx.phase == Phase::Query, self.run.scene.query, cx.is_last()));
        layout::code(c, lay.code, title, lines, line);
    }
}

/// The pseudo-code line a step is at.
fn code_line(s: &QuadStep, query_side: bool, query: QueryIn, last: bool) -> usize {
    use crate::quadtree::QuadItem;
    if !query_side {
        return match s {
            QuadStep::Split { .. } => 3,
            _ => 1,
        };
    }
    match query {
        QueryIn::Range(_) => match s {
            QuadStep::Push { node } if node.0 == 0 => 1,
            QuadStep::Push { .. } => 7,
            QuadStep::Pop { .. } => 3,
            QuadStep::TestCell { .. } => 4,
            _ => 6,
        },
        QueryIn::Nearest(_) => match s {
            QuadStep::Enqueue {
                item: QuadItem::Point(_),
                ..
            } => 5,
            QuadStep::Enqueue { item, .. } if code(*item) == 0 => 1,
            QuadStep::Enqueue { .. } => 6,
            QuadStep::Dequeue {
                item: QuadItem::Point(_),
                ..
            } => 4,
            _ => 3,
        },
        QueryIn::Locate(_) => match s {
            QuadStep::Descend { .. } => 3,
            _ if last => 4,
            _ => 1,
        },
    }
}

/// The node states, in a legend under the tree.
fn tree_legend(th: &Theme, query_side: bool, query: QueryIn) -> Vec<(Look, &'static str)> {
    let plain = Look::plain(th);
    let (looked, skipped, waiting) = (Look::looked(th), Look::missed(th), Look::waiting(th));
    match (query_side, query) {
        (false, _) => vec![
            (
                Look {
                    fill: th.tint(th.ink, 0.2),
                    ..plain
                },
                "a leaf",
            ),
            (plain, "split, or not reached yet"),
        ],
        (true, QueryIn::Range(_)) => vec![
            (looked, "looked inside"),
            (skipped, "skipped"),
            (waiting, "on the stack"),
            (plain, "not reached"),
        ],
        (true, QueryIn::Nearest(_)) => vec![
            (looked, "opened"),
            (waiting, "in the queue"),
            (skipped, "skipped"),
            (plain, "not reached"),
        ],
        (true, QueryIn::Locate(_)) => vec![
            (looked, "on the way down"),
            (skipped, "does not hold q"),
            (plain, "not reached"),
        ],
    }
}

/// The names no label could be placed for, on lines across the view, as
/// low as they all fit, or not at all (half a list would mislead): then
/// those that must be said go to the frame's own "not labelled" line.
fn list_unplaced(c: &mut Canvas, inner: Rect, unplaced: &[(&str, bool)]) {
    if unplaced.is_empty() {
        return;
    }
    let th = c.theme.clone();
    let all: Vec<&str> = unplaced.iter().map(|&(n, _)| n).collect();
    let s = format!("not labelled: {}", all.join(", "));
    let lines = super::super::text::wrap(Font::Sans, 12.0, &s, inner.width() - 4.0);
    let h = super::super::text::line_height(Font::Sans, 12.0) + 3.0;
    let boxes = |y: f32| -> Vec<Rect> {
        lines
            .iter()
            .enumerate()
            .map(|(i, l)| {
                let m = super::super::text::measure(Font::Sans, 12.0, l);
                Rect::new(inner.min.x + 2.0, y + i as f32 * h, m.x, m.y).inset(-1.5)
            })
            .collect()
    };
    let bottom = inner.max.y - h * lines.len() as f32;
    let fits = |y: f32| boxes(y).iter().all(|b| inner.encloses(b) && c.is_free(b));
    if let Some(y) = (0..60).map(|k| bottom - k as f32 * 5.0).find(|&y| fits(y)) {
        for (i, line) in lines.iter().enumerate() {
            let at = [(Pt::new(inner.min.x + 2.0, y + i as f32 * h), Anchor::TopLeft)];
            c.label(&at, line, 12.0, th.text, &inner);
        }
    } else {
        c.unlabelled
            .extend(unplaced.iter().filter(|u| u.1).map(|u| u.0.to_string()));
    }
}

/// Above this many points, a scene draws one small square per occupied
/// patch of the screen, coloured by the most telling point in it (found,
/// then tested and missed, then untested): thousands of overlapping discs
/// are a blob, and cost a repaint its frame.
const DENSE: usize = 1500;

fn draw_dense(c: &mut Canvas, tree: &PointQuadtree, view: &View, cx: &StepCtx<PointsRun>, current: Option<u32>) {
    const PATCH: f32 = 3.0;
    let th = c.theme.clone();
    let area = view.screen;
    // 1 untested, 2 missed, 3 found.
    let mut patch = Patches::new(area, PATCH);
    let nearest = cx.query_facts.nearest();
    for (i, &p) in tree.points.iter().enumerate() {
        let code = i as u32 | POINT_ITEM;
        let rank = if cx.query_facts.is_found(i as u32) || nearest == Some(i as u32) {
            3
        } else if cx.query.mark(code) == Mark::Miss {
            2
        } else {
            1
        };
        patch.mark(view.to_screen(p), rank);
    }
    patch.draw(c, |rank| match rank {
        3 => th.done,
        2 => th.miss,
        _ => th.muted,
    });
    if let Some(i) = current
        .filter(|&c| c & POINT_ITEM != 0)
        .map(|c| (c & !POINT_ITEM) as usize)
    {
        if let Some(&p) = tree.points.get(i) {
            let q = view.to_screen(p);
            c.circle(q, 8.0, None, Some(Stroke::new(th.current, 2.5)));
            c.list.targets.push((
                Rect::from_min_max(q - Pt::splat(6.0), q + Pt::splat(6.0)),
                i as u32 | POINT_ITEM,
            ));
        }
    }
}

/// The states a point quadtree frame can draw, each a legend row.
#[derive(Clone, Copy)]
enum State {
    Cell,
    Step,
    InStep,
    Point,
    Query,
    Looked,
    Skipped,
    Waiting,
    Radius,
    Found,
    Outside,
}

/// What a point quadtree frame draws, for its query and phase.
fn legend_rows(th: &Theme, query: QueryIn, phase: Phase) -> Vec<(Swatch, &'static str, State)> {
    use State::*;
    let looked = Swatch::Cell(Some(th.tint(th.front, 0.28)), Stroke::new(th.muted, 1.0));
    let skipped = Swatch::Cell(
        Some(th.tint(th.miss, 0.12)),
        Stroke::new(th.miss, 1.2).dashed(Dash::Dashed),
    );
    let waiting = Swatch::Cell(None, Stroke::new(th.active, 2.0).dashed(Dash::Dashed));
    let step = Swatch::Cell(None, Stroke::new(th.current, 3.0));
    let point = Swatch::Disc(3.6, Some(th.background), Stroke::new(th.ink, 1.6));
    let found = Swatch::Mark(Marker::Dot, th.done);
    let cross = Swatch::Mark(Marker::Cross, th.miss);
    let q_mark = match query {
        QueryIn::Range(_) => (
            Swatch::Cell(None, Stroke::new(th.ray, 3.0)),
            "the query rectangle",
            Query,
        ),
        _ => (Swatch::Mark(Marker::Diamond, th.ray), "the query point q", Query),
    };
    if phase != Phase::Query {
        return vec![
            (Swatch::Cell(None, Stroke::new(th.muted, 1.0)), "a cell", Cell),
            (step, "the step's cell", Step),
            (
                Swatch::Disc(6.0, None, Stroke::new(th.current, 2.0)),
                "a point in it",
                InStep,
            ),
            (point, "a point", Point),
            q_mark,
        ];
    }
    match query {
        QueryIn::Range(_) => vec![
            (looked, "overlaps: look inside", Looked),
            (skipped, "no overlap: skip", Skipped),
            (waiting, "on the stack", Waiting),
            (step, "the step's cell", Step),
            (found, "found", Found),
            (cross, "outside", Outside),
            (point, "not tested", Point),
            q_mark,
        ],
        QueryIn::Nearest(_) => vec![
            (looked, "opened", Looked),
            (waiting, "in the queue", Waiting),
            (skipped, "skipped", Skipped),
            (step, "the step's cell", Step),
            (
                Swatch::Line(Stroke::new(th.ray, 1.4).dashed(Dash::Dashed), None),
                "search radius",
                Radius,
            ),
            (found, "the nearest", Found),
            (cross, "skipped point", Outside),
            (point, "a point", Point),
            q_mark,
        ],
        QueryIn::Locate(_) => vec![
            (looked, "on the way down", Looked),
            (skipped, "does not hold q", Skipped),
            (step, "the step's cell", Step),
            (point, "a point", Point),
            q_mark,
        ],
    }
}
