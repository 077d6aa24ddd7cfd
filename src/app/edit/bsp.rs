//! What a student edits in a BSP scene: the segments' ends, the eye, and
//! the splitter and order.

use super::{fresh_name, nearest, reread, Editable, Handle};
use crate::bsp::Order;
use crate::geom::{Aabb, DVec2, Segment};
use crate::lesson::{self, BspScene, Name, RuleName, SegmentIn, P2};
use eframe::egui;

impl Editable for BspScene {
    fn elements(&self, _world: &Aabb, out: &mut Vec<(Handle, DVec2)>) {
        for (i, s) in self.segments.0.iter().enumerate() {
            out.push((Handle::SegA(i), s.a.0));
            out.push((Handle::SegB(i), s.b.0));
        }
    }

    fn singles(&self, _world: &Aabb) -> Vec<(Handle, DVec2)> {
        vec![(Handle::Eye, self.eye.0)]
    }

    fn names(&self, h: Handle) -> Vec<&str> {
        match h {
            Handle::SegA(_) | Handle::SegB(_) => self.segments.0.iter().map(|s| s.name.0.as_str()).collect(),
            _ => Vec::new(),
        }
    }

    fn drag(&mut self, h: Handle, to: DVec2) {
        match h {
            Handle::SegA(i) | Handle::SegB(i) => {
                if let Some(s) = self.segments.make_mut().get_mut(i) {
                    *if h == Handle::SegA(i) { &mut s.a } else { &mut s.b } = P2(to);
                }
            }
            Handle::Eye => self.eye = P2(to),
            _ => {}
        }
    }

    fn check_move(&self, h: Handle) -> Option<Result<(), String>> {
        Some(match h {
            Handle::SegA(i) | Handle::SegB(i) => (|| {
                reread(
                    &format!("segments[{i}]"),
                    self.segments.0.get(i).ok_or("no such segment")?,
                )?;
                match lesson::cut_name_clash(self) {
                    Some((k, message)) => Err(format!("the edited scene: field `segments[{k}].name`: {message}")),
                    None => Ok(()),
                }
            })(),
            Handle::Eye => reread("eye", &self.eye),
            _ => return None,
        })
    }

    fn add_segment(&mut self, a: DVec2, b: DVec2) -> bool {
        let name = fresh_name("S", |n| self.segments.0.iter().any(|x| x.name.0 == n));
        self.segments.make_mut().push(SegmentIn {
            name: Name(name),
            a: P2(a),
            b: P2(b),
        });
        true
    }

    fn delete(&mut self, h: Handle) -> bool {
        match h {
            Handle::SegA(i) | Handle::SegB(i) if i < self.segments.0.len() => {
                self.segments.make_mut().remove(i);
                true
            }
            _ => false,
        }
    }

    fn element_at(&self, at: DVec2, tol: f64) -> Option<Handle> {
        nearest(
            self.segments
                .0
                .iter()
                .enumerate()
                .map(|(i, s)| (i, Segment::new(s.a.0, s.b.0).distance(at))),
            tol,
        )
        .map(Handle::SegA)
    }

    fn options(&mut self, ui: &mut egui::Ui) -> bool {
        let mut changed = false;
        ui.horizontal(|ui| {
            ui.label("Splitter");
            for (r, name) in [
                (RuleName::First, "first"),
                (RuleName::Random, "random"),
                (RuleName::LeastSplits, "least splits"),
            ] {
                changed |= ui.selectable_value(&mut self.splitter.rule, r, name).changed();
            }
        });
        if self.splitter.rule == RuleName::Random {
            ui.horizontal(|ui| {
                let l = ui.label("Seed");
                changed |= ui
                    .add(egui::DragValue::new(&mut self.splitter.seed))
                    .labelled_by(l.id)
                    .changed();
            });
        }
        ui.horizontal(|ui| {
            ui.label("Order");
            changed |= ui
                .selectable_value(&mut self.order, Order::BackToFront, "back to front")
                .changed();
            changed |= ui
                .selectable_value(&mut self.order, Order::FrontToBack, "front to back")
                .changed();
        });
        changed
    }
}
