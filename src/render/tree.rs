//! The tree diagram: a tidy layout with no crossing edges. A binary tree
//! (BSP) is laid out in order, front subtree left of its node and back
//! subtree right; other trees put their leaves side by side and each parent
//! above the middle of its children.

use super::canvas::{Canvas, Marker};
use super::display::{Anchor, Dash, Pt, Rect, Rgba, Stroke};

/// How an edge is drawn: BSP front edges solid, back edges dashed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EdgeKind {
    Plain,
    Front,
    Back,
}

#[derive(Clone, Debug, PartialEq)]
pub struct TreeNode {
    pub label: String,
    pub children: Vec<usize>,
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

/// Positions in slots (x) and levels (y).
pub fn layout(nodes: &[TreeNode], root: Option<usize>, binary: bool) -> Vec<(f32, u32)> {
    let mut pos = vec![(0.0f32, 0u32); nodes.len()];
    let Some(root) = root else { return pos };
    // Iterative, so deep trees cannot overflow the stack.
    if binary {
        let mut next = 0.0;
        let mut stack = vec![(root, 0u32, false)];
        while let Some((n, d, expanded)) = stack.pop() {
            if expanded {
                pos[n] = (next, d);
                next += 1.0;
                continue;
            }
            let kids = &nodes[n].children;
            for &k in kids.iter().filter(|&&k| nodes[k].edge != EdgeKind::Front).rev() {
                stack.push((k, d + 1, false));
            }
            stack.push((n, d, true));
            for &k in kids.iter().filter(|&&k| nodes[k].edge == EdgeKind::Front).rev() {
                stack.push((k, d + 1, false));
            }
        }
    } else {
        let mut next = 0.0;
        let mut stack = vec![(root, 0u32, false)];
        while let Some((n, d, done)) = stack.pop() {
            let kids = &nodes[n].children;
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
    }
    pos
}

/// Draws the tree into `area`. Labels that do not fit beside their node are
/// left out, the current node's first.
pub fn draw(c: &mut Canvas, area: Rect, nodes: &[TreeNode], root: Option<usize>, binary: bool, looks: &[Look]) {
    let th = c.theme.clone();
    let Some(r) = root else {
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
    let pos = layout(nodes, Some(r), binary);
    let slots = pos.iter().map(|p| p.0).fold(0.0, f32::max) + 1.0;
    let levels = pos.iter().map(|p| p.1).max().unwrap_or(0) + 1;
    let dx = (area.width() / slots).min(56.0);
    let dy = (area.height() / levels as f32).min(58.0);
    let rad = (dx.min(dy) * 0.32).clamp(2.5, 10.0);
    let x0 = area.center().x - dx * slots / 2.0 + dx / 2.0;
    let y0 = area.min.y + dy / 2.0;
    let at = |i: usize| Pt::new(x0 + pos[i].0 * dx, y0 + pos[i].1 as f32 * dy);

    for (i, n) in nodes.iter().enumerate() {
        if !looks[i].visible {
            continue;
        }
        for &k in &n.children {
            if !looks[k].visible {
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
    for (i, _) in nodes.iter().enumerate() {
        let lk = looks[i];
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
    for (i, _) in nodes.iter().enumerate() {
        if looks[i].visible {
            let p = at(i);
            c.reserve(Rect::from_min_max(p - Pt::splat(rad), p + Pt::splat(rad)));
        }
    }
    let mut order: Vec<usize> = (0..nodes.len()).filter(|&i| looks[i].visible).collect();
    order.sort_by_key(|&i| (!looks[i].current, pos[i].1, (pos[i].0 * 2.0) as i64));
    let size = if rad >= 7.0 { 12.0 } else { 10.5 };
    // Nodes packed closer than a short label can only be labelled here and
    // there: try the current node and a few hundred others.
    let budget = if dx < 8.0 { 1 } else { 300 };
    for i in order.into_iter().take(budget) {
        let p = at(i);
        let d = rad + 2.5;
        let spots = [
            (p + Pt::new(d, -d * 0.6), Anchor::CenterLeft),
            (p + Pt::new(-d, -d * 0.6), Anchor::CenterRight),
            (p + Pt::new(d, d * 0.6), Anchor::CenterLeft),
            (p + Pt::new(-d, d * 0.6), Anchor::CenterRight),
            (p + Pt::new(0.0, d), Anchor::TopCenter),
        ];
        let col = if looks[i].current { th.current } else { th.text };
        c.label(&spots, &nodes[i].label, size, col, &area);
    }
}
