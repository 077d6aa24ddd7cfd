//! The drawing of a grid frame: the cells the ray visits, numbered in order,
//! with the ray, the walls ahead of it, and the table of visits.

use super::super::canvas::{clamp_to, Canvas, Marker, View};
use super::super::display::Dash;
use super::super::display::{Anchor, Font, Pt, Rect, Stroke};
use super::super::layout::{self, fmt_num, Entry, Layout};
use super::super::legend::{self, Swatch};
use super::super::source::StepCtx;
use super::super::text;
use super::super::theme::Theme;
use crate::geom::{Aabb, DVec2, Ray};
use crate::grid::{Exit, GridStep, Stepped, UniformGrid};
use crate::run::GridRun;
use crate::trace::Mark;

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

/// The walk with objects in the cells, mailboxed.
pub(super) const WALK_OBJECTS: &[&str] = &[
    "Trace(ray)   // a grid that holds objects",
    "  find the first cell the ray enters",
    "  while inside the grid and t <= max_t",
    "    Foreach object in cell",
    "      if its mailbox holds this ray: skip it",
    "      t_hit = min(object.intersect(ray), t_hit)",
    "    if t_hit <= t where the ray leaves the cell: stop",
    "    step to the nearer wall's cell (x, y or corner)",
];

pub fn caption(run: &GridRun, cx: &StepCtx<GridRun>) -> String {
    let Some(step) = cx.step else {
        return String::new();
    };
    let k = cx.query.output.len();
    let name = |s: u32| run.names().get(s as usize).cloned().unwrap_or_default();
    // What the walk cost, against the tree and the loop.
    let tally = || {
        run.objects.as_ref().map_or(String::new(), |o| {
            format!(
                " {} in {k} cells; the AABB tree makes {} and {}, the loop over every object {}.",
                text::count(cx.query_facts.tests(), "shape test"),
                text::count(o.tree_tests.0 as usize, "box test"),
                text::count(o.tree_tests.1 as usize, "shape test"),
                o.names.len()
            )
        })
    };
    match *step {
        GridStep::TestShape { shape, t } => match t {
            Some(t) => format!("{} is listed in this cell: test it. Hit at t = {}.", name(shape), fmt_num(t)),
            None => format!("{} is listed in this cell: test it. Miss.", name(shape)),
        },
        GridStep::Mailbox { shape } => format!(
            "{} is listed here too, but its mailbox holds this ray: it was tested in an earlier cell, and is not tested again.",
            name(shape)
        ),
        GridStep::Closest { shape, t } => {
            let mut s = format!("t_hit = {}: {} is the closest hit so far.", fmt_num(t), name(shape));
            if let Some(&(_, _, t1, _)) = cx.query_facts.visits().last().filter(|v| t > v.2) {
                s.push_str(&format!(
                    " But it lies beyond this cell (left at t = {}): a nearer one may be in the next cells. Walk on.",
                    fmt_num(t1)
                ));
            }
            s
        }
        GridStep::Exit { t, why: Exit::Hit } => {
            let (s, th) = cx.query_facts.closest().unwrap_or((0, t));
            format!(
                "The closest hit, {} at t = {}, lies in this cell (the ray leaves it at t = {}): no cell beyond can hold a nearer one. Stop.{}",
                name(s),
                fmt_num(th),
                fmt_num(t),
                tally()
            )
        }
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
                "At t = {} the ray leaves the grid. Done: {k} cells visited.{}",
                fmt_num(t),
                tally()
            ),
            Exit::MaxT => format!(
                "The ray ends at t = max_t = {} inside the grid. Done: {k} cells visited.{}",
                fmt_num(t),
                tally()
            ),
            Exit::Hit => String::new(),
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

/// What every layer of a grid frame reads.
struct Frame<'a> {
    th: Theme,
    run: &'a GridRun,
    cx: &'a StepCtx<'a, GridRun>,
    hot: Option<u32>,
    /// The cell the walk is in: its visit, and the tests made there.
    cur: Option<[u32; 2]>,
}

/// The frame as layers: the panel with its counter, the legend and the
/// view; the visited cells, the grid, the objects, the ray, the visit
/// numbers; then the table of visits, the walls ahead, the cells visited
/// and the pseudo-code.
pub fn draw(c: &mut Canvas, lay: &Layout, run: &GridRun, cx: &StepCtx<GridRun>, hot: Option<u32>) {
    let visits = cx.query_facts.visits();
    let cur = match cx.step {
        Some(
            GridStep::Visit { .. } | GridStep::TestShape { .. } | GridStep::Mailbox { .. } | GridStep::Closest { .. },
        ) => visits.last().map(|v| v.0),
        _ => None,
    };
    let f = Frame {
        th: c.theme.clone(),
        run,
        cx,
        hot,
        cur,
    };
    let inner = f.panel(c, lay);
    let (view_area, lay) = f.legend(c, lay, inner);
    let view = c.scene_view(f.world(), view_area, 0.04);
    c.list.scene = Some(view.map());
    f.cells(c, &view);
    f.objects(c, &view, view_area);
    f.ray(c, &view, view_area, inner);
    f.visit_numbers(c, &view);
    if let Some(tree_r) = lay.tree {
        f.visit_table(c, tree_r);
    }
    f.lists(c, &lay);
    f.code_panel(c, &lay);
}

impl Frame<'_> {
    /// The scene panel; with objects, the tests so far against the tree
    /// and against every object on its title line.
    fn panel(&self, c: &mut Canvas, lay: &Layout) -> Rect {
        let counter = self.run.objects.as_ref().map(|o| {
            let tests = self.cx.query_facts.tests();
            let (tree, every) = (o.tree_tests.0 + o.tree_tests.1, o.names.len());
            [
                format!("shape tests {tests} · AABB tree: {tree} tests · every object: {every}"),
                format!("{tests} shape tests · tree {tree} · every object {every}"),
            ]
        });
        match &counter {
            Some(forms) => layout::counted_panel(c, lay.scene, "Scene", forms, self.cx.frames),
            None => layout::panel(c, lay.scene, "Scene"),
        }
    }

    /// The grid, the ray's origin and its end.
    fn world(&self) -> Aabb {
        let (g, ray) = (&self.run.grid, &self.run.ray);
        let world = g.bounds.grown(ray.origin);
        if ray.max_t.is_finite() {
            world.grown(ray.at(ray.max_t))
        } else {
            world
        }
    }

    /// With objects, a legend of their states (a panel too short for a
    /// legend and a view keeps the view). Returns the view's area.
    fn legend(&self, c: &mut Canvas, lay: &Layout, inner: Rect) -> (Rect, Layout) {
        if self.run.objects.is_none() {
            return (inner, *lay);
        }
        let th = &self.th;
        let rows = vec![
            (Swatch::Line(Stroke::new(th.active, 2.2), None), "listed in this cell"),
            (Swatch::Line(Stroke::new(th.hit, 2.2), None), "tested: hit"),
            (
                Swatch::Line(Stroke::new(th.miss, 1.6).dashed(Dash::Dashed), None),
                "tested: miss",
            ),
            (
                Swatch::Line(Stroke::new(th.done, 1.0), Some(Marker::Diamond)),
                "closest hit so far",
            ),
        ];
        let present = || vec![true, true, true, self.cx.query_facts.closest().is_some()];
        let rows = if inner.height() < 150.0 { Vec::new() } else { rows };
        legend::place_in(c, lay, inner, rows, &present, self.world().size())
    }

    /// The visited cells, shaded; the grid lines (thin when there are many
    /// cells, none past 256 a side); the walk's (or the hovered) cell ringed.
    fn cells(&self, c: &mut Canvas, view: &View) {
        let (th, g) = (&self.th, &self.run.grid);
        for &(cell, ..) in self.cx.query_facts.visits() {
            let r = view.rect(&g.cell_box(cell[0], cell[1]));
            c.rect(r, Some(th.tint(th.front, 0.35)), None);
        }
        let w = if g.nx.max(g.ny) > 64 { 0.5 } else { 1.0 };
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
        if let Some(cell) = self.cur.or(self.hot.map(|h| [h % 65536, h / 65536])) {
            if cell[0] < g.nx && cell[1] < g.ny {
                let r = view.rect(&g.cell_box(cell[0], cell[1]));
                c.rect(r, None, Some(Stroke::new(th.current, 3.0)));
            }
        }
    }

    /// The objects: those listed in the current cell ringed, the tested
    /// ones by their verdict, the closest filled; their names inside.
    fn objects(&self, c: &mut Canvas, view: &View, view_area: Rect) {
        let (th, cx) = (&self.th, self.cx);
        let Some(o) = &self.run.objects else { return };
        let here: &[u32] = self.cur.map_or(&[], |c| o.held.in_cell(c));
        let step_shape = match cx.step {
            Some(GridStep::TestShape { shape, .. } | GridStep::Mailbox { shape } | GridStep::Closest { shape, .. }) => {
                Some(*shape)
            }
            _ => None,
        };
        let closest = cx.query_facts.closest();
        for (s, poly) in o.held.polys.iter().enumerate() {
            let s = s as u32;
            let pts: Vec<Pt> = poly.iter().map(|&p| view.to_screen(p)).collect();
            let mark = cx.query.mark(crate::grid::SHAPE_CODE + s);
            let fill = if closest.is_some_and(|(b, _)| b == s) {
                th.tint(th.hit, 0.6)
            } else if mark == Mark::Hit {
                th.tint(th.hit, 0.25)
            } else if mark == Mark::Miss {
                th.tint(th.ink, 0.05)
            } else {
                th.tint(th.ink, 0.18)
            };
            let st = if step_shape == Some(s) {
                Stroke::new(th.current, 2.6)
            } else if here.contains(&s) {
                Stroke::new(th.active, 2.2)
            } else if mark == Mark::Hit {
                Stroke::new(th.hit, 2.2)
            } else if mark == Mark::Miss {
                Stroke::new(th.miss, 1.6).dashed(Dash::Dashed)
            } else {
                Stroke::new(th.ink, 1.3)
            };
            c.polygon(pts, fill, Some(st));
        }
        if let Some((_, t)) = closest {
            c.closest_hit(view.to_screen(self.run.ray.at(t)), t, &view_area);
        }
        for (s, poly) in o.held.polys.iter().enumerate() {
            let q: Vec<Pt> = poly.iter().map(|&p| view.to_screen(p)).collect();
            c.label_inside(&q, &o.names[s], 12.0, th.text, &view_area);
        }
    }

    /// The ray, and its stretch inside the walk's cell.
    fn ray(&self, c: &mut Canvas, view: &View, view_area: Rect, inner: Rect) {
        let (th, ray) = (&self.th, &self.run.ray);
        let sp = |p: DVec2| view.to_screen(p);
        let far = if ray.max_t.is_finite() {
            ray.max_t
        } else {
            (view.world.size().length() + (view.world.center() - ray.origin).length()) / ray.dir.length().max(1e-12)
        };
        let (a, b) = (sp(ray.origin), sp(ray.at(far)));
        c.arrow(a, clamp_to(a, b, &view_area), Stroke::new(th.ray, 2.0), 9.0);
        c.circle(a, 4.0, Some(th.ray), None);
        if let Some(&(_, t0, t1, _)) = self.cx.query_facts.visits().last() {
            c.line(sp(ray.at(t0)), sp(ray.at(t1)), Stroke::new(th.ray, 5.0));
            c.marker(Marker::Dot, sp(ray.at(t1)), 3.5, th.done);
        }
        c.reserve(Rect::from_min_max(a - Pt::splat(5.0), a + Pt::splat(5.0)));
        c.label(&Canvas::spots_around(a, 9.0), "ray", 13.0, th.ray, &inner);
    }

    /// Each visited cell's number, inside it where it fits; every cell a
    /// hover target (up to 256 a side).
    fn visit_numbers(&self, c: &mut Canvas, view: &View) {
        let g = &self.run.grid;
        for (k, &(cell, ..)) in self.cx.query_facts.visits().iter().enumerate() {
            let r = view.rect(&g.cell_box(cell[0], cell[1]));
            let s = format!("{}", k + 1);
            let size = (r.height() * 0.45).min(14.0);
            if size >= 7.0 && text::width(Font::Sans, size, &s) < r.width() - 2.0 {
                let spot = [(r.center() + Pt::new(0.0, -r.height() * 0.18), Anchor::Center)];
                c.label(&spot, &s, size, self.th.text, &r.inset(-1.0));
            }
        }
        for j in 0..g.ny.min(256) {
            for i in 0..g.nx.min(256) {
                c.list.targets.push((view.rect(&g.cell_box(i, j)), j * 65536 + i));
            }
        }
    }

    /// The table of visits, where a tree would be: the last ones that fit,
    /// in the columns that fit the panel, header and cells alike.
    fn visit_table(&self, c: &mut Canvas, tree_r: Rect) {
        let (th, visits) = (&self.th, self.cx.query_facts.visits());
        let area = layout::panel(c, tree_r, "Cells visited, with the ray's t inside each");
        let row = 19.0;
        let rows = ((area.height() / row) as usize).saturating_sub(1).max(1);
        let cols_x = [0.0, 60.0, 150.0, 240.0, 320.0];
        let fits = |x: f32, s: &str, size: f32, font: Font| area.min.x + x + text::width(font, size, s) <= area.max.x;
        let heads = ["#", "cell", "t enter", "t leave", "via"];
        for (x, h) in cols_x.iter().zip(heads) {
            if fits(*x, h, 12.0, Font::Sans) {
                c.text(
                    area.min + Pt::new(*x, 0.0),
                    h,
                    12.0,
                    Anchor::TopLeft,
                    Font::Sans,
                    th.muted,
                );
            }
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
            let col = if self.cur == Some(cell) && k + 1 == visits.len() {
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

    /// The walls ahead, in the stack's place, and the cells visited.
    fn lists(&self, c: &mut Canvas, lay: &Layout) {
        let (g, ray, visits) = (&self.run.grid, &self.run.ray, self.cx.query_facts.visits());
        let mut entries = Vec::new();
        if let Some(cell) = self.cur {
            let (tx, ty) = next_walls(g, ray, cell[0], cell[1]);
            let mut e: Vec<(String, f64)> = Vec::new();
            e.extend(tx.map(|t| ("tMaxX".to_string(), t)));
            e.extend(ty.map(|t| ("tMaxY".to_string(), t)));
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
        let item = |k: usize| format!("({}, {})", visits[k].0[0], visits[k].0[1]);
        let last = self.cur.is_some();
        layout::output_lazy(c, lay.output, "Cells visited", visits.len(), &item, &|_| None, last);
    }

    /// The pseudo-code of the walk (with objects, or without), at the
    /// step's line.
    fn code_panel(&self, c: &mut Canvas, lay: &Layout) {
        let step = self.cx.step;
        if self.run.objects.is_some() {
            let line = step.map(|s| match *s {
                GridStep::Visit {
                    how: Stepped::Start, ..
                } => 1,
                GridStep::Visit { .. } => 7,
                GridStep::Mailbox { .. } => 4,
                GridStep::TestShape { .. } | GridStep::Closest { .. } => 5,
                GridStep::Exit { why: Exit::Hit, .. } => 6,
                GridStep::Exit { .. } => 2,
            });
            let title = "Pseudo-code: a grid that holds objects";
            layout::code(c, lay.code, title, WALK_OBJECTS, line);
            return;
        }
        let line = match step {
            None => None,
            Some(GridStep::Visit { how, .. }) => Some(match how {
                Stepped::Start => 1,
                _ => 4,
            }),
            Some(GridStep::Exit { .. }) => Some(3),
            Some(_) => None,
        };
        layout::code(c, lay.code, "Pseudo-code: walking a uniform grid", WALK, line);
    }
}
