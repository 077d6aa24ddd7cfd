//! A uniform grid: the bounds cut into `nx × ny` equal cells.
//!
//! The simplest spatial structure: no tree at all, and a ray finds the cells it
//! passes through by walking from cell to neighbouring cell, in order, as in
//! Amanatides and Woo's "fast voxel traversal". At each step the ray crosses
//! whichever cell wall (vertical or horizontal) it reaches first.

mod objects;
mod step;

pub use objects::GridObjects;
pub use step::{Exit, GridStep, Stepped, SHAPE_CODE};

use crate::geom::{Aabb, Ray};
use crate::trace::{NoTrace, Tracer};

/// A uniform grid of `nx × ny` cells over `bounds`. Cell `(i, j)` counts `i`
/// from `min.x` and `j` from `min.y`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UniformGrid {
    pub bounds: Aabb,
    pub nx: u32,
    pub ny: u32,
}

impl UniformGrid {
    pub fn new(bounds: Aabb, nx: u32, ny: u32) -> Self {
        UniformGrid { bounds, nx, ny }
    }

    /// The bounds of cell `(i, j)`.
    pub fn cell_box(&self, i: u32, j: u32) -> Aabb {
        let w = self.bounds.size() / glam::DVec2::new(self.nx as f64, self.ny as f64);
        let min = self.bounds.min + w * glam::DVec2::new(i as f64, j as f64);
        Aabb::new(min, min + w)
    }

    /// The cells the ray passes through, in order.
    pub fn cast_ray(&self, ray: &Ray) -> Vec<[u32; 2]> {
        let mut out = Vec::new();
        self.cast_ray_into(ray, &mut out, &mut NoTrace);
        out
    }

    /// The walk. It starts in the cell holding the origin (or, for an origin
    /// outside, where the ray enters the bounds) and stops where the ray leaves
    /// the bounds or passes `max_t`.
    ///
    /// Where the ray starts exactly on a cell wall, it starts in the cell it
    /// moves into. Where it passes exactly through a cell corner, it steps
    /// diagonally, since it crosses no other cell. A ray running exactly along
    /// a wall walks the cells above or to the right of it. A ray that only
    /// touches the bounds visits nothing.
    pub fn cast_ray_into<T: Tracer<GridStep>>(&self, ray: &Ray, out: &mut Vec<[u32; 2]>, t: &mut T) {
        self.walk(ray, out, t, |_, _, _, _| false);
    }

    /// The walk, calling `visit(cell, t0, t1, tracer)` in each cell after
    /// its visit step; a visit that returns true ends the walk there, at t1
    /// (`Exit::Hit`).
    pub(crate) fn walk<T: Tracer<GridStep>>(
        &self,
        ray: &Ray,
        out: &mut Vec<[u32; 2]>,
        t: &mut T,
        mut visit: impl FnMut([u32; 2], f64, f64, &mut T) -> bool,
    ) {
        out.clear();
        let Some((t_start, t_end)) = ray.hit_box(&self.bounds, ray.max_t).filter(|(a, b)| b > a) else {
            t.step(GridStep::Exit {
                t: 0.0,
                why: Exit::Missed,
            });
            return;
        };
        let leaves_at = ray.hit_box(&self.bounds, f64::INFINITY).map_or(t_end, |(_, e)| e);
        let why = if leaves_at <= ray.max_t {
            Exit::Bounds
        } else {
            Exit::MaxT
        };
        let n = [self.nx, self.ny];
        let w = self.bounds.size() / glam::DVec2::new(self.nx as f64, self.ny as f64);
        let p = if t_start == 0.0 { ray.origin } else { ray.at(t_start) };
        let Some((mut cell, step, mut next)) = self.start_cell(ray, p) else {
            // Along the top or right wall of the bounds: there is no cell
            // above or right of it, so the ray only touches the bounds.
            t.step(GridStep::Exit {
                t: 0.0,
                why: Exit::Missed,
            });
            return;
        };
        let mut t_cur = t_start;
        let mut how = Stepped::Start;
        loop {
            let t_next = next[0].min(next[1]);
            let c = [cell[0] as u32, cell[1] as u32];
            out.push(c);
            let t1 = t_next.min(t_end);
            t.step(GridStep::Visit {
                cell: c,
                t0: t_cur,
                t1,
                how,
            });
            if visit(c, t_cur, t1, t) {
                t.step(GridStep::Exit { t: t1, why: Exit::Hit });
                return;
            }
            if t_next >= t_end {
                t.step(GridStep::Exit { t: t_end, why });
                return;
            }
            how = match next[0].total_cmp(&next[1]) {
                std::cmp::Ordering::Less => Stepped::X,
                std::cmp::Ordering::Greater => Stepped::Y,
                std::cmp::Ordering::Equal => Stepped::Corner,
            };
            for a in 0..2 {
                if next[a] == t_next {
                    cell[a] += step[a];
                    let (o, d, lo) = (ray.origin[a], ray.dir[a], self.bounds.min[a]);
                    next[a] = wall_t(o, d, lo, w[a], cell[a], step[a]);
                }
            }
            t_cur = t_next;
            if (0..2).any(|a| cell[a] < 0 || cell[a] >= n[a] as i64) {
                t.step(GridStep::Exit {
                    t: t_cur,
                    why: Exit::Bounds,
                });
                return;
            }
        }
    }

    /// The cell the walk starts in from `p`, the ray's first point in the
    /// bounds, with each axis's step and the ray parameter of its next
    /// wall; `None` for a ray along the top or right wall of the bounds.
    #[allow(clippy::type_complexity)]
    fn start_cell(&self, ray: &Ray, p: glam::DVec2) -> Option<([i64; 2], [i64; 2], [f64; 2])> {
        let n = [self.nx, self.ny];
        let w = self.bounds.size() / glam::DVec2::new(self.nx as f64, self.ny as f64);
        let mut cell = [0i64; 2];
        let mut step = [0i64; 2];
        let mut next = [f64::INFINITY; 2];
        for a in 0..2 {
            let (o, d, lo) = (ray.origin[a], ray.dir[a], self.bounds.min[a]);
            // The cell between the walls that hold p, the walls placed as
            // `cell_box` places them (the division alone may round across).
            let mut i = ((p[a] - lo) / w[a]).floor();
            if p[a] >= lo + (i + 1.0) * w[a] {
                i += 1.0;
            } else if p[a] < lo + i * w[a] {
                i -= 1.0;
            }
            if p[a] == lo + i * w[a] && d < 0.0 {
                i -= 1.0;
            }
            if d == 0.0 && (i >= n[a] as f64 || p[a] >= self.bounds.max[a]) {
                return None;
            }
            cell[a] = (i as i64).clamp(0, n[a] as i64 - 1);
            if d != 0.0 {
                step[a] = if d > 0.0 { 1 } else { -1 };
            }
            next[a] = wall_t(o, d, lo, w[a], cell[a], step[a]);
        }
        Some((cell, step, next))
    }
}

/// The ray parameter at which the ray reaches the next wall of cell `i` on one
/// axis, going in direction `step`; infinite if it never does. Computed from
/// the origin each time, so no error accumulates along the walk.
fn wall_t(o: f64, d: f64, lo: f64, w: f64, i: i64, step: i64) -> f64 {
    if step == 0 {
        return f64::INFINITY;
    }
    let k = if step > 0 { i + 1 } else { i };
    (lo + k as f64 * w - o) / d
}
