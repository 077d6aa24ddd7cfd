//! What a student edits in an AABB scene: the shapes (or a hierarchy's
//! parts and the levers that turn its groups), the ray, and how boxes are
//! made and split.

use super::shapes::centroid;
use super::{drag_ray, ray_handle_len, ray_handles, reread, Editable, Handle};
use crate::aabb::{Bound, BoxMethod, SplitAxis};
use crate::geom::{Aabb, DAffine2, DVec2};
use crate::lesson::{AabbQuery, AabbScene, NodeBody, NodeIn, Search, Tree, P2};
use eframe::egui;

pub(super) fn is_part(n: &NodeIn) -> bool {
    matches!(n.body, NodeBody::Polygon(_))
}

pub(super) fn is_group(n: &NodeIn) -> bool {
    !is_part(n)
}

/// The nodes of a scene hierarchy of one kind (`is_part` or `is_group`) in
/// preorder, each with the map from its parent's frame to the world.
pub(super) fn nodes_of(root: &NodeIn, kind: fn(&NodeIn) -> bool) -> Vec<(DAffine2, &NodeIn)> {
    fn walk<'a>(n: &'a NodeIn, up: DAffine2, kind: fn(&NodeIn) -> bool, out: &mut Vec<(DAffine2, &'a NodeIn)>) {
        if kind(n) {
            out.push((up, n));
        }
        if let NodeBody::Children(kids) = &n.body {
            let m = up * n.transform.affine();
            kids.iter().for_each(|k| walk(k, m, kind, out));
        }
    }
    let mut out = Vec::new();
    walk(root, DAffine2::IDENTITY, kind, &mut out);
    out
}

/// The `k`-th node of one kind of a scene hierarchy, in preorder, with the
/// map from its parent's frame to the world.
fn nth_mut<'a>(
    n: &'a mut NodeIn,
    up: DAffine2,
    kind: fn(&NodeIn) -> bool,
    k: &mut usize,
) -> Option<(DAffine2, &'a mut NodeIn)> {
    if kind(n) {
        if *k == 0 {
            return Some((up, n));
        }
        *k -= 1;
    }
    let m = up * n.transform.affine();
    match &mut n.body {
        NodeBody::Children(kids) => kids.iter_mut().find_map(|c| nth_mut(c, m, kind, k)),
        NodeBody::Polygon(_) => None,
    }
}

/// Where a hierarchy polygon's centre is in the world.
fn part_center(up: &DAffine2, n: &NodeIn) -> DVec2 {
    let NodeBody::Polygon(p) = &n.body else {
        return up.transform_point2(n.transform.translate.0);
    };
    (*up * n.transform.affine()).transform_point2(centroid(&p.points()))
}

/// A group's lever: its origin (the joint it turns about) and the tip of its
/// own y axis, `len` away in the world. Dragging the tip turns the group.
fn lever(up: &DAffine2, n: &NodeIn, len: f64) -> (DVec2, DVec2) {
    let m = *up * n.transform.affine();
    let pivot = m.translation;
    (pivot, pivot + (m.matrix2 * DVec2::Y).normalize_or_zero() * len)
}

/// The world length of a group's lever, for a scene of this size.
fn lever_len(world: &Aabb) -> f64 {
    ray_handle_len(world) * 0.6
}

impl Editable for AabbScene {
    fn elements(&self, world: &Aabb, out: &mut Vec<(Handle, DVec2)>) {
        match &self.tree {
            Tree::Shapes { shapes, .. } => shapes.elements(world, out),
            Tree::Hierarchy(root) => {
                for (i, (up, n)) in nodes_of(root, is_part).into_iter().enumerate() {
                    out.push((Handle::Part(i), part_center(&up, n)));
                }
                for (i, (up, n)) in nodes_of(root, is_group).into_iter().enumerate() {
                    out.push((Handle::Turn(i), lever(&up, n, lever_len(world)).1));
                }
            }
        }
    }

    fn singles(&self, world: &Aabb) -> Vec<(Handle, DVec2)> {
        match &self.query {
            AabbQuery::Ray(r) => ray_handles(r, world),
            // The camera's eye, and the tip of where it looks.
            AabbQuery::Camera(c) => {
                let d = c.look.0.normalize_or_zero() * ray_handle_len(world);
                vec![(Handle::Eye, c.eye.0), (Handle::RayDir, c.eye.0 + d)]
            }
            AabbQuery::Collide(_) => Vec::new(),
        }
    }

    fn names(&self, h: Handle) -> Vec<&str> {
        match (&self.tree, h) {
            (Tree::Shapes { shapes, .. }, Handle::Shape(_)) => shapes.names(h),
            (Tree::Hierarchy(root), Handle::Part(_)) => nodes_of(root, is_part)
                .into_iter()
                .map(|(_, n)| n.name.0.as_str())
                .collect(),
            (Tree::Hierarchy(root), Handle::Turn(_)) => nodes_of(root, is_group)
                .into_iter()
                .map(|(_, n)| n.name.0.as_str())
                .collect(),
            _ => Vec::new(),
        }
    }

    fn drag(&mut self, h: Handle, to: DVec2) {
        match (h, &mut self.tree) {
            (Handle::Shape(_), Tree::Shapes { shapes, .. }) => shapes.drag(h, to),
            (Handle::Part(i), Tree::Hierarchy(root)) => {
                if let Some((up, n)) = nth_mut(root, DAffine2::IDENTITY, is_part, &mut { i }) {
                    // The move, in the parent's frame, where the part's
                    // translation lives.
                    let d = up.matrix2.inverse() * (to - part_center(&up, n));
                    if d.is_finite() {
                        n.transform.translate = P2(n.transform.translate.0 + d);
                    }
                }
            }
            (Handle::Turn(i), Tree::Hierarchy(root)) => {
                if let Some((up, n)) = nth_mut(root, DAffine2::IDENTITY, is_group, &mut { i }) {
                    // The angle, in the parent's frame, at which the group's
                    // own y axis points at the pointer.
                    let (pivot, _) = lever(&up, n, 0.0);
                    let v = up.matrix2.inverse() * (to - pivot);
                    let y_at = if n.transform.scale.0.y < 0.0 { -90.0 } else { 90.0 };
                    if v.is_finite() && v != DVec2::ZERO {
                        let deg = v.y.atan2(v.x).to_degrees() - y_at;
                        n.transform.rotate_deg = (deg + 540.0) % 360.0 - 180.0;
                    }
                }
            }
            _ => match &mut self.query {
                AabbQuery::Ray(r) => drag_ray(r, h, to),
                AabbQuery::Camera(c) => match h {
                    Handle::Eye => c.eye = P2(to),
                    Handle::RayDir if (to - c.eye.0).length() > 1e-9 => c.look = P2(to - c.eye.0),
                    _ => {}
                },
                AabbQuery::Collide(_) => {}
            },
        }
    }

    fn check_move(&self, h: Handle) -> Option<Result<(), String>> {
        match (h, &self.tree) {
            (Handle::RayOrigin | Handle::RayDir | Handle::Eye, _) => match &self.query {
                AabbQuery::Ray(r) => Some(reread("ray", r)),
                AabbQuery::Camera(c) => Some(reread("camera", c)),
                AabbQuery::Collide(_) => None,
            },
            (Handle::Shape(_), Tree::Shapes { shapes, .. }) => shapes.check_move(h),
            // A hierarchy's parts move together: the whole lesson is checked.
            _ => None,
        }
    }

    fn add_at(&mut self, at: DVec2, size: f64) -> bool {
        match &mut self.tree {
            Tree::Shapes { shapes, .. } => shapes.add_at(at, size),
            Tree::Hierarchy(_) => false,
        }
    }

    fn delete(&mut self, h: Handle) -> bool {
        match &mut self.tree {
            Tree::Shapes { shapes, .. } => shapes.delete(h),
            Tree::Hierarchy(_) => false,
        }
    }

    fn element_at(&self, at: DVec2, tol: f64) -> Option<Handle> {
        match &self.tree {
            Tree::Shapes { shapes, .. } => shapes.element_at(at, tol),
            Tree::Hierarchy(_) => None,
        }
    }

    fn pivot(&self, h: Handle) -> Option<DVec2> {
        let (Tree::Hierarchy(root), Handle::Turn(i)) = (&self.tree, h) else {
            return None;
        };
        let (up, n) = *nodes_of(root, is_group).get(i)?;
        Some(lever(&up, n, 0.0).0)
    }

    fn options(&mut self, ui: &mut egui::Ui) -> bool {
        let mut changed = false;
        ui.horizontal(|ui| {
            ui.label("Boxes");
            changed |= ui
                .selectable_value(&mut self.boxes, BoxMethod::Refit, "method 1")
                .changed();
            changed |= ui
                .selectable_value(&mut self.boxes, BoxMethod::TransformBox, "method 2")
                .changed();
        });
        if let Tree::Shapes { build, .. } = &mut self.tree {
            ui.horizontal(|ui| {
                ui.label("Split");
                changed |= ui
                    .selectable_value(&mut build.split, SplitAxis::Alternate, "alternate")
                    .changed();
                changed |= ui
                    .selectable_value(&mut build.split, SplitAxis::LongestAxis, "longest axis")
                    .changed();
            });
            ui.horizontal(|ui| {
                ui.label("Median by");
                changed |= ui
                    .selectable_value(&mut build.select, crate::aabb::Select::Quickselect, "QuickSelect")
                    .changed();
                changed |= ui
                    .selectable_value(&mut build.select, crate::aabb::Select::Sort, "sort")
                    .changed();
            });
        }
        // The search and the bound are a ray's (and a camera's), the slabs
        // one ray's.
        if let AabbQuery::Collide(_) = self.query {
            return changed;
        }
        ui.horizontal(|ui| {
            ui.label("Search");
            for (s, name) in [
                (Search::Tree, "RayHitSubTree"),
                (Search::TreeNearFirst, "near child first"),
                (Search::BruteForce, "every object"),
            ] {
                changed |= ui.selectable_value(&mut self.search, s, name).changed();
            }
        });
        if self.search == Search::BruteForce {
            ui.horizontal(|ui| {
                ui.label("Bound");
                for b in [Bound::None, Bound::Circle, Bound::Box] {
                    changed |= ui.selectable_value(&mut self.bound, b, b.name()).changed();
                }
            });
        } else if self.bound != Bound::None {
            // A bound belongs to the loop: a lesson saved with one and a
            // tree search would not load.
            self.bound = Bound::None;
            changed = true;
        }
        if let AabbQuery::Camera(cam) = &mut self.query {
            changed |= ui
                .add(
                    egui::Slider::new(&mut cam.fov_deg, 1.0..=179.0)
                        .suffix("°")
                        .text("field of view"),
                )
                .changed();
            changed |= ui
                .add(egui::Slider::new(&mut cam.pixels, 1..=256).text("pixels"))
                .changed();
            return changed;
        }
        changed |= ui.checkbox(&mut self.slabs, "Box tests axis by axis (slabs)").changed();
        changed
    }
}
