//! A uniform grid lesson's run: a ray walking the grid cell by cell, and,
//! where the grid holds objects, testing those listed in each cell.

use super::{pt, Budget, Outcome, Runs, TooBig, TraceFields, TraceWriter};
use crate::aabb::{AabbTree, BoxMethod, SplitAxis};
use crate::geom::Ray;
use crate::grid::{GridObjects, GridStep, UniformGrid};
use crate::lesson::GridScene;
use crate::trace::{Overflow, Recorder};
use serde_json::json;
use std::io;

/// The traced walk of a ray through a uniform grid.
#[derive(Clone, Debug)]
pub struct GridRun {
    pub grid: UniformGrid,
    pub ray: Ray,
    pub steps: Vec<GridStep>,
    pub cells: Vec<[u32; 2]>,
    /// What the grid holds, and what the walk found among it.
    pub objects: Option<Objects>,
}

/// A grid's objects, the ray's closest hit among them, and the same scene's
/// counts by the AABB tree and by the loop over every object.
#[derive(Clone, Debug)]
pub struct Objects {
    pub held: GridObjects,
    pub names: Vec<String>,
    /// The object and t.
    pub hit: Option<(u32, f64)>,
    pub shape_tests: u32,
    /// The AABB tree of the same shapes (median split, method 1), and its
    /// box and shape tests for the same ray.
    pub tree_tests: (u32, u32),
}

/// The most memory listing a grid's objects may take, whatever the step
/// budget: a student's laptop, or the browser's tab, has room for it.
pub const MAX_REGISTRATION_BYTES: u64 = 1 << 30;

/// About the bytes the listing of `entries` takes at its peak: an entry
/// (cell, object) of 8 bytes while they are sorted, 4 in its cell's list
/// after, and each listing cell's own list (32 bytes) and key.
pub fn registration_bytes(grid: &UniformGrid, entries: u64) -> u64 {
    let cells = entries.min(grid.nx as u64 * grid.ny as u64);
    entries * 12 + cells * 36
}

fn run(g: &GridScene, limit: usize) -> Result<GridRun, Overflow> {
    let grid = UniformGrid::new(g.bounds.0, g.cells.0, g.cells.1);
    let ray = g.ray.ray();
    let mut rec = Recorder::limited(limit, 0);
    let mut cells = Vec::new();
    let objects = match &g.shapes {
        None => {
            grid.cast_ray_into(&ray, &mut cells, &mut rec);
            None
        }
        Some(shapes) => {
            let held = grid.register(g.world_polygons());
            let (hit, shape_tests) = grid.cast_ray_objects(&ray, &held, &mut cells, &mut rec);
            let descs = super::aabb::shape_descs(shapes);
            let tree = AabbTree::build_median(&descs, SplitAxis::Alternate, BoxMethod::Refit);
            let (_, st) = tree.cast_ray(&ray);
            Some(Objects {
                held,
                names: shapes.0.iter().map(|s| s.name.0.clone()).collect(),
                hit,
                shape_tests,
                tree_tests: (st.box_tests, st.shape_tests),
            })
        }
    };
    Ok(GridRun {
        grid,
        ray,
        steps: rec.finish()?,
        cells,
        objects,
    })
}

impl Runs for GridScene {
    fn size(&self) -> (&'static str, String) {
        ("cells", format!("{}x{} cells", self.cells.0, self.cells.1))
    }

    /// Listing the objects in their cells takes an entry per cell each
    /// object's box covers: known before the work.
    fn check_size(&self, budget: Budget) -> Result<(), TooBig> {
        if self.shapes.is_none() {
            return Ok(());
        }
        let grid = UniformGrid::new(self.bounds.0, self.cells.0, self.cells.1);
        let boxes: Vec<_> = self
            .world_polygons()
            .iter()
            .map(|p| crate::geom::Aabb::from_points(p.iter().copied()))
            .collect();
        let n = grid.registrations(&boxes);
        let bytes = registration_bytes(&grid, n);
        if bytes > MAX_REGISTRATION_BYTES {
            return Err(TooBig {
                field: "shapes",
                message: format!(
                    "the shapes' boxes cover {n} cells in all, about {} MB, over the {} MB a grid may use; use fewer or smaller shapes, or fewer cells",
                    bytes >> 20,
                    MAX_REGISTRATION_BYTES >> 20
                ),
            });
        }
        if n > budget.max_steps as u64 {
            return Err(TooBig {
                field: "shapes",
                message: format!(
                    "the shapes' boxes cover {n} cells in all, over the limit of {} entries; use fewer or smaller shapes, fewer cells, or raise the limit with --max-steps",
                    budget.max_steps
                ),
            });
        }
        Ok(())
    }

    fn run(&self, limit: usize) -> Result<Outcome, Overflow> {
        run(self, limit).map(Outcome::new)
    }
}

impl GridRun {
    /// The objects' names (none for an empty grid).
    pub fn names(&self) -> &[String] {
        self.objects.as_ref().map_or(&[], |o| &o.names)
    }
}

impl TraceFields for GridRun {
    fn write_fields(&self, w: &mut TraceWriter<'_>) -> io::Result<()> {
        if let Some(o) = &self.objects {
            let hit = o
                .hit
                .map(|(s, t)| json!({"name": o.names[s as usize], "t": t, "point": pt(self.ray.at(t))}));
            w.field("hit", &hit)?;
            w.field("shape_tests", &o.shape_tests)?;
            w.field("tree_box_tests", &o.tree_tests.0)?;
            w.field("tree_shape_tests", &o.tree_tests.1)?;
            w.field("brute_force_shape_tests", &o.names.len())?;
            w.field("registered", &Registered(o))?;
        }
        w.lines("cells", &self.cells)?;
        let names = self.names();
        w.lines("steps", self.steps.iter().map(|s| s.to_json(names)))
    }

    fn step_json(&self, k: usize) -> Option<serde_json::Value> {
        self.steps.get(k).map(|s| s.to_json(self.names()))
    }
}

/// Each cell's list of object names, as a JSON object (`"i,j": [names]`),
/// serialized as it is written: a grid may list millions of entries, and a
/// JSON value of each would take a hundred bytes or more apiece.
struct Registered<'a>(&'a Objects);

impl serde::Serialize for Registered<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let o = self.0;
        s.collect_map(o.held.cells.iter().map(|(code, list)| {
            let names = Names(list, &o.names);
            (format!("{},{}", code % 65536, code / 65536), names)
        }))
    }
}

/// A cell's objects by name.
struct Names<'a>(&'a [u32], &'a [String]);

impl serde::Serialize for Names<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.0.iter().map(|&k| &self.1[k as usize]))
    }
}
