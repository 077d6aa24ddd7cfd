//! Circles: the simplest bounding shape, and the slides' other side of
//! "simplicity vs tightness". A circle is one center and one radius, the
//! same whichever way its object turns, but it fits a long thin object
//! loosely.

use super::{DVec2, Ray};
use crate::rng::SplitMix64;

/// A closed disc: its boundary and everything inside.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Circle {
    pub center: DVec2,
    pub radius: f64,
}

impl Circle {
    pub fn area(&self) -> f64 {
        std::f64::consts::PI * self.radius * self.radius
    }

    /// Whether `p` is in the disc, allowing for the rounding of a circle
    /// worked out from the points on its boundary.
    fn holds(&self, p: DVec2) -> bool {
        let slack = 1e-10 * self.radius.max(self.center.abs().max_element()).max(1e-300);
        (p - self.center).length() <= self.radius + slack
    }

    /// The circle with `a`–`b` as its diameter.
    fn on_two(a: DVec2, b: DVec2) -> Circle {
        let center = (a + b) * 0.5;
        Circle {
            center,
            radius: (a - center).length().max((b - center).length()),
        }
    }

    /// The circle through `a`, `b` and `c`. Three points (nearly) on a line
    /// have no such circle of a sensible size: the one on the farthest two
    /// then holds the third.
    fn on_three(a: DVec2, b: DVec2, c: DVec2) -> Circle {
        let (ab, ac) = (b - a, c - a);
        let d = 2.0 * ab.perp_dot(ac);
        let scale = ab.length_squared().max(ac.length_squared());
        if d.abs() <= 1e-12 * scale {
            let pairs = [(a, b), (a, c), (b, c)];
            let (p, q) = pairs
                .into_iter()
                .max_by(|x, y| (x.0 - x.1).length_squared().total_cmp(&(y.0 - y.1).length_squared()))
                .unwrap_or((a, b));
            return Circle::on_two(p, q);
        }
        let (b2, c2) = (ab.length_squared(), ac.length_squared());
        let offset = DVec2::new(ac.y * b2 - ab.y * c2, ab.x * c2 - ac.x * b2) / d;
        let center = a + offset;
        let radius = [a, b, c].iter().map(|&p| (p - center).length()).fold(0.0, f64::max);
        Circle { center, radius }
    }

    /// The minimal enclosing circle of `points`, by Welzl's algorithm: take
    /// the points in a shuffled order, and whenever one falls outside the
    /// circle so far, it must lie on the boundary of the circle of those
    /// seen so far; find that circle with the point fixed (and then with two
    /// fixed). Expected linear time. The shuffle is seeded by the number of
    /// points, so the same points give the same circle every time. `None`
    /// for no points.
    pub fn enclosing(points: &[DVec2]) -> Option<Circle> {
        let mut p = points.to_vec();
        let mut rng = SplitMix64::new(0x5EED_C1C1E ^ p.len() as u64);
        for i in (1..p.len()).rev() {
            p.swap(i, rng.below(i + 1));
        }
        let mut c = Circle {
            center: *p.first()?,
            radius: 0.0,
        };
        for i in 1..p.len() {
            if c.holds(p[i]) {
                continue;
            }
            c = Circle {
                center: p[i],
                radius: 0.0,
            };
            for j in 0..i {
                if c.holds(p[j]) {
                    continue;
                }
                c = Circle::on_two(p[i], p[j]);
                for k in 0..j {
                    if !c.holds(p[k]) {
                        c = Circle::on_three(p[i], p[j], p[k]);
                    }
                }
            }
        }
        Some(c)
    }
}

impl Ray {
    /// The ray against a solid disc: the interval `[t_enter, t_exit]` in
    /// which it is inside, clipped to `[0, limit]`, or `None`. A ray that
    /// starts inside the disc hits it at once (`t_enter = 0`); touching it
    /// counts as a hit.
    pub fn hit_circle(&self, c: &Circle, limit: f64) -> Option<(f64, f64)> {
        let m = self.origin - c.center;
        let a = self.dir.length_squared();
        let (b, cc) = (m.dot(self.dir), m.length_squared() - c.radius * c.radius);
        if a == 0.0 {
            return (cc <= 0.0).then_some((0.0, limit));
        }
        let disc = b * b - a * cc;
        if disc < 0.0 {
            return None;
        }
        let root = disc.sqrt();
        // The nearer root without cancellation, the other from their product.
        let q = -(b + b.signum() * root);
        let (mut t0, mut t1) = if q == 0.0 { (0.0, 0.0) } else { (q / a, cc / q) };
        if t0 > t1 {
            std::mem::swap(&mut t0, &mut t1);
        }
        let (t0, t1) = (t0.max(0.0), t1.min(limit));
        (t0 <= t1).then_some((t0, t1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every circle on two or three of the points that holds them all; the
    /// smallest is the minimal enclosing circle (it always has two or three
    /// of the points on its boundary).
    fn brute_force(p: &[DVec2]) -> f64 {
        let mut best = if p.len() == 1 { 0.0 } else { f64::INFINITY };
        let holds_all = |c: &Circle| {
            p.iter()
                .all(|&q| (q - c.center).length() <= c.radius * (1.0 + 1e-9) + 1e-9)
        };
        for i in 0..p.len() {
            for j in i + 1..p.len() {
                let c = Circle::on_two(p[i], p[j]);
                if holds_all(&c) {
                    best = best.min(c.radius);
                }
                for k in j + 1..p.len() {
                    let (ab, ac) = (p[j] - p[i], p[k] - p[i]);
                    if ab.perp_dot(ac).abs() < 1e-9 {
                        continue;
                    }
                    let c = Circle::on_three(p[i], p[j], p[k]);
                    if holds_all(&c) {
                        best = best.min(c.radius);
                    }
                }
            }
        }
        best
    }

    #[test]
    fn welzl_finds_the_smallest_circle_that_holds_every_point() {
        let mut r = SplitMix64::new(11);
        for round in 0..3000 {
            let n = 1 + r.below(9);
            // Coarse coordinates give repeats and collinear runs.
            let grid = if round % 3 == 0 { 2.0 } else { 1000.0 };
            let p: Vec<DVec2> = (0..n)
                .map(|_| {
                    DVec2::new(
                        (r.unit() * 8.0 * grid).round() / grid,
                        (r.unit() * 8.0 * grid).round() / grid,
                    )
                })
                .collect();
            let c = Circle::enclosing(&p).unwrap();
            for q in &p {
                assert!(
                    (*q - c.center).length() <= c.radius * (1.0 + 1e-9) + 1e-12,
                    "{p:?} {c:?}"
                );
            }
            let want = brute_force(&p);
            assert!(
                (c.radius - want).abs() <= 1e-9 * want.max(1.0),
                "{p:?}: {c:?}, want r = {want}"
            );
        }
        assert_eq!(Circle::enclosing(&[]), None);
    }

    #[test]
    fn welzl_is_deterministic_and_exact_on_a_square() {
        let sq = [DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y];
        let c = Circle::enclosing(&sq).unwrap();
        assert!((c.center - DVec2::splat(0.5)).length() < 1e-12);
        assert!((c.radius - 0.5f64.sqrt()).abs() < 1e-12);
        assert_eq!(Circle::enclosing(&sq), Some(c));
    }

    #[test]
    fn a_solid_disc_is_hit_from_inside_and_touching_counts() {
        let c = Circle {
            center: DVec2::ZERO,
            radius: 1.0,
        };
        let through = Ray::new(DVec2::new(-3.0, 0.0), DVec2::X);
        assert_eq!(through.hit_circle(&c, f64::INFINITY), Some((2.0, 4.0)));
        let inside = Ray::new(DVec2::ZERO, DVec2::X);
        assert_eq!(inside.hit_circle(&c, f64::INFINITY), Some((0.0, 1.0)));
        let touching = Ray::new(DVec2::new(-3.0, 1.0), DVec2::X);
        assert_eq!(touching.hit_circle(&c, f64::INFINITY), Some((3.0, 3.0)));
        let above = Ray::new(DVec2::new(-3.0, 1.5), DVec2::X);
        assert_eq!(above.hit_circle(&c, f64::INFINITY), None);
        let behind = Ray::new(DVec2::new(3.0, 0.0), DVec2::X);
        assert_eq!(behind.hit_circle(&c, f64::INFINITY), None);
        assert_eq!(through.hit_circle(&c, 1.5), None);
    }

    /// The disc test agrees with sampling the ray densely.
    #[test]
    fn the_disc_test_agrees_with_points_along_the_ray() {
        let mut r = SplitMix64::new(3);
        for _ in 0..2000 {
            let c = Circle {
                center: DVec2::new(r.unit() * 4.0 - 2.0, r.unit() * 4.0 - 2.0),
                radius: 0.2 + r.unit(),
            };
            let ray = Ray::new(
                DVec2::new(r.unit() * 8.0 - 4.0, r.unit() * 8.0 - 4.0),
                DVec2::new(r.unit() * 2.0 - 1.0, r.unit() * 2.0 - 1.0),
            );
            let got = ray.hit_circle(&c, 10.0);
            let inside = |t: f64| (ray.at(t) - c.center).length() <= c.radius;
            let samples: Vec<f64> = (0..=4000)
                .map(|k| k as f64 * 10.0 / 4000.0)
                .filter(|&t| inside(t))
                .collect();
            match got {
                Some((t0, t1)) => {
                    // Each end is on the circle, or is where the ray starts or ends.
                    let on = |t: f64| ((ray.at(t) - c.center).length() - c.radius).abs() < 1e-9;
                    assert!(on(t0) || (t0 == 0.0 && inside(0.0)), "{ray:?} {c:?} {t0}");
                    assert!(on(t1) || (t1 == 10.0 && inside(10.0)), "{ray:?} {c:?} {t1}");
                    for t in samples {
                        assert!(t >= t0 - 1e-9 && t <= t1 + 1e-9);
                    }
                }
                None => assert!(samples.is_empty(), "{ray:?} {c:?}"),
            }
        }
    }
}
