//! What a student edits in a uniform grid scene: the ray, and the shapes
//! the grid holds.

use super::{drag_ray, ray_handles, reread, Editable, Handle};
use crate::geom::{Aabb, DVec2};
use crate::lesson::{GridScene, NamedList};

impl Editable for GridScene {
    fn elements(&self, world: &Aabb, out: &mut Vec<(Handle, DVec2)>) {
        if let Some(s) = &self.shapes {
            s.elements(world, out);
        }
    }

    fn singles(&self, world: &Aabb) -> Vec<(Handle, DVec2)> {
        ray_handles(&self.ray, world)
    }

    fn names(&self, h: Handle) -> Vec<&str> {
        self.shapes.as_ref().map_or_else(Vec::new, |s| s.names(h))
    }

    fn drag(&mut self, h: Handle, to: DVec2) {
        match (h, &mut self.shapes) {
            (Handle::Shape(_), Some(s)) => s.drag(h, to),
            _ => drag_ray(&mut self.ray, h, to),
        }
    }

    /// A shape is checked against the bounds too: the whole lesson is read.
    fn check_move(&self, h: Handle) -> Option<Result<(), String>> {
        matches!(h, Handle::RayOrigin | Handle::RayDir).then(|| reread("ray", &self.ray))
    }

    /// A click places a small square where the grid holds shapes (or will:
    /// a grid with none starts holding them).
    fn add_at(&mut self, at: DVec2, size: f64) -> bool {
        self.shapes
            .get_or_insert_with(|| NamedList::new(Vec::new()))
            .add_at(at, size)
    }

    fn delete(&mut self, h: Handle) -> bool {
        let Some(s) = &mut self.shapes else { return false };
        let done = s.delete(h);
        // The last shape gone, the grid is a plain walk again.
        if s.0.is_empty() {
            self.shapes = None;
        }
        done
    }

    fn element_at(&self, at: DVec2, tol: f64) -> Option<Handle> {
        self.shapes.as_ref()?.element_at(at, tol)
    }
}
