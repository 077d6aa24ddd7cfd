//! The tree diagram: a tidy layout with no crossing edges. A binary tree
//! (BSP) is laid out in order, front subtree left of its node and back
//! subtree right; other trees put their leaves side by side and each parent
//! above the middle of its children. A tree too big for its panel is drawn
//! to the depth that fits: deeper subtrees fold into their root, marked
//! with a wedge and the count of nodes folded into it.

use super::canvas::{Canvas, Marker};
use super::display::{Anchor, Dash, Pt, Rect, Rgba, Stroke};

/// How an edge is drawn: BSP front edges solid, back edges dashed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EdgeKind {
    Plain,
    Front,
    Back,
}

/// A node of the diagram. Its children are in the [`Shape`], all nodes'
/// in one array: a tree of 14,000 nodes is drawn anew at every move of a
/// drag, and one small allocation per node was most of the cost.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TreeNode {
    /// The edge from the parent.
    pub edge: EdgeKind,
    /// The replay item this node stands for (for hover targets).
    pub code: u32,
}

/// How one node looks in this frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Look {
    pub visible: bool,
    pub fill: Rgba,
    pub ring: Stroke,
    pub marker: Option<(Marker, Rgba)>,
    pub current: bool,
    /// Hovered in a view: drawn with a halo too.
    pub hot: bool,
}

impl Look {
    /// A node drawn plainly: shown, unfilled, ringed in ink; the start of
    /// every other look, and a legend's "not reached yet".
    pub fn plain(th: &super::theme::Theme) -> Look {
        Look {
            visible: true,
            fill: th.background,
            ring: Stroke::new(th.ink, 1.4),
            marker: None,
            current: false,
            hot: false,
        }
    }

    /// A node looked into (a box the ray hits, a cell that overlaps or is
    /// opened): tinted, ringed in green, with a dot.
    pub fn looked(th: &super::theme::Theme) -> Look {
        Look {
            fill: th.tint(th.front, 0.45),
            ring: Stroke::new(th.hit, 2.0),
            marker: Some((Marker::Dot, th.hit)),
            ..Look::plain(th)
        }
    }

    /// A node the test ruled out, and all under it: a dashed ring and a
    /// cross in the miss colour.
    pub fn missed(th: &super::theme::Theme) -> Look {
        Look {
            ring: Stroke::new(th.miss, 2.0).dashed(Dash::Dashed),
            marker: Some((Marker::Cross, th.miss)),
            ..Look::plain(th)
        }
    }

    /// The look's fill, ring and marker, as a drawer's match arms give them.
    pub fn parts(self) -> (Rgba, Stroke, Option<(Marker, Rgba)>) {
        (self.fill, self.ring, self.marker)
    }

    /// A node on the stack or in the queue, waiting its turn: filled and
    /// ringed in the active blue, in the tree and in its legend alike.
    pub fn waiting(th: &super::theme::Theme) -> Look {
        Look {
            fill: th.tint(th.active, 0.35),
            ring: Stroke::new(th.active, 2.4),
            ..Look::plain(th)
        }
    }
}

/// The narrowest slot and the shortest level a node is drawn in: a tree that
/// needs less is folded to a depth that fits.
const MIN_SLOT: f32 = 10.0;
const MIN_LEVEL: f32 = 14.0;

/// A tree's shape, worked out once per tree rather than once per frame: its
/// nodes, and what folding needs (each node's parent, depth and subtree
/// size, and the nodes and leaves on each level).
#[derive(Clone, Debug, Default)]
pub struct Shape {
    pub nodes: Vec<TreeNode>,
    /// Node `i`'s children are `kids[first[i]..first[i + 1]]`.
    kids: Vec<usize>,
    first: Vec<u32>,
    pub root: Option<usize>,
    /// In-order layout (BSP: front left, back right), else leaves side by side.
    pub binary: bool,
    parent: Vec<Option<usize>>,
    depth: Vec<u32>,
    /// Nodes in the subtree, itself included.
    size: Vec<u32>,
    /// Nodes and leaves under the root on each level.
    count: Vec<usize>,
    leaves: Vec<usize>,
    by_code: crate::trace::ItemMap<usize>,
}

impl Shape {
    /// The diagram of `nodes`, node `i` having the children `children(i)`.
    pub fn new<K: IntoIterator<Item = usize>>(
        nodes: Vec<TreeNode>,
        children: impl Fn(usize) -> K,
        root: Option<usize>,
        binary: bool,
    ) -> Shape {
        let n = nodes.len();
        let (mut kids, mut first) = (Vec::with_capacity(n), Vec::with_capacity(n + 1));
        for i in 0..n {
            first.push(kids.len() as u32);
            kids.extend(children(i).into_iter().filter(|&k| k < n));
        }
        first.push(kids.len() as u32);
        let kids_of = |i: usize| &kids[first[i] as usize..first[i + 1] as usize];
        let (mut parent, mut depth, mut size) = (vec![None; n], vec![0u32; n], vec![1u32; n]);
        let (mut count, mut leaves) = (Vec::new(), Vec::new());
        // Preorder, iterative so that deep trees cannot overflow the stack.
        let mut order = Vec::with_capacity(n);
        let mut stack: Vec<usize> = root.into_iter().collect();
        while let Some(i) = stack.pop() {
            order.push(i);
            let d = depth[i] as usize;
            if count.len() <= d {
                count.resize(d + 1, 0);
                leaves.resize(d + 1, 0);
            }
            count[d] += 1;
            if kids_of(i).is_empty() {
                leaves[d] += 1;
            }
            for &k in kids_of(i) {
                parent[k] = Some(i);
                depth[k] = depth[i] + 1;
                stack.push(k);
            }
        }
        for &i in order.iter().rev() {
            if let Some(p) = parent[i] {
                size[p] += size[i];
            }
        }
        let mut by_code = crate::trace::ItemMap::default();
        for (i, nd) in nodes.iter().enumerate() {
            by_code.insert(nd.code, i);
        }
        Shape {
            by_code,
            nodes,
            kids,
            first,
            root,
            binary,
            parent,
            depth,
            size,
            count,
            leaves,
        }
    }

    /// The deepest level to draw in a panel `width` × `height` (all of the
    /// tree if it fits, else the deepest cut whose slots and levels fit),
    /// and the path from the root to `current` that stays open below it,
    /// within the slots and levels left.
    fn fold(&self, width: f32, height: f32, current: Option<usize>) -> (u32, Vec<usize>) {
        let max = self.count.len().saturating_sub(1);
        // Slots are leaves: those above the cut, and the nodes at it.
        let slots = |cut: usize| -> usize { self.count[cut] + self.leaves[..cut].iter().sum::<usize>() };
        // The path, root first, and the slots it adds below a cut.
        let mut path = Vec::new();
        let mut at = current.filter(|&c| c < self.nodes.len());
        while let Some(i) = at {
            path.push(i);
            at = self.parent[i];
        }
        path.reverse();
        let extra = |cut: usize, path: &[usize]| -> usize {
            path.iter()
                .filter(|&&i| self.depth[i] as usize >= cut)
                .map(|&i| self.children(i).len().saturating_sub(1))
                .sum()
        };
        let levels = |cut: usize, path: &[usize]| {
            (cut + 1).max(path.len() + usize::from(path.last().is_some_and(|&i| !self.children(i).is_empty())))
        };
        let fits = |cut: usize, path: &[usize]| {
            width / (slots(cut) + extra(cut, path)).max(1) as f32 >= MIN_SLOT
                && height / levels(cut, path) as f32 >= MIN_LEVEL
        };
        if self.count.is_empty() || fits(max, &[]) {
            return (max as u32, Vec::new());
        }
        // The deepest cut that leaves room for the whole path, else the
        // deepest without it.
        if let Some(cut) = (0..max).rev().find(|&c| fits(c, &path)) {
            return (cut as u32, path);
        }
        let cut = (0..max).rev().find(|&c| fits(c, &[])).unwrap_or(0);
        (cut as u32, Vec::new())
    }

    /// Node `i`'s children, in order.
    pub fn children(&self, i: usize) -> &[usize] {
        &self.kids[self.first[i] as usize..self.first[i + 1] as usize]
    }

    /// The node whose replay code is `code`.
    pub fn index_of(&self, code: u32) -> Option<usize> {
        self.by_code.get(&code).copied()
    }

    /// The shown node that `i` lies under (`i` itself if it is shown).
    fn folded_into(&self, mut i: usize, open: &dyn Fn(usize) -> bool) -> usize {
        while !is_shown(self, open, i) {
            match self.parent[i] {
                Some(p) => i = p,
                None => break,
            }
        }
        i
    }
}

/// Whether node `i` is drawn: the root, or under open nodes all the way.
fn is_shown(shape: &Shape, open: &dyn Fn(usize) -> bool, mut i: usize) -> bool {
    while let Some(p) = shape.parent[i] {
        if !open(p) {
            return false;
        }
        i = p;
    }
    true
}

/// Positions in slots (x) and levels (y).
pub fn layout(shape: &Shape) -> Vec<(f32, u32)> {
    layout_to(shape, &|_| true)
}

/// As [`layout`], with the nodes that are not `open` laid out as leaves:
/// what lies below them is folded, and keeps position (0, 0).
fn layout_to(shape: &Shape, open: &dyn Fn(usize) -> bool) -> Vec<(f32, u32)> {
    let (nodes, root, binary) = (&shape.nodes, shape.root, shape.binary);
    let kids_of = |n: usize, _d: u32| -> &[usize] {
        if open(n) {
            shape.children(n)
        } else {
            &[]
        }
    };
    let mut pos = vec![(0.0f32, 0u32); nodes.len()];
    let Some(root) = root else { return pos };
    // Leaves take a slot each, left to right; a parent sits over the middle
    // of its children (straight over an only child), so a chain reads as a
    // chain. In a binary diagram the front child is on the left. Iterative,
    // so deep trees cannot overflow the stack.
    let ordered = |n: usize, d: u32| -> Vec<usize> {
        let kids = kids_of(n, d);
        if binary {
            let front = kids.iter().filter(|&&k| nodes[k].edge == EdgeKind::Front);
            front
                .chain(kids.iter().filter(|&&k| nodes[k].edge != EdgeKind::Front))
                .copied()
                .collect()
        } else {
            kids.to_vec()
        }
    };
    let mut next = 0.0;
    let mut stack = vec![(root, 0u32, false)];
    while let Some((n, d, done)) = stack.pop() {
        let kids = ordered(n, d);
        if kids.is_empty() {
            pos[n] = (next, d);
            next += 1.0;
        } else if done {
            let a = pos[kids[0]].0;
            let b = pos[*kids.last().unwrap()].0;
            pos[n] = ((a + b) / 2.0, d);
        } else {
            stack.push((n, d, true));
            for &k in kids.iter().rev() {
                stack.push((k, d + 1, false));
            }
        }
    }
    pos
}

/// The nodes (by index) that a folded node stands for when it hides them:
/// the current node and the hovered one.
#[derive(Clone, Copy, Debug, Default)]
pub struct Focus {
    pub current: Option<usize>,
    pub hot: Option<usize>,
}

/// Draws the tree into `area`, each node as `look` says and labelled by
/// `label`. Labels that do not fit beside their node are left out, the
/// current node's first. A tree too big for the area is folded. When
/// `all_visible` (the build is done), a folded node's count is its subtree's
/// size, with no walk of what lies under it.
pub fn draw(
    c: &mut Canvas,
    area: Rect,
    shape: &Shape,
    all_visible: bool,
    focus: Focus,
    look: &dyn Fn(usize) -> Look,
    label: &dyn Fn(usize) -> String,
) {
    let th = c.theme.clone();
    let (nodes, depth) = (&shape.nodes, &shape.depth);
    let Some(r) = shape.root else {
        c.text(
            area.min,
            "(empty tree)",
            13.0,
            Anchor::TopLeft,
            super::display::Font::Sans,
            th.muted,
        );
        return;
    };
    // A tree too big for the panel is cut at a depth, and what lies below
    // is folded, except along the path down to the current node, which
    // stays open: the student sees where the step is, and the rest in
    // outline.
    let (cut, path) = shape.fold(area.width(), area.height(), focus.current);
    let open = |n: usize| depth[n] < cut || path.contains(&n);
    let pos = layout_to(shape, &open);
    // The nodes drawn: the root and every node under an open one, in preorder.
    let mut shown = Vec::new();
    let mut stack = vec![r];
    while let Some(n) = stack.pop() {
        shown.push(n);
        if open(n) {
            stack.extend(shape.children(n).iter().rev().copied());
        }
    }
    // In node order, as they are drawn.
    shown.sort_unstable();
    let looks: Vec<(usize, Look)> = shown.iter().map(|&i| (i, look(i))).collect();
    let slots = shown.iter().map(|&i| pos[i].0).fold(0.0, f32::max) + 1.0;
    let levels = shown.iter().map(|&i| pos[i].1).max().unwrap_or(0) + 1;
    let dx = (area.width() / slots).min(56.0);
    // (The last row keeps room under it for two staggered rows of labels.)
    let dy = ((area.height() - 30.0).max(area.height() * 0.75) / levels as f32).min(58.0);
    let rad = (dx.min(dy) * 0.32).clamp(2.5, 10.0);
    let x0 = area.center().x - dx * slots / 2.0 + dx / 2.0;
    let y0 = area.min.y + dy / 2.0;
    let at = |i: usize| Pt::new(x0 + pos[i].0 * dx, y0 + pos[i].1 as f32 * dy);

    // Folded nodes: how many visible nodes lie below each. A folded node
    // stands for the current or hovered node inside it.
    let mut folded: Vec<(usize, usize)> = Vec::new();
    let mut looks = looks;
    for (i, l) in looks.iter_mut() {
        if !open(*i) && l.visible && !shape.children(*i).is_empty() {
            let n = if all_visible {
                shape.size[*i] as usize - 1
            } else {
                let mut n = 0;
                let mut st: Vec<usize> = shape.children(*i).to_vec();
                while let Some(k) = st.pop() {
                    if look(k).visible {
                        n += 1;
                        st.extend(shape.children(k).iter().copied());
                    }
                }
                n
            };
            if n > 0 {
                folded.push((*i, n));
            }
        }
    }
    for (f, is_current) in [(focus.current, true), (focus.hot, false)] {
        let Some(f) = f.filter(|&f| f < nodes.len() && !is_shown(shape, &open, f)) else {
            continue;
        };
        let at = shape.folded_into(f, &open);
        if let Ok(k) = looks.binary_search_by_key(&at, |e| e.0) {
            if is_current {
                looks[k].1.current = true;
            } else {
                looks[k].1.hot = true;
            }
        }
    }
    let visible = |i: usize| {
        looks
            .binary_search_by_key(&i, |e| e.0)
            .is_ok_and(|k| looks[k].1.visible)
    };

    for &(i, l) in &looks {
        if !l.visible || !open(i) {
            continue;
        }
        for &k in shape.children(i) {
            if !visible(k) {
                continue;
            }
            let (a, b) = (at(i), at(k));
            let dir = (b - a).normalize_or_zero();
            let st = match nodes[k].edge {
                EdgeKind::Back => Stroke::new(th.ink, 1.3).dashed(Dash::Dashed),
                _ => Stroke::new(th.ink, 1.3),
            };
            c.line(a + dir * rad, b - dir * rad, st);
        }
    }
    for &(i, _) in &folded {
        let p = at(i);
        let h = (dy * 0.45).min(16.0);
        let w = (dx * 0.45).clamp(rad, 12.0);
        c.polygon(
            vec![p, p + Pt::new(-w, h + rad), p + Pt::new(w, h + rad)],
            th.tint(th.muted, 0.45),
            Some(Stroke::new(th.muted, 1.0)),
        );
    }
    for &(i, lk) in &looks {
        if !lk.visible {
            continue;
        }
        let p = at(i);
        if lk.current || lk.hot {
            c.circle(p, rad + 4.0, None, Some(Stroke::new(th.current, 3.0)));
        }
        c.circle(p, rad, Some(lk.fill), Some(lk.ring));
        if let Some((m, col)) = lk.marker {
            c.marker(m, p, (rad * 0.45).max(2.0), col);
        }
        c.list.targets.push((
            Rect::from_min_max(p - Pt::splat(rad + 2.0), p + Pt::splat(rad + 2.0)),
            nodes[i].code,
        ));
    }
    // Reserve the node discs so labels keep off them, then label: the current
    // node first, then in order of depth.
    for &(i, l) in &looks {
        if l.visible {
            let p = at(i);
            c.reserve(Rect::from_min_max(p - Pt::splat(rad), p + Pt::splat(rad)));
        }
    }
    let mut order: Vec<(usize, Look)> = looks.iter().copied().filter(|e| e.1.visible).collect();
    order.sort_by_key(|&(i, l)| (!l.current, pos[i].1, (pos[i].0 * 2.0) as i64));
    let size = if rad >= 7.0 { 12.0 } else { 10.5 };
    // Nodes packed closer than a short label can only be labelled here and
    // there: try the current node and a few hundred others.
    let budget = if dx < 8.0 { 1 } else { 300 };
    for (i, l) in order.into_iter().take(budget) {
        let p = at(i);
        let d = rad + 2.5;
        let spots = [
            (p + Pt::new(d, -d * 0.6), Anchor::CenterLeft),
            (p + Pt::new(-d, -d * 0.6), Anchor::CenterRight),
            (p + Pt::new(d, d * 0.6), Anchor::CenterLeft),
            (p + Pt::new(-d, d * 0.6), Anchor::CenterRight),
            (p + Pt::new(0.0, d), Anchor::TopCenter),
            (p + Pt::new(d * 0.4, d), Anchor::TopRight),
            (p + Pt::new(-d * 0.4, d), Anchor::TopLeft),
            // A second row under packed leaves, for every other label.
            (p + Pt::new(0.0, d + size * 1.3 + 2.0), Anchor::TopCenter),
            (p + Pt::new(d * 0.4, d + size * 1.3 + 2.0), Anchor::TopRight),
            (p + Pt::new(-d * 0.4, d + size * 1.3 + 2.0), Anchor::TopLeft),
        ];
        let col = if l.current { th.current } else { th.text };
        c.label(&spots, &label(i), size, col, &area);
    }
    // The folded counts, below their wedges, where they fit.
    for &(i, n) in folded.iter().take(300) {
        let p = at(i) + Pt::new(0.0, (dy * 0.45).min(16.0) + rad + 2.0);
        c.label(&[(p, Anchor::TopCenter)], &format!("+{n}"), 10.5, th.muted, &area);
    }
}
