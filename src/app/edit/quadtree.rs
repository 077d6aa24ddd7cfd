//! What a student edits in a quadtree scene: the points and the query, or
//! the image's pixels; and the capacity and depth.

use super::{fresh_name, nearest, reread, Editable, Handle};
use crate::geom::{Aabb, DVec2};
use crate::lesson::{Name, PointIn, QuadtreeScene, QueryIn, P2};
use eframe::egui;

impl Editable for QuadtreeScene {
    fn elements(&self, _world: &Aabb, out: &mut Vec<(Handle, DVec2)>) {
        if let QuadtreeScene::Points(p) = self {
            for (i, q) in p.points.0.iter().enumerate() {
                out.push((Handle::Point(i), q.at.0));
            }
        }
    }

    fn singles(&self, _world: &Aabb) -> Vec<(Handle, DVec2)> {
        match self {
            QuadtreeScene::Points(p) => match p.query {
                QueryIn::Range(r) => vec![(Handle::QueryMin, r.0.min), (Handle::QueryMax, r.0.max)],
                QueryIn::Nearest(q) | QueryIn::Locate(q) => vec![(Handle::QueryPoint, q.0)],
            },
            QuadtreeScene::Image(_) => Vec::new(),
        }
    }

    fn names(&self, h: Handle) -> Vec<&str> {
        match (self, h) {
            (QuadtreeScene::Points(p), Handle::Point(_)) => p.points.0.iter().map(|q| q.name.0.as_str()).collect(),
            _ => Vec::new(),
        }
    }

    fn drag(&mut self, h: Handle, to: DVec2) {
        let QuadtreeScene::Points(p) = self else { return };
        let b = p.bounds.0;
        // Points stay inside the bounds.
        let inside = to.clamp(b.min, b.max - (b.max - b.min) * 1e-9);
        match (h, &mut p.query) {
            (Handle::Point(i), _) => {
                if let Some(q) = p.points.make_mut().get_mut(i) {
                    q.at = P2(inside);
                }
            }
            (Handle::QueryMin, QueryIn::Range(r)) => r.0.min = to.min(r.0.max - DVec2::splat(1e-6)),
            (Handle::QueryMax, QueryIn::Range(r)) => r.0.max = to.max(r.0.min + DVec2::splat(1e-6)),
            (Handle::QueryPoint, QueryIn::Nearest(q) | QueryIn::Locate(q)) => *q = P2(to),
            _ => {}
        }
    }

    fn check_move(&self, h: Handle) -> Option<Result<(), String>> {
        let QuadtreeScene::Points(p) = self else { return None };
        Some(match h {
            Handle::Point(i) => (|| {
                let pt = p.points.0.get(i).ok_or("no such point")?;
                reread(&format!("points[{i}]"), pt)?;
                if p.bounds.0.contains(pt.at.0) {
                    Ok(())
                } else {
                    Err(format!(
                        "the edited scene: field `points[{i}].at`: point \"{}\" lies outside the bounds",
                        pt.name.0
                    ))
                }
            })(),
            Handle::QueryMin | Handle::QueryMax | Handle::QueryPoint => reread("query", &p.query),
            _ => return None,
        })
    }

    fn add_at(&mut self, at: DVec2, _size: f64) -> bool {
        let QuadtreeScene::Points(p) = self else { return false };
        let name = fresh_name("P", |n| p.points.0.iter().any(|x| x.name.0 == n));
        p.points.make_mut().push(PointIn {
            name: Name(name),
            at: P2(at),
        });
        true
    }

    fn delete(&mut self, h: Handle) -> bool {
        match (self, h) {
            (QuadtreeScene::Points(p), Handle::Point(i)) if i < p.points.0.len() => {
                p.points.make_mut().remove(i);
                true
            }
            _ => false,
        }
    }

    fn element_at(&self, at: DVec2, tol: f64) -> Option<Handle> {
        let QuadtreeScene::Points(p) = self else { return None };
        nearest(
            p.points.0.iter().enumerate().map(|(i, q)| (i, q.at.0.distance(at))),
            tol,
        )
        .map(Handle::Point)
    }

    fn toggle_pixel(&mut self, at: DVec2) -> bool {
        let QuadtreeScene::Image(im) = self else { return false };
        let side = im.side as f64;
        if at.x < 0.0 || at.y < 0.0 || at.x >= side || at.y >= side {
            return false;
        }
        let col = at.x as usize;
        let row = (side - at.y) as usize;
        let i = row.min(im.side as usize - 1) * im.side as usize + col;
        im.pixels[i] = !im.pixels[i];
        true
    }

    fn options(&mut self, ui: &mut egui::Ui) -> bool {
        let QuadtreeScene::Points(p) = self else { return false };
        let mut changed = false;
        ui.horizontal(|ui| {
            let l = ui.label("Capacity");
            changed |= ui
                .add(egui::DragValue::new(&mut p.capacity).range(1..=64))
                .labelled_by(l.id)
                .changed();
            let l = ui.label("Max depth");
            changed |= ui
                .add(egui::DragValue::new(&mut p.max_depth).range(0..=16))
                .labelled_by(l.id)
                .changed();
        });
        changed
    }
}
