//! What a student edits in a uniform grid scene: the ray.

use super::{drag_ray, ray_handles, reread, Editable, Handle};
use crate::geom::{Aabb, DVec2};
use crate::lesson::GridScene;

impl Editable for GridScene {
    fn singles(&self, world: &Aabb) -> Vec<(Handle, DVec2)> {
        ray_handles(&self.ray, world)
    }

    fn drag(&mut self, h: Handle, to: DVec2) {
        drag_ray(&mut self.ray, h, to);
    }

    fn check_move(&self, h: Handle) -> Option<Result<(), String>> {
        matches!(h, Handle::RayOrigin | Handle::RayDir).then(|| reread("ray", &self.ray))
    }
}
