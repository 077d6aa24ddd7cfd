//! The grid walk against an independent computation: the cells whose interior
//! the ray passes through for a positive length, in order of entry.

mod common;

use common::first_crossing;

use proptest::prelude::*;
use treestep::geom::{Aabb, DVec2, Ray};
use treestep::grid::{GridStep, UniformGrid};
use treestep::trace::Recorder;

/// The interval of t in [0, max_t] during which the ray is inside the box,
/// written out independently (with no reciprocal trick).
fn inside(o: DVec2, d: DVec2, max_t: f64, b: &Aabb) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (0.0f64, max_t);
    for a in 0..2 {
        if d[a] == 0.0 {
            if o[a] < b.min[a] || o[a] > b.max[a] {
                return None;
            }
        } else {
            let t1 = (b.min[a] - o[a]) / d[a];
            let t2 = (b.max[a] - o[a]) / d[a];
            lo = lo.max(t1.min(t2));
            hi = hi.min(t1.max(t2));
        }
    }
    (lo <= hi).then_some((lo, hi))
}

fn check_walk(g: &UniformGrid, o: DVec2, d: DVec2, max_t: f64) -> Result<(), TestCaseError> {
    let ray = Ray::with_max_t(o, d, max_t);
    let mut rec = Recorder::new();
    let mut got = Vec::new();
    g.cast_ray_into(&ray, &mut got, &mut rec);
    let scale = d.length() * (g.bounds.size().max_element() + o.abs().max_element() + 1.0);
    let eps = 1e-9 * scale.max(1.0) / d.length();
    let mut want: Vec<(f64, [u32; 2])> = Vec::new();
    for j in 0..g.ny {
        for i in 0..g.nx {
            if let Some((a, b)) = inside(o, d, max_t, &g.cell_box(i, j)) {
                if b - a > eps {
                    want.push((a, [i, j]));
                }
            }
        }
    }
    want.sort_by(|x, y| x.0.total_cmp(&y.0));
    // Every cell passed through is visited...
    for (_, c) in &want {
        prop_assert!(got.contains(c), "cell {c:?} missing from {got:?}");
    }
    // ...and every visited cell is at least touched, once, in order of entry.
    let mut last = f64::NEG_INFINITY;
    for (k, c) in got.iter().enumerate() {
        prop_assert!(!got[..k].contains(c), "cell {c:?} visited twice");
        let (a, _) = inside(o, d, max_t, &g.cell_box(c[0], c[1]))
            .or_else(|| inside(o, d, max_t + eps, &g.cell_box(c[0], c[1])))
            .ok_or_else(|| TestCaseError::fail(format!("cell {c:?} is not on the ray")))?;
        prop_assert!(a >= last - eps, "cells out of order");
        last = a;
    }
    prop_assert_eq!(
        rec.steps.iter().filter(|s| matches!(s, GridStep::Visit { .. })).count(),
        got.len()
    );
    let ends = matches!(rec.steps.last(), Some(GridStep::Exit { .. }));
    prop_assert!(ends, "the walk ends with an exit step");
    Ok(())
}

proptest! {
    #![proptest_config(common::seeded(0x6D1D, 400))]

    #[test]
    fn the_walk_visits_exactly_the_cells_the_ray_crosses(
        (x0, y0, w, h) in (-20.0..20.0f64, -20.0..20.0f64, 0.5..30.0f64, 0.5..30.0f64),
        (nx, ny) in (1..24u32, 1..24u32),
        (ox, oy) in (-30.0..50.0f64, -30.0..50.0f64),
        a in 0.0..std::f64::consts::TAU,
        max_t in prop_oneof![Just(f64::INFINITY), 0.1..60.0f64],
    ) {
        let g = UniformGrid::new(Aabb::new(DVec2::new(x0, y0), DVec2::new(x0 + w, y0 + h)), nx, ny);
        check_walk(&g, DVec2::new(ox, oy), DVec2::new(a.cos(), a.sin()) * 2.0, max_t)?;
    }

    #[test]
    fn walks_on_lattice_rays_through_corners_and_along_walls(
        (nx, ny) in (1..12u32, 1..12u32),
        (ox, oy) in (-2..14i32, -2..14i32),
        (dx, dy) in (-3..=3i32, -3..=3i32),
        max_t in prop_oneof![Just(f64::INFINITY), (1..20u32).prop_map(|t| t as f64 * 0.5)],
    ) {
        prop_assume!(dx != 0 || dy != 0);
        let g = UniformGrid::new(Aabb::new(DVec2::ZERO, DVec2::new(nx as f64, ny as f64)), nx, ny);
        let o = DVec2::new(ox as f64 * 0.5, oy as f64 * 0.5);
        let d = DVec2::new(dx as f64, dy as f64);
        let ray = Ray::with_max_t(o, d, max_t);
        let cells = g.cast_ray(&ray);
        // A ray running along a wall passes through no interior; every other
        // lattice ray is checked exactly.
        let along_wall = (dx == 0 && (o.x.fract() == 0.0)) || (dy == 0 && (o.y.fract() == 0.0));
        if !along_wall {
            check_walk(&g, o, d, max_t)?;
        } else {
            prop_assert!(cells.windows(2).all(|w| w[0] != w[1]));
        }
    }
}

#[test]
fn a_diagonal_through_corners_steps_diagonally() {
    let g = UniformGrid::new(Aabb::new(DVec2::ZERO, DVec2::splat(3.0)), 3, 3);
    let cells = g.cast_ray(&Ray::new(DVec2::ZERO, DVec2::ONE));
    assert_eq!(cells, [[0, 0], [1, 1], [2, 2]]);
}

#[test]
fn an_origin_on_a_wall_starts_in_the_cell_the_ray_moves_into() {
    let g = UniformGrid::new(Aabb::new(DVec2::ZERO, DVec2::new(4.0, 1.0)), 4, 1);
    let left = g.cast_ray(&Ray::new(DVec2::new(2.0, 0.5), -DVec2::X));
    assert_eq!(left, [[1, 0], [0, 0]]);
    let right = g.cast_ray(&Ray::new(DVec2::new(2.0, 0.5), DVec2::X));
    assert_eq!(right, [[2, 0], [3, 0]]);
}

#[test]
fn the_walk_stops_at_max_t_and_at_the_bounds_and_enters_from_outside() {
    let g = UniformGrid::new(Aabb::new(DVec2::ZERO, DVec2::new(4.0, 1.0)), 4, 1);
    assert_eq!(
        g.cast_ray(&Ray::with_max_t(DVec2::new(0.5, 0.5), DVec2::X, 1.2)),
        [[0, 0], [1, 0]]
    );
    assert_eq!(g.cast_ray(&Ray::new(DVec2::new(-3.0, 0.5), DVec2::X)).len(), 4);
    assert!(
        g.cast_ray(&Ray::new(DVec2::new(-3.0, 2.5), DVec2::X)).is_empty(),
        "a miss visits nothing"
    );
    assert!(
        g.cast_ray(&Ray::new(DVec2::new(5.0, 0.5), DVec2::X)).is_empty(),
        "pointing away"
    );
}

proptest! {
    #![proptest_config(common::seeded(0x6B1D, 300))]

    /// A grid that holds objects finds the closest hit that testing every
    /// object finds; lists each object in exactly the cells its closed box
    /// overlaps; tests an object at most once, and only one listed in a
    /// cell it walked; walks a prefix of the plain walk, stopping at the
    /// first cell the closest hit lies within.
    #[test]
    fn a_grid_with_objects_finds_the_closest_hit_testing_each_once(
        nx in 1u32..12, ny in 1u32..12,
        shapes in prop::collection::vec((0.5..19.5f64, 0.5..19.5f64, 0.1..2.0f64, 0usize..2), 0..20),
        o in (-5.0..25.0f64, -5.0..25.0f64),
        a in 0.0..std::f64::consts::TAU,
        max_t in prop_oneof![Just(f64::INFINITY), 1.0..40.0f64],
        coarse in any::<bool>(),
    ) {
        let g = UniformGrid::new(Aabb::new(DVec2::ZERO, DVec2::splat(20.0)), nx, ny);
        // Coarse scenes put box edges exactly on cell walls.
        let snap = |v: f64| if coarse { (v * 2.0).round() / 2.0 } else { v };
        let polys: Vec<Vec<DVec2>> = shapes.iter().map(|&(x, y, r, k)| {
            let (x, y, r) = (snap(x), snap(y), snap(r).max(0.5));
            let r = r.min(x).min(y).min(20.0 - x).min(20.0 - y);
            if k == 0 {
                vec![DVec2::new(x - r, y - r), DVec2::new(x + r, y - r), DVec2::new(x, y + r)]
            } else {
                vec![DVec2::new(x - r, y - r), DVec2::new(x + r, y - r), DVec2::new(x + r, y + r), DVec2::new(x - r, y + r)]
            }
        }).collect();
        let held = g.register(polys.clone());
        for j in 0..ny {
            for i in 0..nx {
                let cell = g.cell_box(i, j);
                let want: Vec<u32> = (0..polys.len() as u32).filter(|&s| {
                    let b = Aabb::from_points(polys[s as usize].iter().copied());
                    b.min.x <= cell.max.x && cell.min.x <= b.max.x && b.min.y <= cell.max.y && cell.min.y <= b.max.y
                }).collect();
                prop_assert_eq!(held.in_cell([i, j]), want.as_slice(), "cell ({}, {})", i, j);
            }
        }
        let (o, d) = (DVec2::new(o.0, o.1), DVec2::new(a.cos(), a.sin()));
        let ray = Ray::with_max_t(o, d, max_t);
        let mut rec = Recorder::new();
        let mut cells = Vec::new();
        let (hit, tests) = g.cast_ray_objects(&ray, &held, &mut cells, &mut rec);
        let want = polys.iter().enumerate()
            .filter_map(|(s, p)| first_crossing(o, d, p, max_t).map(|t| (s as u32, t)))
            .min_by(|x, y| x.1.total_cmp(&y.1).then(x.0.cmp(&y.0)));
        match (hit, want) {
            (None, None) => {}
            (Some((_, t)), Some((_, wt))) => prop_assert!((t - wt).abs() <= 1e-9 * wt.max(1.0), "t {} against {}", t, wt),
            (h, w) => return Err(TestCaseError::fail(format!("grid {h:?}, every object {w:?}"))),
        }
        let steps = rec.finish().unwrap();
        let mut tested = Vec::new();
        let mut here: Vec<u32> = Vec::new();
        for s in &steps {
            match *s {
                GridStep::Visit { cell, .. } => here = held.in_cell(cell).to_vec(),
                GridStep::TestShape { shape, .. } => {
                    prop_assert!(!tested.contains(&shape), "object {} tested twice", shape);
                    prop_assert!(here.contains(&shape), "object {} is not listed in the cell", shape);
                    tested.push(shape);
                }
                GridStep::Mailbox { shape } => prop_assert!(tested.contains(&shape) && here.contains(&shape)),
                _ => {}
            }
        }
        prop_assert_eq!(tested.len() as u32, tests);
        let plain = g.cast_ray(&ray);
        prop_assert!(plain.starts_with(&cells), "a prefix of the plain walk");
        let visits: Vec<(f64, f64)> = steps.iter().filter_map(|s| match *s {
            GridStep::Visit { t0, t1, .. } => Some((t0, t1)),
            _ => None,
        }).collect();
        match hit {
            Some((_, t)) if cells.len() < plain.len() || matches!(steps.last(), Some(GridStep::Exit { why: treestep::grid::Exit::Hit, .. })) => {
                let last = visits.last().unwrap();
                prop_assert!(t <= last.1, "stopped at the cell holding the hit");
                for v in &visits[..visits.len() - 1] {
                    prop_assert!(t > v.1, "not before it");
                }
            }
            _ => prop_assert_eq!(&cells, &plain, "no hit: the whole walk"),
        }
    }
}

/// Wall `k` of `n` on axis `a` as the grid places its cells' walls.
fn wall(g: &UniformGrid, a: usize, k: u32) -> f64 {
    let n = [g.nx, g.ny][a];
    let w = g.bounds.size()[a] / n as f64;
    g.bounds.min[a] + k as f64 * w
}

/// An independent walk, for any ray: the cells in whose interior the ray
/// spends a positive length, by order of entry, where a ray running along
/// a wall (no motion on an axis) counts as inside the cells above or right
/// of that wall, and not at all along the bounds' top or right wall.
fn cells_by_intervals(g: &UniformGrid, ray: &Ray) -> Vec<[u32; 2]> {
    let (o, d) = (ray.origin, ray.dir);
    let Some((lo, hi)) = ray.hit_box(&g.bounds, ray.max_t) else {
        return Vec::new();
    };
    let n = [g.nx, g.ny];
    let mut found: Vec<(f64, [u32; 2])> = Vec::new();
    for j in 0..g.ny {
        'cell: for i in 0..g.nx {
            let c = [i, j];
            let (mut t0, mut t1) = (lo, hi);
            for a in 0..2 {
                let (w0, w1) = (wall(g, a, c[a]), wall(g, a, c[a] + 1));
                if d[a] == 0.0 {
                    let top = if c[a] + 1 == n[a] { w1.min(g.bounds.max[a]) } else { w1 };
                    if !(w0 <= o[a] && o[a] < top) {
                        continue 'cell;
                    }
                } else {
                    let (ta, tb) = ((w0 - o[a]) / d[a], (w1 - o[a]) / d[a]);
                    t0 = t0.max(ta.min(tb));
                    t1 = t1.min(ta.max(tb));
                }
            }
            if t0 < t1 {
                found.push((t0, c));
            }
        }
    }
    found.sort_by(|x, y| x.0.total_cmp(&y.0));
    found.into_iter().map(|(_, c)| c).collect()
}

proptest! {
    #![proptest_config(common::seeded(0x3A11, 600))]

    /// Rays along every wall of random grids, the bounds' own four among
    /// them, each way, and rays through every kind of corner, against the
    /// independent walk, exactly (issue 32, item 11).
    #[test]
    fn rays_along_walls_and_through_corners_walk_as_the_contract_says(
        (x0, y0, w, h) in (-20.0..20.0f64, -20.0..20.0f64, 0.5..30.0f64, 0.5..30.0f64),
        (nx, ny) in (1..16u32, 1..16u32),
        axis in 0..2usize,
        k in 0..=16u32,
        (along, speed) in (-40.0..60.0f64, prop_oneof![-3.0..-0.1f64, 0.1..3.0f64]),
        (cx, cy) in (0..=16u32, 0..=16u32),
        (fx, fy) in (0.0..1.0f64, 0.0..1.0f64),
        max_t in prop_oneof![Just(f64::INFINITY), 0.1..60.0f64],
    ) {
        let g = UniformGrid::new(Aabb::new(DVec2::new(x0, y0), DVec2::new(x0 + w, y0 + h)), nx, ny);
        let n = [nx, ny];
        let k = k.min(n[axis]);
        // Along wall k of `axis`: the bounds' own at 0 and n.
        let at = if k == n[axis] { g.bounds.max[axis] } else { wall(&g, axis, k) };
        let mut o = DVec2::ZERO;
        let mut d = DVec2::ZERO;
        o[axis] = at;
        o[1 - axis] = g.bounds.min[1 - axis] + along / 20.0 * g.bounds.size()[1 - axis];
        d[1 - axis] = speed;
        let ray = Ray::with_max_t(o, d, max_t);
        let got = g.cast_ray(&ray);
        prop_assert_eq!(&got, &cells_by_intervals(&g, &ray), "along {:?} {:?}", o, d);
        if k == n[axis] {
            prop_assert!(got.is_empty(), "a ray along the top or right wall only touches the bounds");
        }
        // Through a corner: from a point inside, aimed at the corner.
        let corner = DVec2::new(wall(&g, 0, cx.min(nx)), wall(&g, 1, cy.min(ny)));
        let from = g.bounds.min + g.bounds.size() * DVec2::new(fx, fy);
        let d = corner - from;
        prop_assume!(d.x != 0.0 && d.y != 0.0);
        for ray in [Ray::with_max_t(from, d, max_t), Ray::with_max_t(corner, -d, max_t)] {
            let got = g.cast_ray(&ray);
            prop_assert_eq!(&got, &cells_by_intervals(&g, &ray), "through {:?}", corner);
        }
    }
}

/// The case: a 1 × 1 grid and rays along each of its four walls.
#[test]
fn a_ray_along_the_top_or_right_wall_visits_nothing() {
    let g = UniformGrid::new(Aabb::new(DVec2::ZERO, DVec2::ONE), 1, 1);
    let walk = |o: [f64; 2], d: [f64; 2]| g.cast_ray(&Ray::new(DVec2::from(o), DVec2::from(d)));
    assert_eq!(walk([0.0, 1.0], [1.0, 0.0]), Vec::<[u32; 2]>::new(), "top wall");
    assert_eq!(walk([1.0, 0.0], [0.0, 1.0]), Vec::<[u32; 2]>::new(), "right wall");
    assert_eq!(walk([0.0, 0.0], [1.0, 0.0]), vec![[0, 0]], "bottom wall");
    assert_eq!(walk([0.0, 0.0], [0.0, 1.0]), vec![[0, 0]], "left wall");
    assert_eq!(
        walk([1.0, 1.0], [-1.0, 0.0]),
        Vec::<[u32; 2]>::new(),
        "top wall, leftwards"
    );
}
