//! Editing a lesson's scene: what can be dragged, added and deleted. Every
//! edit goes through [`checked`], which writes the lesson out and reads it
//! back with the same validation as a file, so an edit can never make a
//! lesson the command line would refuse.
//!
//! Each kind of scene says what it offers through [`Editable`], in its own
//! file; the functions here reach it through [`crate::with_scene!`].

mod aabb;
mod bsp;
mod grid;
mod quadtree;
mod shapes;

use crate::geom::{Aabb, DVec2};
use crate::lesson::{self, Lesson, P2};
use crate::with_scene;
use eframe::egui;

/// Something in the scene that can be dragged.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Handle {
    /// An end of segment `i`.
    SegA(usize),
    SegB(usize),
    Eye,
    RayOrigin,
    /// The tip of the ray's direction arrow.
    RayDir,
    Point(usize),
    QueryMin,
    QueryMax,
    QueryPoint,
    /// Shape `i` of a flat AABB scene, by its centre.
    Shape(usize),
    /// The `i`-th polygon of a scene hierarchy (in preorder), by its centre.
    Part(usize),
    /// The tip of the `i`-th group's lever (in preorder): turns the group.
    Turn(usize),
}

/// What a click on empty space does.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Tool {
    /// Drag handles; click a pixel to flip it.
    #[default]
    Move,
    /// Press and drag to draw a segment, or click to place a point or shape.
    Add,
    /// Click an element to delete it.
    Delete,
}

/// What one kind of scene lets a student do in the sandbox. Everything has
/// a default of "nothing", so a kind names only what it offers.
pub trait Editable {
    /// The handles of the scene's elements (segment ends, points, shapes,
    /// parts, levers), in world coordinates.
    fn elements(&self, _world: &Aabb, _out: &mut Vec<(Handle, DVec2)>) {}
    /// The handles there is one of: the eye, the ray's two, the query's.
    fn singles(&self, _world: &Aabb) -> Vec<(Handle, DVec2)> {
        Vec::new()
    }
    /// The names of the elements that handles like `h` count through.
    fn names(&self, _h: Handle) -> Vec<&str> {
        Vec::new()
    }
    /// Moves handle `h` to `to`. The caller checks the result.
    fn drag(&mut self, _h: Handle, _to: DVec2) {}
    /// Checks what a drag of `h` moved, as reading the file would: the one
    /// element, and the rules that tie it to the rest. `None`: the whole
    /// lesson must be checked.
    fn check_move(&self, _h: Handle) -> Option<Result<(), String>> {
        None
    }
    /// Adds a segment from `a` to `b`.
    fn add_segment(&mut self, _a: DVec2, _b: DVec2) -> bool {
        false
    }
    /// Adds what a click adds (a point, a small square shape). `size` is the
    /// scene's size.
    fn add_at(&mut self, _at: DVec2, _size: f64) -> bool {
        false
    }
    /// Deletes the element handle `h` belongs to.
    fn delete(&mut self, _h: Handle) -> bool {
        false
    }
    /// The element under a world point, within `tol`.
    fn element_at(&self, _at: DVec2, _tol: f64) -> Option<Handle> {
        None
    }
    /// Flips the pixel at a world point.
    fn toggle_pixel(&mut self, _at: DVec2) -> bool {
        false
    }
    /// Where the joint of a lever handle is, for drawing the lever.
    fn pivot(&self, _h: Handle) -> Option<DVec2> {
        None
    }
    /// The scene's own options in the side panel (the splitter, the box
    /// method, ...). True if one changed.
    fn options(&mut self, _ui: &mut egui::Ui) -> bool {
        false
    }
}

/// Where the joint of a lever handle is, for drawing the lever.
pub fn pivot(l: &Lesson, h: Handle) -> Option<DVec2> {
    with_scene!(&l.scene, s => s.pivot(h))
}

/// The length at which the ray's direction handle is drawn, for a scene of
/// this size.
pub fn ray_handle_len(world: &Aabb) -> f64 {
    (world.size().max_element() * 0.15).max(1e-6)
}

/// A ray's two handles: its origin, and the tip of its direction.
fn ray_handles(r: &lesson::RayIn, world: &Aabb) -> Vec<(Handle, DVec2)> {
    let d = r.dir.0.normalize_or_zero() * ray_handle_len(world);
    vec![(Handle::RayOrigin, r.origin.0), (Handle::RayDir, r.origin.0 + d)]
}

/// Moves a ray's handle.
fn drag_ray(r: &mut lesson::RayIn, h: Handle, to: DVec2) {
    match h {
        Handle::RayOrigin => r.origin = P2(to),
        Handle::RayDir => {
            let d = to - r.origin.0;
            if d.length() > 1e-9 {
                // Keep the length of the direction, so that max_t keeps its meaning.
                let len = r.dir.0.length();
                r.dir = P2(d.normalize() * len);
            }
        }
        _ => {}
    }
}

/// The index of the nearest of `(index, distance)` within `tol`; the last
/// (topmost, drawn last) wins a tie.
fn nearest(it: impl Iterator<Item = (usize, f64)>, tol: f64) -> Option<usize> {
    it.filter(|&(_, d)| d <= tol)
        .min_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)))
        .map(|(i, _)| i)
}

/// A handle named by its element rather than by its place in a list, so
/// that a drag in progress still means the same element after an edit,
/// and means none once that element is gone.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum HandleKey {
    SegA(String),
    SegB(String),
    Point(String),
    Shape(String),
    Part(String),
    Turn(String),
    /// The eye, the ray and the query: there is one of each.
    Single(Handle),
}

impl HandleKey {
    /// The element in words, for a notice: `segment B`, `point Oslo`.
    pub fn describe(&self) -> String {
        match self {
            HandleKey::SegA(n) | HandleKey::SegB(n) => format!("segment {n}"),
            HandleKey::Point(n) => format!("point {n}"),
            HandleKey::Shape(n) | HandleKey::Part(n) => format!("shape {n}"),
            HandleKey::Turn(n) => format!("group {n}"),
            HandleKey::Single(Handle::Eye) => "the eye".into(),
            HandleKey::Single(Handle::RayOrigin | Handle::RayDir) => "the ray".into(),
            HandleKey::Single(_) => "the query".into(),
        }
    }
}

/// The names of a lesson's elements that indexed handles count through.
fn names_for(l: &Lesson, h: Handle) -> Vec<&str> {
    with_scene!(&l.scene, s => s.names(h))
}

/// The handles there is one of.
fn singles(l: &Lesson, world: &Aabb) -> Vec<(Handle, DVec2)> {
    with_scene!(&l.scene, s => s.singles(world))
}

/// The name of the handle `h` of `l`, if `l` has it.
pub fn key_of(l: &Lesson, h: Handle) -> Option<HandleKey> {
    let name = |i: usize| names_for(l, h).get(i).map(|s| s.to_string());
    Some(match h {
        Handle::SegA(i) => HandleKey::SegA(name(i)?),
        Handle::SegB(i) => HandleKey::SegB(name(i)?),
        Handle::Point(i) => HandleKey::Point(name(i)?),
        Handle::Shape(i) => HandleKey::Shape(name(i)?),
        Handle::Part(i) => HandleKey::Part(name(i)?),
        Handle::Turn(i) => HandleKey::Turn(name(i)?),
        single => HandleKey::Single(single),
    })
}

/// The handle of `l` that `key` names, if `l` still has that element.
pub fn resolve(l: &Lesson, key: &HandleKey) -> Option<Handle> {
    let find = |proto: Handle, want: &str| names_for(l, proto).iter().position(|n| *n == want);
    let h = match key {
        HandleKey::SegA(n) => Handle::SegA(find(Handle::SegA(0), n)?),
        HandleKey::SegB(n) => Handle::SegB(find(Handle::SegB(0), n)?),
        HandleKey::Point(n) => Handle::Point(find(Handle::Point(0), n)?),
        HandleKey::Shape(n) => Handle::Shape(find(Handle::Shape(0), n)?),
        HandleKey::Part(n) => Handle::Part(find(Handle::Part(0), n)?),
        HandleKey::Turn(n) => Handle::Turn(find(Handle::Turn(0), n)?),
        // The eye, ray and query handles exist only in scenes that have them.
        HandleKey::Single(h) => {
            let there = singles(l, &Aabb::new(DVec2::ZERO, DVec2::ONE))
                .iter()
                .any(|(x, _)| x == h);
            return there.then_some(*h);
        }
    };
    Some(h)
}

/// Up to this many handles, every one is drawn; beyond, only those that
/// matter now.
pub const MANY_HANDLES: usize = 200;

/// The handles to draw: all of them in a small scene, so students see what
/// they can drag. In a big one a circle at every end is a grey blob, so
/// only the one under the pointer and the one being dragged, with the eye,
/// the ray and the query, which are always there.
pub fn handles_to_draw(
    hs: &[(Handle, DVec2)],
    hovered: Option<Handle>,
    dragged: Option<Handle>,
) -> impl Iterator<Item = (Handle, DVec2)> + '_ {
    let all = hs.len() <= MANY_HANDLES;
    hs.iter().copied().filter(move |&(h, _)| {
        let single = matches!(
            h,
            Handle::Eye | Handle::RayOrigin | Handle::RayDir | Handle::QueryMin | Handle::QueryMax | Handle::QueryPoint
        );
        all || single || Some(h) == hovered || Some(h) == dragged
    })
}

/// Every handle and where it is, in world coordinates.
pub fn handles(l: &Lesson, world: &Aabb) -> Vec<(Handle, DVec2)> {
    let mut v = Vec::new();
    with_scene!(&l.scene, s => s.elements(world, &mut v));
    v.extend(singles(l, world));
    v
}

/// Moves a handle to `to`. The caller checks the result with [`checked`].
pub fn drag(l: &mut Lesson, h: Handle, to: DVec2) {
    with_scene!(&mut l.scene, s => s.drag(h, to))
}

fn fresh_name(prefix: &str, taken: impl Fn(&str) -> bool) -> String {
    (1..)
        .map(|k| format!("{prefix}{k}"))
        .find(|n| !taken(n))
        .expect("some name is free")
}

/// Adds a segment from `a` to `b` (BSP scenes).
pub fn add_segment(l: &mut Lesson, a: DVec2, b: DVec2) -> bool {
    with_scene!(&mut l.scene, s => s.add_segment(a, b))
}

/// Adds what a click adds in this kind of scene: a point (quadtrees) or a
/// small square shape (flat AABB scenes). `size` is the scene's size.
pub fn add_at(l: &mut Lesson, at: DVec2, size: f64) -> bool {
    with_scene!(&mut l.scene, s => s.add_at(at, size))
}

/// Deletes the element a handle belongs to. The eye, the ray and the query
/// cannot be deleted.
pub fn delete(l: &mut Lesson, h: Handle) -> bool {
    with_scene!(&mut l.scene, s => s.delete(h))
}

/// The element under a world point, for Delete: a segment within `tol` of
/// its body, a shape whose polygon holds the point (or within `tol` of
/// it), a point within `tol`. The topmost (last drawn) wins a tie.
pub fn element_at(l: &Lesson, at: DVec2, tol: f64) -> Option<Handle> {
    with_scene!(&l.scene, s => s.element_at(at, tol))
}

/// Flips the pixel at a world point of an image lesson.
pub fn toggle_pixel(l: &mut Lesson, at: DVec2) -> bool {
    with_scene!(&mut l.scene, s => s.toggle_pixel(at))
}

/// The scene's own options in the side panel. True if one changed.
pub fn options(l: &mut Lesson, ui: &mut egui::Ui) -> bool {
    with_scene!(&mut l.scene, s => s.options(ui))
}

pub use crate::lesson::to_json;

/// The lesson after an edit, validated as if read from a file.
pub fn checked(l: &Lesson) -> Result<Lesson, String> {
    lesson::parse(&to_json(l), "the edited scene").map_err(|e| e.to_string())
}

/// `v` written out and read back with the same validation as a file.
fn reread<T: serde::Serialize + serde::de::DeserializeOwned>(field: &str, v: &T) -> Result<(), String> {
    let json = serde_json::to_value(v).map_err(|e| e.to_string())?;
    serde_json::from_value::<T>(json)
        .map(|_| ())
        .map_err(|e| format!("the edited scene: field `{field}`: {e}"))
}

/// The lesson after handle `h` was dragged, validated as [`checked`] would,
/// but reading back only what the drag moved: the one element, and the
/// rules that tie it to the rest. A drag at 5,000 segments repaints live.
pub fn checked_move(l: Lesson, h: Handle) -> Result<Lesson, String> {
    match with_scene!(&l.scene, s => s.check_move(h)) {
        Some(ok) => ok.map(|()| l),
        None => checked(&l),
    }
}

#[cfg(test)]
mod tests {
    use super::aabb::{is_group, is_part, nodes_of};
    use super::shapes::{centroid, shape_center};
    use super::*;
    use crate::lesson::{Name, QuadtreeScene, Scene, SegmentIn, Tree};

    fn shipped(name: &str) -> Lesson {
        lesson::parse(crate::lessons::builtin(name).unwrap(), name).unwrap()
    }

    #[test]
    fn every_shipped_lesson_round_trips_through_json() {
        for (name, json) in crate::lessons::BUILTIN {
            let l = lesson::parse(json, name).unwrap();
            assert_eq!(checked(&l).unwrap(), l, "{name}");
        }
    }

    /// Reading back only the moved element accepts and refuses exactly what
    /// reading back the whole lesson does: every handle of every shipped
    /// lesson, dragged to seeded random places, onto other handles (a
    /// segment of zero length, a query of zero width) and out of range.
    #[test]
    fn checking_a_move_agrees_with_checking_the_whole_lesson() {
        let mut r = crate::rng::SplitMix64::new(9);
        let mut refused = 0;
        for (name, _) in crate::lessons::BUILTIN {
            let l = shipped(name);
            let w = Aabb::new(DVec2::splat(-5.0), DVec2::splat(20.0));
            let hs = handles(&l, &w);
            for &(h, at) in &hs {
                let mut targets = vec![
                    at + DVec2::new(r.unit() - 0.5, r.unit() - 0.5) * 30.0,
                    DVec2::splat(2e9),
                ];
                targets.extend(hs.iter().map(|&(_, p)| p).take(6));
                for to in targets {
                    let mut moved = l.clone();
                    drag(&mut moved, h, to);
                    let whole = checked(&moved);
                    let part = checked_move(moved.clone(), h);
                    assert_eq!(
                        part.is_ok(),
                        whole.is_ok(),
                        "{name}: {h:?} to {to}: {part:?} / {whole:?}"
                    );
                    if let (Ok(a), Ok(b)) = (part, whole) {
                        assert_eq!(a, b, "{name}: {h:?} to {to}");
                    } else {
                        refused += 1;
                    }
                }
            }
        }
        assert!(refused > 10, "only {refused} drags were refused");
    }

    #[test]
    fn a_big_scene_draws_only_the_handles_that_matter_now() {
        let small = shipped("bsp-painter");
        let w = Aabb::new(DVec2::ZERO, DVec2::splat(10.0));
        let hs = handles(&small, &w);
        assert_eq!(
            handles_to_draw(&hs, None, None).count(),
            hs.len(),
            "a small scene shows them all"
        );
        let mut big = small.clone();
        let Scene::Bsp(b) = &mut big.scene else { unreachable!() };
        for i in 0..300 {
            let x = i as f64 * 0.01;
            b.segments.make_mut().push(SegmentIn {
                name: Name(format!("N{i}")),
                a: P2(DVec2::new(x, 20.0)),
                b: P2(DVec2::new(x, 21.0)),
            });
        }
        let hs = handles(&big, &w);
        let shown: Vec<Handle> = handles_to_draw(&hs, Some(Handle::SegA(3)), Some(Handle::SegB(250)))
            .map(|h| h.0)
            .collect();
        assert_eq!(shown, vec![Handle::SegA(3), Handle::SegB(250), Handle::Eye]);
    }

    #[test]
    fn dragging_moves_exactly_the_handle() {
        let mut l = shipped("bsp-painter");
        let w = Aabb::new(DVec2::ZERO, DVec2::splat(10.0));
        let before = handles(&l, &w);
        drag(&mut l, Handle::Eye, DVec2::new(3.0, 9.5));
        let after = handles(&l, &w);
        for ((h, p), (h2, q)) in before.iter().zip(&after) {
            assert_eq!(h, h2);
            if *h == Handle::Eye {
                assert_eq!(*q, DVec2::new(3.0, 9.5));
            } else {
                assert_eq!(p, q);
            }
        }
    }

    #[test]
    fn a_part_of_a_hierarchy_follows_the_pointer() {
        let mut l = shipped("aabb-hierarchy-slop");
        let w = Aabb::new(DVec2::ZERO, DVec2::splat(10.0));
        let before = handles(&l, &w);
        let Scene::Aabb(a) = &l.scene else { unreachable!() };
        let Tree::Hierarchy(root) = &a.tree else { unreachable!() };
        let names: Vec<String> = nodes_of(root, is_part).iter().map(|(_, n)| n.name.0.clone()).collect();
        assert_eq!(names, ["Body", "Upper", "Lower", "Hand", "Head"]);
        // The hand hangs below a scaled robot, a turned arm and a turned
        // forearm: the move goes through all three, and only the hand moves.
        let (h, p) = before[before.iter().position(|(h, _)| *h == Handle::Part(3)).unwrap()];
        let to = p + DVec2::new(0.7, -0.4);
        drag(&mut l, h, to);
        let l = checked(&l).unwrap();
        for ((h0, p0), (h1, p1)) in before.iter().zip(&handles(&l, &w)) {
            assert_eq!(h0, h1);
            let want = if *h0 == h { to } else { *p0 };
            assert!((*p1 - want).length() < 1e-9, "{h0:?}: {p1} instead of {want}");
        }
        // And the tree built from the edited lesson agrees.
        let name = &names[3];
        let o = crate::run::run(&l);
        let tree = &o.get::<crate::run::AabbRun>().expect("an AABB run").tree;
        let id = (0..tree.nodes.len() as u32)
            .map(crate::aabb::NodeId)
            .find(|&id| tree.name(id) == name.as_str())
            .unwrap();
        let shape = tree.node(id).shape.unwrap();
        let c = tree.to_world(id).transform_point2(centroid(tree.polygon(shape)));
        assert!((c - to).length() < 1e-9, "{c} instead of {to}");
    }

    #[test]
    fn a_group_turns_to_face_the_pointer_about_its_joint() {
        let mut l = shipped("aabb-hierarchy-slop");
        let w = Aabb::new(DVec2::ZERO, DVec2::splat(10.0));
        let Scene::Aabb(a) = &l.scene else { unreachable!() };
        let Tree::Hierarchy(root) = &a.tree else { unreachable!() };
        let groups: Vec<String> = nodes_of(root, is_group).iter().map(|(_, n)| n.name.0.clone()).collect();
        assert_eq!(groups, ["Robot", "Arm", "Forearm"]);
        // The forearm: below a scaled robot and a turned arm.
        let h = Handle::Turn(2);
        let joint = pivot(&l, h).unwrap();
        let before = handles(&l, &w);
        let to = joint + DVec2::new(-1.3, -0.4);
        drag(&mut l, h, to);
        let l = checked(&l).unwrap();
        assert_eq!(pivot(&l, h), Some(joint), "it turns about its joint");
        let after = handles(&l, &w);
        let tip = after.iter().find(|(k, _)| *k == h).unwrap().1;
        let (u, v) = ((tip - joint).normalize(), (to - joint).normalize());
        assert!(
            u.perp_dot(v).abs() < 1e-9 && u.dot(v) > 0.0,
            "the lever points at the pointer"
        );
        // The hand and the lower arm turn with it; the rest stays.
        for ((k, p), (_, q)) in before.iter().zip(&after) {
            let moved = (*p - *q).length() > 1e-9;
            let below = matches!(k, Handle::Part(2) | Handle::Part(3) | Handle::Turn(2));
            assert_eq!(moved, below, "{k:?}");
        }
    }

    #[test]
    fn a_zero_length_segment_is_refused() {
        let mut l = shipped("bsp-painter");
        let Scene::Bsp(b) = &l.scene else { unreachable!() };
        let a = b.segments.0[0].a.0;
        drag(&mut l, Handle::SegB(0), a);
        let e = checked(&l).unwrap_err();
        assert!(e.contains("segments[0]"), "{e}");
    }

    #[test]
    fn add_and_delete() {
        let mut l = shipped("bsp-painter");
        assert!(add_segment(&mut l, DVec2::new(1.0, 1.0), DVec2::new(2.0, 1.5)));
        let l2 = checked(&l).unwrap();
        let Scene::Bsp(b) = &l2.scene else { unreachable!() };
        assert_eq!(b.segments.0.len(), 8);
        assert_eq!(b.segments.0[7].name.0, "S1");
        assert!(delete(&mut l, Handle::SegA(7)));
        assert_eq!(checked(&l).unwrap(), shipped("bsp-painter"));

        let mut q = shipped("quadtree-range");
        let n = handles(&q, &Aabb::EMPTY).len();
        assert!(add_at(&mut q, DVec2::new(1.0, 1.0), 10.0));
        checked(&q).unwrap();
        assert_eq!(handles(&q, &Aabb::EMPTY).len(), n + 1);
        assert!(!delete(&mut q, Handle::QueryMin), "the query stays");

        let mut a = shipped("aabb-tree-ray");
        assert!(add_at(&mut a, DVec2::new(3.0, 3.0), 10.0));
        checked(&a).unwrap();
    }

    #[test]
    fn points_stay_inside_the_bounds() {
        let mut q = shipped("quadtree-range");
        drag(&mut q, Handle::Point(0), DVec2::new(1e6, -1e6));
        checked(&q).unwrap();
    }

    #[test]
    fn pixels_flip() {
        let mut im = shipped("quadtree-image");
        let before = checked(&im).unwrap();
        assert!(toggle_pixel(&mut im, DVec2::new(0.5, 0.5)));
        assert_ne!(checked(&im).unwrap(), before);
        assert!(toggle_pixel(&mut im, DVec2::new(0.5, 0.5)));
        assert_eq!(checked(&im).unwrap(), before);
        assert!(!toggle_pixel(&mut im, DVec2::new(-1.0, 0.5)));
    }

    /// A click anywhere on an element finds it: a segment's body, a
    /// shape's inside, a point; empty space finds nothing.
    #[test]
    fn element_at_finds_any_part_of_an_element() {
        let l = shipped("bsp-painter");
        let Scene::Bsp(b) = &l.scene else { panic!() };
        for (i, s) in b.segments.0.iter().enumerate() {
            // A point on the body, off the crossings of the shipped scene.
            let on = s.a.0 + (s.b.0 - s.a.0) * 0.3;
            let got = element_at(&l, on, 0.01);
            assert_eq!(got, Some(Handle::SegA(i)), "{}", s.name.0);
            assert!(delete(&mut l.clone(), got.unwrap()));
        }
        assert_eq!(element_at(&l, DVec2::new(-1e6, -1e6), 1.0), None);
        let l = shipped("aabb-tree-ray");
        let Scene::Aabb(a) = &l.scene else { panic!() };
        let Tree::Shapes { shapes, .. } = &a.tree else { panic!() };
        for (i, s) in shapes.0.iter().enumerate() {
            assert_eq!(
                element_at(&l, shape_center(s), 0.0),
                Some(Handle::Shape(i)),
                "{}",
                s.name.0
            );
        }
        let l = shipped("quadtree-range");
        let Scene::Quadtree(QuadtreeScene::Points(p)) = &l.scene else {
            panic!()
        };
        let q = &p.points.0[3];
        assert_eq!(
            element_at(&l, q.at.0 + DVec2::new(0.001, 0.0), 0.01),
            Some(Handle::Point(3))
        );
    }
}
