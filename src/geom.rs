//! The small amount of 2D geometry every structure shares: points, segments,
//! rays, axis-aligned boxes, affine transforms and the orientation test.
//!
//! Everything is `f64` (glam's `DVec2`/`DAffine2`), so that results agree with
//! an independent computation to many digits.

pub use glam::{DAffine2, DMat2, DVec2};

mod circle;
pub use circle::Circle;

/// Twice the signed area of the triangle `a, b, p`: positive when `p` lies to
/// the left of the directed line `a → b`, negative to its right, zero on it.
/// This one test drives the BSP tree.
#[inline]
pub fn orient(a: DVec2, b: DVec2, p: DVec2) -> f64 {
    (b - a).perp_dot(p - a)
}

/// A directed line segment from `a` to `b`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    pub a: DVec2,
    pub b: DVec2,
}

impl Segment {
    pub fn new(a: DVec2, b: DVec2) -> Self {
        Segment { a, b }
    }

    /// The length, without the underflow of squaring: a segment 1e-200
    /// long has that length, not 0.
    pub fn length(&self) -> f64 {
        let d = self.b - self.a;
        d.x.hypot(d.y)
    }

    /// The point at parameter `s` along the segment (0 at `a`, 1 at `b`).
    pub fn at(&self, s: f64) -> DVec2 {
        self.a + (self.b - self.a) * s
    }

    /// The distance from `p` to the nearest point of the segment.
    pub fn distance(&self, p: DVec2) -> f64 {
        let ab = self.b - self.a;
        let len2 = ab.length_squared();
        let s = if len2 > 0.0 {
            ((p - self.a).dot(ab) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        p.distance(self.at(s))
    }
}

/// Whether `p` lies inside the polygon (even-odd rule, any winding).
pub fn polygon_contains(poly: &[DVec2], p: DVec2) -> bool {
    let mut odd = false;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x) {
            odd = !odd;
        }
    }
    odd
}

/// Where a ray is between a box's two lines on one axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Slab {
    /// From `t0` to `t1`.
    Between(f64, f64),
    /// Parallel to the axis, and between the lines: every t.
    Always,
    /// Parallel to the axis, and outside: no t, so the ray misses the box.
    Never,
}

/// A ray `origin + t·dir` for `0 < t <= max_t`. The reciprocal of the
/// direction is kept for the slab test.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    pub origin: DVec2,
    pub dir: DVec2,
    pub max_t: f64,
    inv_dir: DVec2,
}

impl Ray {
    /// A ray with no far limit.
    pub fn new(origin: DVec2, dir: DVec2) -> Self {
        Ray::with_max_t(origin, dir, f64::INFINITY)
    }

    pub fn with_max_t(origin: DVec2, dir: DVec2, max_t: f64) -> Self {
        Ray {
            origin,
            dir,
            max_t,
            inv_dir: dir.recip(),
        }
    }

    #[inline]
    pub fn at(&self, t: f64) -> DVec2 {
        self.origin + self.dir * t
    }

    /// The same ray seen through the affine map `m`. Affine maps keep the ray
    /// parameter: the point at `t` maps to the new ray's point at `t`.
    #[inline]
    pub fn transformed(&self, m: &DAffine2) -> Ray {
        Ray::with_max_t(
            m.transform_point2(self.origin),
            m.transform_vector2(self.dir),
            self.max_t,
        )
    }

    /// The slab test: the parameter interval `[t_enter, t_exit]` in which the
    /// ray is inside `bx`, clipped to `[0, limit]`, or `None` if it never is.
    /// Touching the box counts as a hit, so the test never loses a real hit.
    #[inline]
    pub fn hit_box(&self, bx: &Aabb, limit: f64) -> Option<(f64, f64)> {
        if bx.is_empty() {
            return None;
        }
        let mut t0 = 0.0f64;
        let mut t1 = limit;
        for axis in 0..2 {
            let o = self.origin[axis];
            let (lo, hi) = (bx.min[axis], bx.max[axis]);
            if self.dir[axis] == 0.0 {
                if o < lo || o > hi {
                    return None;
                }
                continue;
            }
            let inv = self.inv_dir[axis];
            let (mut ta, mut tb) = ((lo - o) * inv, (hi - o) * inv);
            if ta > tb {
                std::mem::swap(&mut ta, &mut tb);
            }
            t0 = t0.max(ta);
            t1 = t1.min(tb);
        }
        // Decided once, after both slabs (an interval that is empty after
        // the first stays empty): no branch on the box, hard to predict.
        (t0 <= t1).then_some((t0, t1))
    }

    /// The slab test axis by axis: for x and for y, where the ray is between
    /// the box's two lines on that axis, unclipped (never, for an empty box). The box is hit where
    /// the intervals overlap: `t_in = max` of their starts (and 0), `t_out =
    /// min` of their ends (and the limit), as [`Ray::hit_box`] decides.
    pub fn slabs(&self, bx: &Aabb) -> [Slab; 2] {
        // An empty box (a group with nothing in it) has no slabs to be in.
        if bx.is_empty() {
            return [Slab::Never; 2];
        }
        [0, 1].map(|axis| {
            let o = self.origin[axis];
            let (lo, hi) = (bx.min[axis], bx.max[axis]);
            if self.dir[axis] == 0.0 {
                return if o < lo || o > hi { Slab::Never } else { Slab::Always };
            }
            let inv = self.inv_dir[axis];
            let (ta, tb) = ((lo - o) * inv, (hi - o) * inv);
            Slab::Between(ta.min(tb), ta.max(tb))
        })
    }

    /// Where the ray first crosses segment `s`, for `0 < t <= limit`. A ray
    /// running along the segment does not cross it; the neighbouring edges of
    /// a polygon catch its end points.
    #[inline]
    pub fn hit_segment(&self, s: &Segment, limit: f64) -> Option<f64> {
        let e = s.b - s.a;
        let denom = self.dir.perp_dot(e);
        if denom == 0.0 {
            return None;
        }
        let w = s.a - self.origin;
        let (tn, un) = (w.perp_dot(e), w.perp_dot(self.dir));
        // `0 <= u <= 1` and `t > 0` for u = un / denom, t = tn / denom, decided
        // before dividing; most edges fail here.
        let (tn_pos, un_pos, d) = if denom < 0.0 {
            (-tn, -un, -denom)
        } else {
            (tn, un, denom)
        };
        if !(tn_pos > 0.0 && (0.0..=d).contains(&un_pos)) {
            return None;
        }
        let t = tn / denom;
        (t > 0.0 && t <= limit).then_some(t)
    }

    /// The first crossing of the closed polygon's boundary, for `0 < t <= limit`.
    pub fn hit_polygon(&self, polygon: &[DVec2], limit: f64) -> Option<f64> {
        let (Some(&first), Some(&last)) = (polygon.first(), polygon.last()) else {
            return None;
        };
        let closing = std::iter::once((last, first));
        let edges = polygon.windows(2).map(|w| (w[0], w[1])).chain(closing);
        let mut best: Option<f64> = None;
        for (a, b) in edges {
            if let Some(t) = self.hit_segment(&Segment::new(a, b), limit) {
                if best.is_none_or(|bt| t < bt) {
                    best = Some(t);
                }
            }
        }
        best
    }
}

/// An axis-aligned bounding box, given by its min and max corners. The empty
/// box has `min = +∞, max = −∞`, so that growing it by any point gives that
/// point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    pub min: DVec2,
    pub max: DVec2,
}

/// The empty box.
impl Default for Aabb {
    fn default() -> Self {
        Aabb::EMPTY
    }
}

impl Aabb {
    pub const EMPTY: Aabb = Aabb {
        min: DVec2::splat(f64::INFINITY),
        max: DVec2::splat(f64::NEG_INFINITY),
    };

    pub fn new(min: DVec2, max: DVec2) -> Self {
        Aabb { min, max }
    }

    /// The smallest box around the points ("min/max of new points").
    pub fn from_points<I: IntoIterator<Item = DVec2>>(points: I) -> Self {
        points.into_iter().fold(Aabb::EMPTY, |b, p| b.grown(p))
    }

    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x || self.min.y > self.max.y
    }

    pub fn grown(&self, p: DVec2) -> Aabb {
        Aabb::new(self.min.min(p), self.max.max(p))
    }

    pub fn union(&self, o: &Aabb) -> Aabb {
        Aabb::new(self.min.min(o.min), self.max.max(o.max))
    }

    pub fn size(&self) -> DVec2 {
        if self.is_empty() {
            DVec2::ZERO
        } else {
            self.max - self.min
        }
    }

    pub fn area(&self) -> f64 {
        let s = self.size();
        s.x * s.y
    }

    pub fn center(&self) -> DVec2 {
        (self.min + self.max) * 0.5
    }

    /// Inclusive: points on the boundary are inside.
    pub fn contains(&self, p: DVec2) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }

    /// Inclusive: boxes that only touch do overlap.
    pub fn overlaps(&self, o: &Aabb) -> bool {
        self.min.x <= o.max.x && o.min.x <= self.max.x && self.min.y <= o.max.y && o.min.y <= self.max.y
    }

    /// The four corners, counter-clockwise from `min`.
    pub fn corners(&self) -> [DVec2; 4] {
        [
            self.min,
            DVec2::new(self.max.x, self.min.y),
            self.max,
            DVec2::new(self.min.x, self.max.y),
        ]
    }

    /// Squared distance from `p` to the nearest point of the box (0 inside).
    pub fn distance_squared(&self, p: DVec2) -> f64 {
        let d = (self.min - p).max(p - self.max).max(DVec2::ZERO);
        d.length_squared()
    }

    /// Method 2 of the slides: transform the box's corners and take their
    /// min/max. Constant time, but it adds slop, and the slop accumulates when
    /// transforms are nested.
    pub fn transformed(&self, m: &DAffine2) -> Aabb {
        if self.is_empty() {
            return Aabb::EMPTY;
        }
        Aabb::from_points(self.corners().map(|c| m.transform_point2(c)))
    }
}

/// The `translate · rotate · scale` map of a lesson transform: scale first,
/// then rotate, then translate. Multiples of 90° are exact, so axis-aligned
/// scenes stay exactly axis-aligned.
pub fn trs(translate: DVec2, rotate_deg: f64, scale: DVec2) -> DAffine2 {
    let (sin, cos) = sin_cos_deg(rotate_deg);
    let rot = DMat2::from_cols(DVec2::new(cos, sin), DVec2::new(-sin, cos));
    DAffine2::from_mat2_translation(rot * DMat2::from_diagonal(scale), translate)
}

fn sin_cos_deg(deg: f64) -> (f64, f64) {
    let r = deg.rem_euclid(360.0);
    match r {
        0.0 => (0.0, 1.0),
        90.0 => (1.0, 0.0),
        180.0 => (0.0, -1.0),
        270.0 => (-1.0, 0.0),
        _ => r.to_radians().sin_cos(),
    }
}

/// Whether `m` is exactly the identity map.
pub fn is_identity(m: &DAffine2) -> bool {
    *m == DAffine2::IDENTITY
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orientation_sign_is_left_positive() {
        let (a, b) = (DVec2::ZERO, DVec2::X);
        assert!(orient(a, b, DVec2::new(0.5, 1.0)) > 0.0);
        assert!(orient(a, b, DVec2::new(0.5, -1.0)) < 0.0);
        assert_eq!(orient(a, b, DVec2::new(7.0, 0.0)), 0.0);
    }

    #[test]
    fn slab_test_handles_axis_parallel_rays() {
        let bx = Aabb::new(DVec2::ZERO, DVec2::ONE);
        let along_edge = Ray::new(DVec2::new(-1.0, 1.0), DVec2::X);
        assert_eq!(along_edge.hit_box(&bx, f64::INFINITY), Some((1.0, 2.0)));
        let above = Ray::new(DVec2::new(-1.0, 1.5), DVec2::X);
        assert_eq!(above.hit_box(&bx, f64::INFINITY), None);
        let away = Ray::new(DVec2::new(2.0, 0.5), DVec2::X);
        assert_eq!(away.hit_box(&bx, f64::INFINITY), None);
        let inside = Ray::new(DVec2::new(0.5, 0.5), DVec2::new(1.0, 1.0));
        assert_eq!(inside.hit_box(&bx, f64::INFINITY), Some((0.0, 0.5)));
        assert_eq!(inside.hit_box(&Aabb::EMPTY, f64::INFINITY), None);
    }

    /// The slab test axis by axis agrees with the slab test at once: the
    /// overlap of the two intervals, clipped to [0, limit], on seeded
    /// random rays and boxes, axis-parallel ones among them.
    #[test]
    fn slabs_axis_by_axis_overlap_where_the_box_is_hit() {
        let mut r = crate::rng::SplitMix64::new(5);
        let mut c = |k: f64| ((r.unit() * 2.0 - 1.0) * k).round() / 2.0;
        for _ in 0..20_000 {
            let (a, b) = (DVec2::new(c(8.0), c(8.0)), DVec2::new(c(8.0), c(8.0)));
            let bx = Aabb::new(a.min(b), a.max(b));
            let ray = Ray::new(DVec2::new(c(12.0), c(12.0)), DVec2::new(c(3.0), c(3.0)));
            if ray.dir == DVec2::ZERO {
                continue;
            }
            let limit = if c(1.0) > 0.0 { f64::INFINITY } else { c(20.0).abs() };
            let (mut t0, mut t1, mut never) = (0.0f64, limit, false);
            for s in ray.slabs(&bx) {
                match s {
                    Slab::Between(a, b) => {
                        assert!(a <= b);
                        t0 = t0.max(a);
                        t1 = t1.min(b);
                    }
                    Slab::Always => {}
                    Slab::Never => never = true,
                }
            }
            let want = (!never && t0 <= t1).then_some((t0, t1));
            assert_eq!(ray.hit_box(&bx, limit), want, "{ray:?} {bx:?} {limit}");
        }
    }

    #[test]
    fn ray_hits_polygon_boundary_first() {
        let square = [
            DVec2::new(1.0, -1.0),
            DVec2::new(3.0, -1.0),
            DVec2::new(3.0, 1.0),
            DVec2::new(1.0, 1.0),
        ];
        let r = Ray::new(DVec2::ZERO, DVec2::X);
        assert_eq!(r.hit_polygon(&square, f64::INFINITY), Some(1.0));
        let from_inside = Ray::new(DVec2::new(2.0, 0.0), DVec2::X);
        assert_eq!(from_inside.hit_polygon(&square, f64::INFINITY), Some(1.0));
        assert_eq!(r.hit_polygon(&square, 0.5), None);
    }

    #[test]
    fn trs_scales_then_rotates_then_translates() {
        let m = trs(DVec2::new(10.0, 0.0), 90.0, DVec2::new(2.0, 1.0));
        assert_eq!(m.transform_point2(DVec2::X), DVec2::new(10.0, 2.0));
        let box2 = Aabb::new(DVec2::ZERO, DVec2::ONE).transformed(&trs(DVec2::ZERO, 45.0, DVec2::ONE));
        assert!((box2.area() - 2.0).abs() < 1e-12, "a rotated unit box grows to area 2");
    }
}
