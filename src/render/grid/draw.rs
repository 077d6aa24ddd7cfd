//! The drawing of a grid frame: the cells the ray visits, numbered in order,
//! with the ray, the walls ahead of it, and the table of visits.

use super::super::canvas::{Canvas, Marker};
use super::super::display::{Anchor, Font, Pt, Rect, Stroke};
use super::super::layout::{self, fmt_num, Entry, Layout};
use super::super::source::StepCtx;
use super::super::text;
use crate::geom::{DVec2, Ray};
use crate::grid::{Exit, GridStep, Stepped, UniformGrid};
use crate::run::GridRun;

pub(super) const WALK: &[&str] = &[
    "Walk(ray)   // Amanatides & Woo",
    "  find the first cell the ray enters",
    "  tMaxX, tMaxY = t at the next x wall, y wall",
    "  while inside the grid and t <= max_t",
    "    visit cell",
    "    if tMaxX < tMaxY: step in x; tMaxX += tDeltaX",
    "    if tMaxY < tMaxX: step in y; tMaxY += tDeltaY",
    "    if they are equal: step through the corner",
];

pub fn caption(cx: &StepCtx<GridRun>) -> String {
    let Some(step) = cx.step else {
        return String::new();
    };
    let k = cx.query.output.len();
    match *step {
        GridStep::Visit { cell, t0, t1, how } => {
            let via = match how {
                Stepped::Start => "It is the first cell the ray enters".to_string(),
                Stepped::X => "The vertical wall was nearer: step across x".to_string(),
                Stepped::Y => "The horizontal wall was nearer: step across y".to_string(),
                Stepped::Corner => "Both walls at once: step through the corner".to_string(),
            };
            format!(
                "{via}. Visit cell ({}, {}) as number {k}: the ray is inside for t from {} to {}.",
                cell[0],
                cell[1],
                fmt_num(t0),
                fmt_num(t1)
            )
        }
        GridStep::Exit { t, why } => match why {
            Exit::Missed => "The ray never enters the grid: no cell is visited.".to_string(),
            Exit::Bounds => format!(
                "At t = {} the ray leaves the grid. Done: {k} cells visited.",
                fmt_num(t)
            ),
            Exit::MaxT => format!(
                "The ray ends at t = max_t = {} inside the grid. Done: {k} cells visited.",
                fmt_num(t)
            ),
        },
    }
}

/// The t at which the ray meets the next wall across each axis from cell
/// (i, j), if it moves along that axis at all.
fn next_walls(g: &UniformGrid, ray: &Ray, i: u32, j: u32) -> (Option<f64>, Option<f64>) {
    let b = g.cell_box(i, j);
    let wall = |o: f64, d: f64, lo: f64, hi: f64| {
        if d > 0.0 {
            Some((hi - o) / d)
        } else if d < 0.0 {
            Some((lo - o) / d)
        } else {
            None
        }
    };
    (
        wall(ray.origin.x, ray.dir.x, b.min.x, b.max.x),
        wall(ray.origin.y, ray.dir.y, b.min.y, b.max.y),
    )
}

pub fn draw(c: &mut Canvas, lay: &Layout, run: &GridRun, cx: &StepCtx<GridRun>, hot: Option<u32>) {
    let th = c.theme.clone();
    let (g, ray) = (&run.grid, &run.ray);
    let inner = layout::panel(c, lay.scene, "Scene");
    let mut world = g.bounds.grown(ray.origin);
    if ray.max_t.is_finite() {
        world = world.grown(ray.at(ray.max_t));
    }
    let view = c.scene_view(world, inner, 0.04);
    c.list.scene = Some(view.map());
    let sp = |p: DVec2| view.to_screen(p);
    let visits = cx.query_facts.visits();
    let cur = match cx.step {
        Some(GridStep::Visit { cell, .. }) => Some(*cell),
        _ => None,
    };
    // Visited cells, shaded.
    for &(cell, ..) in visits {
        let r = view.rect(&g.cell_box(cell[0], cell[1]));
        c.rect(r, Some(th.tint(th.front, 0.35)), None);
    }
    // The grid lines (thin when there are many cells).
    let dense = g.nx.max(g.ny) > 64;
    let w = if dense { 0.5 } else { 1.0 };
    let bx = view.rect(&g.bounds);
    if g.nx <= 256 {
        for i in 0..=g.nx {
            let x = bx.min.x + bx.width() * i as f32 / g.nx as f32;
            c.line(Pt::new(x, bx.min.y), Pt::new(x, bx.max.y), Stroke::new(th.muted, w));
        }
    }
    if g.ny <= 256 {
        for j in 0..=g.ny {
            let y = bx.min.y + bx.height() * j as f32 / g.ny as f32;
            c.line(Pt::new(bx.min.x, y), Pt::new(bx.max.x, y), Stroke::new(th.muted, w));
        }
    }
    c.rect(bx, None, Some(Stroke::new(th.ink, 1.4)));
    if let Some(cell) = cur.or(hot.map(|h| [h % 65536, h / 65536])) {
        if cell[0] < g.nx && cell[1] < g.ny {
            let r = view.rect(&g.cell_box(cell[0], cell[1]));
            c.rect(r, None, Some(Stroke::new(th.current, 3.0)));
        }
    }
    // The ray.
    let far = if ray.max_t.is_finite() {
        ray.max_t
    } else {
        (view.world.size().length() + (view.world.center() - ray.origin).length()) / ray.dir.length().max(1e-12)
    };
    let a = sp(ray.origin);
    let b = sp(ray.at(far));
    c.arrow(a, b, Stroke::new(th.ray, 2.0), 9.0);
    c.circle(a, 4.0, Some(th.ray), None);
    if let Some(&(_, t0, t1, _)) = visits.last() {
        c.line(sp(ray.at(t0)), sp(ray.at(t1)), Stroke::new(th.ray, 5.0));
        c.marker(Marker::Dot, sp(ray.at(t1)), 3.5, th.done);
    }
    c.reserve(Rect::from_min_max(a - Pt::splat(5.0), a + Pt::splat(5.0)));
    c.label(&Canvas::spots_around(a, 9.0), "ray", 13.0, th.ray, &inner);
    // Visit numbers, in the cells.
    for (k, &(cell, ..)) in visits.iter().enumerate() {
        let r = view.rect(&g.cell_box(cell[0], cell[1]));
        let s = format!("{}", k + 1);
        let size = (r.height() * 0.45).min(14.0);
        if size >= 7.0 && text::width(Font::Sans, size, &s) < r.width() - 2.0 {
            let spot = [(r.center() + Pt::new(0.0, -r.height() * 0.18), Anchor::Center)];
            c.label(&spot, &s, size, th.text, &r.inset(-1.0));
        }
    }
    for j in 0..g.ny.min(256) {
        for i in 0..g.nx.min(256) {
            c.list.targets.push((view.rect(&g.cell_box(i, j)), j * 65536 + i));
        }
    }

    // The table of visits, where a tree would be.
    if let Some(tree_r) = lay.tree {
        let area = layout::panel(c, tree_r, "Cells visited, with the ray's t inside each");
        let row = 19.0;
        let rows = ((area.height() / row) as usize).saturating_sub(1).max(1);
        let cols_x = [0.0, 60.0, 150.0, 240.0, 320.0];
        // The columns that fit the panel, header and cells alike.
        let fits = |x: f32, s: &str, size: f32, font: Font| area.min.x + x + text::width(font, size, s) <= area.max.x;
        let heads = ["#", "cell", "t enter", "t leave", "via"];
        for (x, h) in cols_x.iter().zip(heads) {
            if !fits(*x, h, 12.0, Font::Sans) {
                continue;
            }
            c.text(
                area.min + Pt::new(*x, 0.0),
                h,
                12.0,
                Anchor::TopLeft,
                Font::Sans,
                th.muted,
            );
        }
        let skip = visits.len().saturating_sub(rows);
        for (r, (k, &(cell, t0, t1, how))) in visits.iter().enumerate().skip(skip).enumerate() {
            let y = area.min.y + row * (r as f32 + 1.0);
            let how = match how {
                Stepped::Start => "start",
                Stepped::X => "x",
                Stepped::Y => "y",
                Stepped::Corner => "corner",
            };
            let cells = [
                format!("{}", k + 1),
                format!("({}, {})", cell[0], cell[1]),
                fmt_num(t0),
                fmt_num(t1),
                how.to_string(),
            ];
            let col = if cur == Some(cell) && k + 1 == visits.len() {
                th.current
            } else {
                th.text
            };
            for ((x, s), h) in cols_x.iter().zip(cells.iter()).zip(heads) {
                if fits(*x, h, 12.0, Font::Sans) && fits(*x, s, 12.5, Font::Mono) {
                    c.text(Pt::new(area.min.x + x, y), s, 12.5, Anchor::TopLeft, Font::Mono, col);
                }
            }
        }
    }

    // The walls ahead, in the stack's place.
    let mut entries = Vec::new();
    if let Some(cell) = cur {
        let (tx, ty) = next_walls(g, ray, cell[0], cell[1]);
        let mut e: Vec<(String, f64)> = Vec::new();
        if let Some(t) = tx {
            e.push(("tMaxX".into(), t));
        }
        if let Some(t) = ty {
            e.push(("tMaxY".into(), t));
        }
        e.sort_by(|a, b| a.1.total_cmp(&b.1));
        entries = e
            .into_iter()
            .map(|(name, t)| Entry {
                name,
                key: Some(t),
                code: None,
            })
            .collect();
    }
    layout::stack(c, lay.stack, "Next walls", "next", &entries);
    layout::output_lazy(
        c,
        lay.output,
        "Cells visited",
        visits.len(),
        &|k| format!("({}, {})", visits[k].0[0], visits[k].0[1]),
        &|_| None,
        cur.is_some(),
    );
    let line = match cx.step {
        None => None,
        Some(GridStep::Visit { how, .. }) => Some(match how {
            Stepped::Start => 1,
            _ => 4,
        }),
        Some(GridStep::Exit { .. }) => Some(3),
    };
    layout::code(c, lay.code, "Pseudo-code: walking a uniform grid", WALK, line);
}
