//! A flat list of shapes, as an AABB lesson and a grid lesson hold them:
//! each dragged by its centre, added as a small square, deleted, picked.

use super::{fresh_name, nearest, reread, Editable, Handle};
use crate::geom::{polygon_contains, Aabb, DVec2, Segment};
use crate::lesson::{NamedList, ShapeIn, P2};

pub(super) fn centroid(p: &[DVec2]) -> DVec2 {
    p.iter().fold(DVec2::ZERO, |a, &b| a + b) / p.len().max(1) as f64
}

pub(super) fn shape_center(s: &ShapeIn) -> DVec2 {
    s.transform.affine().transform_point2(centroid(&s.polygon.points()))
}

impl Editable for NamedList<ShapeIn> {
    fn elements(&self, _world: &Aabb, out: &mut Vec<(Handle, DVec2)>) {
        for (i, s) in self.0.iter().enumerate() {
            out.push((Handle::Shape(i), shape_center(s)));
        }
    }

    fn names(&self, h: Handle) -> Vec<&str> {
        match h {
            Handle::Shape(_) => self.0.iter().map(|s| s.name.0.as_str()).collect(),
            _ => Vec::new(),
        }
    }

    fn drag(&mut self, h: Handle, to: DVec2) {
        if let Handle::Shape(i) = h {
            if let Some(s) = self.make_mut().get_mut(i) {
                let d = to - shape_center(s);
                s.transform.translate = P2(s.transform.translate.0 + d);
            }
        }
    }

    fn check_move(&self, h: Handle) -> Option<Result<(), String>> {
        let Handle::Shape(i) = h else { return None };
        Some(match self.0.get(i) {
            Some(s) => reread(&format!("shapes[{i}]"), s),
            None => Err("no such shape".into()),
        })
    }

    fn add_at(&mut self, at: DVec2, size: f64) -> bool {
        let name = fresh_name("N", |n| self.0.iter().any(|x| x.name.0 == n));
        let h = (size * 0.03).max(1e-3);
        let sq = [(-h, -h), (h, -h), (h, h), (-h, h)].map(|(x, y)| P2(DVec2::new(x, y)));
        let mut s: ShapeIn = serde_json::from_value(serde_json::json!({
            "name": name,
            "polygon": sq.iter().map(|p| [p.0.x, p.0.y]).collect::<Vec<_>>(),
        }))
        .expect("a square is a valid shape");
        s.transform.translate = P2(at);
        self.make_mut().push(s);
        true
    }

    fn delete(&mut self, h: Handle) -> bool {
        match h {
            Handle::Shape(i) if i < self.0.len() => {
                self.make_mut().remove(i);
                true
            }
            _ => false,
        }
    }

    fn element_at(&self, at: DVec2, tol: f64) -> Option<Handle> {
        nearest(
            self.0.iter().enumerate().map(|(i, s)| {
                let poly = s.world_points();
                let edge = (0..poly.len())
                    .map(|k| Segment::new(poly[k], poly[(k + 1) % poly.len()]).distance(at))
                    .fold(f64::INFINITY, f64::min);
                (i, if polygon_contains(&poly, at) { 0.0 } else { edge })
            }),
            tol,
        )
        .map(Handle::Shape)
    }
}
