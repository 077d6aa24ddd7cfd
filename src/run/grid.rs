//! A uniform grid lesson's run: a ray walking the grid cell by cell.

use super::{Outcome, Runs, TraceFields, TraceWriter};
use crate::geom::Ray;
use crate::grid::{GridStep, UniformGrid};
use crate::lesson::GridScene;
use crate::trace::{Overflow, Recorder};
use std::io;

/// The traced walk of a ray through a uniform grid.
#[derive(Clone, Debug)]
pub struct GridRun {
    pub grid: UniformGrid,
    pub ray: Ray,
    pub steps: Vec<GridStep>,
    pub cells: Vec<[u32; 2]>,
}

fn run(g: &GridScene, limit: usize) -> Result<GridRun, Overflow> {
    let grid = UniformGrid::new(g.bounds.0, g.cells.0, g.cells.1);
    let ray = g.ray.ray();
    let mut rec = Recorder::limited(limit, 0);
    let mut cells = Vec::new();
    grid.cast_ray_into(&ray, &mut cells, &mut rec);
    Ok(GridRun {
        grid,
        ray,
        steps: rec.finish()?,
        cells,
    })
}

impl Runs for GridScene {
    fn size(&self) -> (&'static str, String) {
        ("cells", format!("{}x{} cells", self.cells.0, self.cells.1))
    }

    fn run(&self, limit: usize) -> Result<Outcome, Overflow> {
        run(self, limit).map(Outcome::new)
    }
}

impl TraceFields for GridRun {
    fn write_fields(&self, w: &mut TraceWriter<'_>) -> io::Result<()> {
        w.lines("cells", &self.cells)?;
        w.lines("steps", self.steps.iter().map(|s| s.to_json()))
    }

    fn step_json(&self, k: usize) -> Option<serde_json::Value> {
        self.steps.get(k).map(|s| s.to_json())
    }
}
