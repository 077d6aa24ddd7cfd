//! A uniform grid that holds objects: each object is listed in every cell
//! its box overlaps, and a ray walking the cells tests the objects listed
//! in each, nearest cells first, so it can stop at the first cell that
//! holds its closest hit.

use super::{GridStep, UniformGrid};
use crate::geom::{Aabb, DVec2, Ray};
use crate::trace::Tracer;

/// The objects of a grid: their world polygons and boxes, and each
/// non-empty cell's list.
#[derive(Clone, Debug, PartialEq)]
pub struct GridObjects {
    pub polys: Vec<Vec<DVec2>>,
    pub boxes: Vec<Aabb>,
    /// Each cell that lists an object, by its code (`j · 65536 + i`), in
    /// code order, with its objects in input order.
    pub cells: Vec<(u32, Vec<u32>)>,
}

impl GridObjects {
    /// The objects listed in cell `c`.
    pub fn in_cell(&self, c: [u32; 2]) -> &[u32] {
        let code = c[1] * 65536 + c[0];
        match self.cells.binary_search_by_key(&code, |e| e.0) {
            Ok(k) => &self.cells[k].1,
            Err(_) => &[],
        }
    }
}

impl UniformGrid {
    /// The cells a closed box overlaps, as `(i0..=i1, j0..=j1)`: a box that
    /// only touches a cell's wall is in that cell too. `None` outside.
    pub fn cells_of(&self, b: &Aabb) -> Option<([u32; 2], [u32; 2])> {
        if b.is_empty() || !b.overlaps(&self.bounds) {
            return None;
        }
        let n = [self.nx, self.ny];
        let w = self.bounds.size() / DVec2::new(self.nx as f64, self.ny as f64);
        let mut lo = [0u32; 2];
        let mut hi = [0u32; 2];
        for a in 0..2 {
            let u0 = (b.min[a] - self.bounds.min[a]) / w[a];
            let u1 = (b.max[a] - self.bounds.min[a]) / w[a];
            // A box starting exactly on a wall is also in the cell before.
            let i0 = if u0 == u0.floor() { u0 - 1.0 } else { u0.floor() };
            lo[a] = i0.clamp(0.0, (n[a] - 1) as f64) as u32;
            hi[a] = u1.floor().clamp(0.0, (n[a] - 1) as f64) as u32;
        }
        Some((lo, hi))
    }

    /// How many cell entries registering these boxes makes (for refusing a
    /// scene too big before the work).
    pub fn registrations(&self, boxes: &[Aabb]) -> u64 {
        boxes
            .iter()
            .filter_map(|b| self.cells_of(b))
            .map(|(lo, hi)| (hi[0] - lo[0] + 1) as u64 * (hi[1] - lo[1] + 1) as u64)
            .sum()
    }

    /// Lists each object in every cell its world box overlaps.
    pub fn register(&self, polys: Vec<Vec<DVec2>>) -> GridObjects {
        let boxes: Vec<Aabb> = polys.iter().map(|p| Aabb::from_points(p.iter().copied())).collect();
        let mut entries: Vec<(u32, u32)> = Vec::new();
        for (s, b) in boxes.iter().enumerate() {
            if let Some((lo, hi)) = self.cells_of(b) {
                for j in lo[1]..=hi[1] {
                    for i in lo[0]..=hi[0] {
                        entries.push((j * 65536 + i, s as u32));
                    }
                }
            }
        }
        entries.sort_unstable();
        let mut cells: Vec<(u32, Vec<u32>)> = Vec::new();
        for (code, s) in entries {
            match cells.last_mut() {
                Some((c, list)) if *c == code => list.push(s),
                _ => cells.push((code, vec![s])),
            }
        }
        GridObjects { polys, boxes, cells }
    }

    /// The closest hit of the ray among the objects, walking the cells: in
    /// each cell, the objects listed there that no earlier cell listed
    /// (each object's mailbox holds the ray that tested it: one test per
    /// object per ray), and the walk stops after the first cell whose exit
    /// lies at or beyond the closest hit so far. Returns the hit (object,
    /// t) and the number of shape tests; `cells` gets the cells visited.
    pub fn cast_ray_objects<T: Tracer<GridStep>>(
        &self,
        ray: &Ray,
        objs: &GridObjects,
        cells: &mut Vec<[u32; 2]>,
        t: &mut T,
    ) -> (Option<(u32, f64)>, u32) {
        let mut tested = vec![false; objs.polys.len()];
        let mut best: Option<(u32, f64)> = None;
        let mut tests = 0u32;
        self.walk(ray, cells, t, |c, _, t1, t| {
            for &s in objs.in_cell(c) {
                if tested[s as usize] {
                    t.step(GridStep::Mailbox { shape: s });
                    continue;
                }
                tested[s as usize] = true;
                tests += 1;
                let hit = ray.hit_polygon(&objs.polys[s as usize], ray.max_t);
                t.step(GridStep::TestShape { shape: s, t: hit });
                // Closer wins; on a tie, the earlier object.
                if let Some(th) = hit.filter(|&th| best.is_none_or(|(bs, bt)| th < bt || (th == bt && s < bs))) {
                    best = Some((s, th));
                    t.step(GridStep::Closest { shape: s, t: th });
                }
            }
            best.is_some_and(|(_, bt)| bt <= t1)
        });
        (best, tests)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_closed_box_is_listed_in_every_cell_it_touches() {
        let g = UniformGrid::new(Aabb::new(DVec2::ZERO, DVec2::splat(4.0)), 4, 4);
        let b = Aabb::new(DVec2::new(1.0, 1.5), DVec2::new(2.0, 1.7));
        assert_eq!(
            g.cells_of(&b),
            Some(([0, 1], [2, 1])),
            "walls at x = 1 and x = 2 touch three columns"
        );
        let outside = Aabb::new(DVec2::splat(5.0), DVec2::splat(6.0));
        assert_eq!(g.cells_of(&outside), None);
        let corner = Aabb::new(DVec2::splat(4.0), DVec2::splat(5.0));
        assert_eq!(
            g.cells_of(&corner),
            Some(([3, 3], [3, 3])),
            "touching the bounds' corner"
        );
        assert_eq!(g.registrations(&[b, outside, corner]), 4);
    }
}
