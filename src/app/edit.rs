//! Editing a lesson's scene: what can be dragged, added and deleted. Every
//! edit goes through [`checked`], which writes the lesson out and reads it
//! back with the same validation as a file, so an edit can never make a
//! lesson the command line would refuse.

use crate::geom::{polygon_contains, Aabb, DAffine2, DVec2, Segment};
use crate::lesson::{
    self, Lesson, Name, NodeBody, NodeIn, PointIn, QuadtreeScene, QueryIn, Scene, SegmentIn, ShapeIn, Tree, P2,
};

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

fn centroid(p: &[DVec2]) -> DVec2 {
    p.iter().fold(DVec2::ZERO, |a, &b| a + b) / p.len().max(1) as f64
}

fn shape_center(s: &ShapeIn) -> DVec2 {
    s.transform.affine().transform_point2(centroid(&s.polygon.points()))
}

fn is_part(n: &NodeIn) -> bool {
    matches!(n.body, NodeBody::Polygon(_))
}

fn is_group(n: &NodeIn) -> bool {
    !is_part(n)
}

/// The nodes of a scene hierarchy of one kind (`is_part` or `is_group`) in
/// preorder, each with the map from its parent's frame to the world.
fn nodes_of(root: &NodeIn, kind: fn(&NodeIn) -> bool) -> Vec<(DAffine2, &NodeIn)> {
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

/// Where the joint of a lever handle is, for drawing the lever.
pub fn pivot(l: &Lesson, h: Handle) -> Option<DVec2> {
    let (Scene::Aabb(a), Handle::Turn(i)) = (&l.scene, h) else {
        return None;
    };
    let Tree::Hierarchy(root) = &a.tree else { return None };
    let (up, n) = *nodes_of(root, is_group).get(i)?;
    Some(lever(&up, n, 0.0).0)
}

/// The length at which the ray's direction handle is drawn, for a scene of
/// this size.
pub fn ray_handle_len(world: &Aabb) -> f64 {
    (world.size().max_element() * 0.15).max(1e-6)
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

/// The names of a lesson's elements that indexed handles count through.
fn names_for(l: &Lesson, h: Handle) -> Vec<&str> {
    match (&l.scene, h) {
        (Scene::Bsp(b), Handle::SegA(_) | Handle::SegB(_)) => b.segments.0.iter().map(|s| s.name.0.as_str()).collect(),
        (Scene::Quadtree(QuadtreeScene::Points(p)), Handle::Point(_)) => {
            p.points.0.iter().map(|q| q.name.0.as_str()).collect()
        }
        (Scene::Aabb(a), _) => match (&a.tree, h) {
            (Tree::Shapes { shapes, .. }, Handle::Shape(_)) => shapes.0.iter().map(|s| s.name.0.as_str()).collect(),
            (Tree::Hierarchy(root), Handle::Part(_)) => nodes_of(root, is_part)
                .into_iter()
                .map(|(_, n)| n.name.0.as_str())
                .collect(),
            (Tree::Hierarchy(root), Handle::Turn(_)) => nodes_of(root, is_group)
                .into_iter()
                .map(|(_, n)| n.name.0.as_str())
                .collect(),
            _ => Vec::new(),
        },
        _ => Vec::new(),
    }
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
    match &l.scene {
        Scene::Bsp(b) => {
            for (i, s) in b.segments.0.iter().enumerate() {
                v.push((Handle::SegA(i), s.a.0));
                v.push((Handle::SegB(i), s.b.0));
            }
        }
        Scene::Aabb(a) => match &a.tree {
            Tree::Shapes { shapes, .. } => {
                for (i, s) in shapes.0.iter().enumerate() {
                    v.push((Handle::Shape(i), shape_center(s)));
                }
            }
            Tree::Hierarchy(root) => {
                for (i, (up, n)) in nodes_of(root, is_part).into_iter().enumerate() {
                    v.push((Handle::Part(i), part_center(&up, n)));
                }
                for (i, (up, n)) in nodes_of(root, is_group).into_iter().enumerate() {
                    v.push((Handle::Turn(i), lever(&up, n, lever_len(world)).1));
                }
            }
        },
        Scene::Quadtree(QuadtreeScene::Points(p)) => {
            for (i, q) in p.points.0.iter().enumerate() {
                v.push((Handle::Point(i), q.at.0));
            }
        }
        Scene::Quadtree(QuadtreeScene::Image(_)) | Scene::Grid(_) => {}
    }
    v.extend(singles(l, world));
    v
}

/// The handles there is one of: the eye, the ray's two, the query's.
fn singles(l: &Lesson, world: &Aabb) -> Vec<(Handle, DVec2)> {
    let ray = |r: &lesson::RayIn| {
        let d = r.dir.0.normalize_or_zero() * ray_handle_len(world);
        vec![(Handle::RayOrigin, r.origin.0), (Handle::RayDir, r.origin.0 + d)]
    };
    match &l.scene {
        Scene::Bsp(b) => vec![(Handle::Eye, b.eye.0)],
        Scene::Aabb(a) => ray(&a.ray),
        Scene::Grid(g) => ray(&g.ray),
        Scene::Quadtree(QuadtreeScene::Points(p)) => match p.query {
            QueryIn::Range(r) => vec![(Handle::QueryMin, r.0.min), (Handle::QueryMax, r.0.max)],
            QueryIn::Nearest(q) | QueryIn::Locate(q) => vec![(Handle::QueryPoint, q.0)],
        },
        Scene::Quadtree(QuadtreeScene::Image(_)) => vec![],
    }
}

/// Moves a handle to `to`. The caller checks the result with [`checked`].
pub fn drag(l: &mut Lesson, h: Handle, to: DVec2) {
    let set_ray = |r: &mut lesson::RayIn| match h {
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
    };
    match &mut l.scene {
        Scene::Bsp(b) => match h {
            Handle::SegA(i) => b.segments.make_mut()[i].a = P2(to),
            Handle::SegB(i) => b.segments.make_mut()[i].b = P2(to),
            Handle::Eye => b.eye = P2(to),
            _ => {}
        },
        Scene::Aabb(a) => match h {
            Handle::Shape(i) => {
                if let Tree::Shapes { shapes, .. } = &mut a.tree {
                    let s = &mut shapes.make_mut()[i];
                    let d = to - shape_center(s);
                    s.transform.translate = P2(s.transform.translate.0 + d);
                }
            }
            Handle::Part(i) => {
                if let Tree::Hierarchy(root) = &mut a.tree {
                    if let Some((up, n)) = nth_mut(root, DAffine2::IDENTITY, is_part, &mut { i }) {
                        // The move, in the parent's frame, where the part's
                        // translation lives.
                        let d = up.matrix2.inverse() * (to - part_center(&up, n));
                        if d.is_finite() {
                            n.transform.translate = P2(n.transform.translate.0 + d);
                        }
                    }
                }
            }
            Handle::Turn(i) => {
                if let Tree::Hierarchy(root) = &mut a.tree {
                    if let Some((up, n)) = nth_mut(root, DAffine2::IDENTITY, is_group, &mut { i }) {
                        // The angle, in the parent's frame, at which the
                        // group's own y axis points at the pointer.
                        let (pivot, _) = lever(&up, n, 0.0);
                        let v = up.matrix2.inverse() * (to - pivot);
                        let y_at = if n.transform.scale.0.y < 0.0 { -90.0 } else { 90.0 };
                        if v.is_finite() && v != DVec2::ZERO {
                            let deg = v.y.atan2(v.x).to_degrees() - y_at;
                            n.transform.rotate_deg = (deg + 540.0) % 360.0 - 180.0;
                        }
                    }
                }
            }
            _ => set_ray(&mut a.ray),
        },
        Scene::Quadtree(QuadtreeScene::Points(p)) => {
            let b = p.bounds.0;
            // Points stay inside the bounds.
            let inside = to.clamp(b.min, b.max - (b.max - b.min) * 1e-9);
            match (h, &mut p.query) {
                (Handle::Point(i), _) => p.points.make_mut()[i].at = P2(inside),
                (Handle::QueryMin, QueryIn::Range(r)) => r.0.min = to.min(r.0.max - DVec2::splat(1e-6)),
                (Handle::QueryMax, QueryIn::Range(r)) => r.0.max = to.max(r.0.min + DVec2::splat(1e-6)),
                (Handle::QueryPoint, QueryIn::Nearest(q) | QueryIn::Locate(q)) => *q = P2(to),
                _ => {}
            }
        }
        Scene::Quadtree(QuadtreeScene::Image(_)) => {}
        Scene::Grid(g) => set_ray(&mut g.ray),
    }
}

fn fresh_name(prefix: &str, taken: impl Fn(&str) -> bool) -> String {
    (1..)
        .map(|k| format!("{prefix}{k}"))
        .find(|n| !taken(n))
        .expect("some name is free")
}

/// Adds a segment from `a` to `b` (BSP scenes).
pub fn add_segment(l: &mut Lesson, a: DVec2, b: DVec2) -> bool {
    let Scene::Bsp(s) = &mut l.scene else { return false };
    let name = fresh_name("S", |n| s.segments.0.iter().any(|x| x.name.0 == n));
    s.segments.make_mut().push(SegmentIn {
        name: Name(name),
        a: P2(a),
        b: P2(b),
    });
    true
}

/// Adds what a click adds in this kind of scene: a point (quadtrees) or a
/// small square shape (flat AABB scenes). `size` is the scene's size.
pub fn add_at(l: &mut Lesson, at: DVec2, size: f64) -> bool {
    match &mut l.scene {
        Scene::Quadtree(QuadtreeScene::Points(p)) => {
            let name = fresh_name("P", |n| p.points.0.iter().any(|x| x.name.0 == n));
            p.points.make_mut().push(PointIn {
                name: Name(name),
                at: P2(at),
            });
            true
        }
        Scene::Aabb(a) => {
            let Tree::Shapes { shapes, .. } = &mut a.tree else {
                return false;
            };
            let name = fresh_name("N", |n| shapes.0.iter().any(|x| x.name.0 == n));
            let h = (size * 0.03).max(1e-3);
            let sq = [(-h, -h), (h, -h), (h, h), (-h, h)].map(|(x, y)| P2(DVec2::new(x, y)));
            let mut s: ShapeIn = serde_json::from_value(serde_json::json!({
                "name": name,
                "polygon": sq.iter().map(|p| [p.0.x, p.0.y]).collect::<Vec<_>>(),
            }))
            .expect("a square is a valid shape");
            s.transform.translate = P2(at);
            shapes.make_mut().push(s);
            true
        }
        _ => false,
    }
}

/// Deletes the element a handle belongs to. The eye, the ray and the query
/// cannot be deleted.
pub fn delete(l: &mut Lesson, h: Handle) -> bool {
    match (&mut l.scene, h) {
        (Scene::Bsp(b), Handle::SegA(i) | Handle::SegB(i)) => {
            b.segments.make_mut().remove(i);
            true
        }
        (Scene::Quadtree(QuadtreeScene::Points(p)), Handle::Point(i)) => {
            p.points.make_mut().remove(i);
            true
        }
        (Scene::Aabb(a), Handle::Shape(i)) => match &mut a.tree {
            Tree::Shapes { shapes, .. } => {
                shapes.make_mut().remove(i);
                true
            }
            _ => false,
        },
        _ => false,
    }
}

/// The element under a world point, for Delete: a segment within `tol` of
/// its body, a shape whose polygon holds the point (or within `tol` of
/// it), a point within `tol`. The topmost (last drawn) wins a tie.
pub fn element_at(l: &Lesson, at: DVec2, tol: f64) -> Option<Handle> {
    let nearest = |it: &mut dyn Iterator<Item = (usize, f64)>| {
        it.filter(|&(_, d)| d <= tol)
            .min_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)))
            .map(|(i, _)| i)
    };
    match &l.scene {
        Scene::Bsp(b) => nearest(
            &mut b
                .segments
                .0
                .iter()
                .enumerate()
                .map(|(i, s)| (i, Segment::new(s.a.0, s.b.0).distance(at))),
        )
        .map(Handle::SegA),
        Scene::Quadtree(QuadtreeScene::Points(p)) => {
            nearest(&mut p.points.0.iter().enumerate().map(|(i, q)| (i, q.at.0.distance(at)))).map(Handle::Point)
        }
        Scene::Aabb(a) => match &a.tree {
            Tree::Shapes { shapes, .. } => nearest(&mut shapes.0.iter().enumerate().map(|(i, s)| {
                let m = s.transform.affine();
                let poly: Vec<DVec2> = s.polygon.points().iter().map(|&q| m.transform_point2(q)).collect();
                let edge = (0..poly.len())
                    .map(|k| Segment::new(poly[k], poly[(k + 1) % poly.len()]).distance(at))
                    .fold(f64::INFINITY, f64::min);
                (i, if polygon_contains(&poly, at) { 0.0 } else { edge })
            }))
            .map(Handle::Shape),
            Tree::Hierarchy(_) => None,
        },
        _ => None,
    }
}

/// Flips the pixel at a world point of an image lesson.
pub fn toggle_pixel(l: &mut Lesson, at: DVec2) -> bool {
    let Scene::Quadtree(QuadtreeScene::Image(im)) = &mut l.scene else {
        return false;
    };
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

/// The lesson as JSON, as a lesson file has it.
pub fn to_json(l: &Lesson) -> String {
    serde_json::to_string_pretty(l).expect("a lesson serializes") + "\n"
}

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
    let ok = match (&l.scene, h) {
        (Scene::Bsp(b), Handle::SegA(i) | Handle::SegB(i)) => {
            reread(&format!("segments[{i}]"), b.segments.0.get(i).ok_or("no such segment")?)?;
            match lesson::cut_name_clash(b) {
                Some((k, message)) => Err(format!("the edited scene: field `segments[{k}].name`: {message}")),
                None => Ok(()),
            }
        }
        (Scene::Bsp(b), Handle::Eye) => reread("eye", &b.eye),
        (Scene::Aabb(a), Handle::RayOrigin | Handle::RayDir) => reread("ray", &a.ray),
        (Scene::Grid(g), Handle::RayOrigin | Handle::RayDir) => reread("ray", &g.ray),
        (Scene::Aabb(a), Handle::Shape(i)) => match &a.tree {
            Tree::Shapes { shapes, .. } => reread(&format!("shapes[{i}]"), shapes.0.get(i).ok_or("no such shape")?),
            Tree::Hierarchy(_) => return checked(&l),
        },
        (Scene::Quadtree(QuadtreeScene::Points(p)), Handle::Point(i)) => {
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
        }
        (Scene::Quadtree(QuadtreeScene::Points(p)), Handle::QueryMin | Handle::QueryMax | Handle::QueryPoint) => {
            reread("query", &p.query)
        }
        _ => return checked(&l),
    };
    ok.map(|()| l)
}

#[cfg(test)]
mod tests {
    use super::*;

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
