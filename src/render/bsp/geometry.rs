//! The geometry BSP frames draw: the convex region each node owns, its
//! splitting line clipped to it, and the eye's screen strip.

use super::super::display::{Anchor, Pt};
use crate::bsp::{BspTree, FragId};
use crate::geom::{orient, Aabb, DVec2, Segment};

/// Clips a convex, counter-clockwise polygon to one side of the line a→b
/// (`sign` = 1: the front, left side; -1: the back).
pub fn clip(poly: &[DVec2], a: DVec2, b: DVec2, sign: f64) -> Vec<DVec2> {
    let mut out = Vec::with_capacity(poly.len() + 1);
    clip_into(poly, a, b, sign, &mut out);
    out
}

/// [`clip`], appending to `out`.
fn clip_into(poly: &[DVec2], a: DVec2, b: DVec2, sign: f64, out: &mut Vec<DVec2>) {
    for i in 0..poly.len() {
        let p = poly[i];
        let q = poly[(i + 1) % poly.len()];
        let fp = sign * orient(a, b, p);
        let fq = sign * orient(a, b, q);
        if fp >= 0.0 {
            out.push(p);
        }
        if (fp >= 0.0) != (fq >= 0.0) {
            let t = fp / (fp - fq);
            out.push(p + (q - p) * t);
        }
    }
}

/// The region each node owns, clipped to the view: every polygon in one
/// buffer, for a tree of thousands of nodes.
#[derive(Clone, Debug, Default)]
pub struct Regions {
    pts: Vec<DVec2>,
    /// Each node's polygon: where it starts in `pts`, and its length.
    span: Vec<(u32, u32)>,
}

impl Regions {
    /// Node `i`'s region (empty for a node outside the tree).
    pub fn get(&self, i: usize) -> &[DVec2] {
        let (s, n) = self.span[i];
        &self.pts[s as usize..(s + n) as usize]
    }

    /// Every node's region, in node order.
    pub fn iter(&self) -> impl Iterator<Item = &[DVec2]> + '_ {
        (0..self.span.len()).map(|i| self.get(i))
    }
}

/// The part of the infinite line through `s` inside a convex CCW polygon.
pub fn line_in(poly: &[DVec2], s: &Segment) -> Option<(DVec2, DVec2)> {
    let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
    for i in 0..poly.len() {
        let p = poly[i];
        let q = poly[(i + 1) % poly.len()];
        let fa = orient(p, q, s.a);
        let fb = orient(p, q, s.b);
        let d = fb - fa;
        if d.abs() < 1e-300 {
            if fa < 0.0 {
                return None;
            }
        } else if d > 0.0 {
            t0 = t0.max(-fa / d);
        } else {
            t1 = t1.min(-fa / d);
        }
    }
    (poly.len() >= 3 && t0 < t1).then(|| (s.a + (s.b - s.a) * t0, s.a + (s.b - s.a) * t1))
}

/// The region each node owns: the world box cut by its ancestors' lines.
pub fn regions(tree: &BspTree, world: &Aabb) -> Regions {
    let mut out = Regions {
        pts: Vec::with_capacity(tree.nodes.len() * 5),
        span: vec![(0, 0); tree.nodes.len()],
    };
    let Some(root) = tree.root else { return out };
    out.pts.extend(world.corners());
    out.span[root.0 as usize] = (0, 4);
    // Each node's polygon is clipped from its parent's, which is already in
    // `pts`: a node's own range is copied out to clip it into its children.
    let mut stack = vec![root];
    let mut poly = Vec::new();
    while let Some(id) = stack.pop() {
        let (s, n) = out.span[id.0 as usize];
        poly.clear();
        poly.extend_from_slice(&out.pts[s as usize..(s + n) as usize]);
        let line = tree.line(id);
        let node = tree.node(id);
        for (child, sign) in [(node.front, 1.0), (node.back, -1.0)] {
            if let Some(c) = child {
                let start = out.pts.len();
                clip_into(&poly, line.a, line.b, sign, &mut out.pts);
                out.span[c.0 as usize] = (start as u32, (out.pts.len() - start) as u32);
                stack.push(c);
            }
        }
    }
    out
}

/// Whether the direction `u` from `eye` passes through segment `s`.
pub(super) fn covers(s: &Segment, eye: DVec2, u: DVec2) -> bool {
    let (a, b) = (s.a - eye, s.b - eye);
    let w = a.perp_dot(b);
    if w == 0.0 {
        return false;
    }
    a.perp_dot(u) * w >= 0.0 && u.perp_dot(b) * w >= 0.0
}

/// The directions, one per column of the screen strip, from left to right.
/// The strip sweeps clockwise around the eye and leaves out the widest
/// direction in which nothing is seen.
pub fn strip_angles(segments: &[Segment], eye: DVec2, columns: usize) -> Vec<f64> {
    const SAMPLES: usize = 720;
    let step = std::f64::consts::TAU / SAMPLES as f64;
    let seen = &seen_samples(segments, eye, SAMPLES);
    // The longest circular run of unseen samples.
    let (mut best_len, mut best_end) = (0usize, 0usize);
    let mut run = 0;
    for k in 0..2 * SAMPLES {
        if seen[k % SAMPLES] {
            run = 0;
        } else {
            run += 1;
            if run > best_len && run <= SAMPLES {
                best_len = run;
                best_end = k % SAMPLES;
            }
        }
    }
    let (start, span) = if best_len == 0 || best_len >= SAMPLES {
        (0.0, std::f64::consts::TAU)
    } else {
        // Keep a little of the empty run on each side as a margin.
        let margin = (best_len / 8).min(6);
        let gap = best_len - 2 * margin;
        // What is seen starts (counter-clockwise) just after the gap.
        let seen_start = (best_end + 1) as f64 * step - margin as f64 * step;
        (seen_start, std::f64::consts::TAU - gap as f64 * step)
    };
    // Left to right is clockwise: start at the far counter-clockwise end.
    (0..columns)
        .map(|i| start + span - (i as f64 + 0.5) / columns as f64 * span)
        .collect()
}

/// What the strip's columns hold once `painted` is painted: the last
/// fragment painted in each, the first, and how many were.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StripColumns {
    pub last: Vec<Option<FragId>>,
    pub first: Vec<Option<FragId>>,
    pub count: Vec<u32>,
}

/// The eye's strip, painted one fragment at a time and unpainted in reverse,
/// so that the next or the previous frame changes only one fragment's
/// columns. Each fragment tests only the columns near its angular extent;
/// the test itself is exact.
#[derive(Clone, Debug, Default)]
pub struct Strip {
    pub eye: DVec2,
    /// Each column's direction, as a unit vector.
    dirs: Vec<DVec2>,
    pub columns: StripColumns,
    start: f64,
    span: f64,
    painted: Vec<FragId>,
    /// Per painted fragment, where its changes begin in `log`.
    marks: Vec<usize>,
    /// (column, the last fragment before, whether this one became the first).
    log: Vec<(u32, Option<FragId>, bool)>,
}

impl Strip {
    /// An unpainted strip with columns at `angles` (as made by [`strip_angles`]).
    pub fn new(eye: DVec2, angles: Vec<f64>) -> Strip {
        let mut s = Strip::default();
        s.renew(eye, &angles);
        s
    }

    /// Makes this strip [`Strip::new`]`(eye, angles)`, keeping its buffers:
    /// a dragged eye renews its strip at every move.
    pub fn renew(&mut self, eye: DVec2, angles: &[f64]) {
        use std::f64::consts::TAU;
        let n = angles.len();
        // angles[i] = start + span - (i + 0.5) / n * span
        self.span = if n > 1 {
            (angles[0] - angles[n - 1]) * n as f64 / (n as f64 - 1.0)
        } else {
            TAU
        };
        self.start = if n > 0 {
            angles[n - 1] - 0.5 / n as f64 * self.span
        } else {
            0.0
        };
        self.eye = eye;
        self.dirs.clear();
        self.dirs.extend(angles.iter().map(|&a| DVec2::new(a.cos(), a.sin())));
        let cols = &mut self.columns;
        for v in [&mut cols.last, &mut cols.first] {
            v.clear();
            v.resize(n, None);
        }
        cols.count.clear();
        cols.count.resize(n, 0);
        self.painted.clear();
        self.marks.clear();
        self.log.clear();
    }

    /// The directions the strip sweeps, as angles (radians, counter-
    /// clockwise from +x): its right end, and the left end's angle beyond
    /// it. The left of the strip looks along `right + span`, clockwise to
    /// its right end.
    pub fn fan(&self) -> (f64, f64) {
        (self.start, self.span)
    }

    /// The fragments painted so far, in order.
    pub fn painted(&self) -> &[FragId] {
        &self.painted
    }

    /// Paints `painted` exactly: unpaints back to what it shares with what is
    /// painted now, then paints the rest.
    pub fn sync(&mut self, tree: &BspTree, painted: &[FragId]) {
        let same = self.painted.iter().zip(painted).take_while(|(a, b)| a == b).count();
        while self.painted.len() > same {
            self.unpaint();
        }
        for &f in &painted[same..] {
            self.paint(tree, f);
        }
    }

    /// Paints fragment `f` over the columns it covers.
    pub fn paint(&mut self, tree: &BspTree, f: FragId) {
        use std::f64::consts::{PI, TAU};
        self.marks.push(self.log.len());
        self.painted.push(f);
        let n = self.dirs.len();
        if n == 0 {
            return;
        }
        let (eye, start, span) = (self.eye, self.start, self.span);
        let column = |p: DVec2| {
            let d = p - eye;
            let phi = (fast_atan2(d.y, d.x) - start).rem_euclid(TAU);
            ((span - phi) / span * n as f64 - 0.5, phi)
        };
        let seg = tree.frag(f).seg;
        let ((ca, pa), (cb, pb)) = (column(seg.a), column(seg.b));
        let (lo, hi) = (ca.min(cb).floor() as i64 - 1, ca.max(cb).ceil() as i64 + 1);
        let (dirs, out, log) = (&self.dirs, &mut self.columns, &mut self.log);
        let mut visit = |c: usize| {
            if covers(&seg, eye, dirs[c]) {
                let first = out.first[c].is_none();
                log.push((c as u32, out.last[c], first));
                out.last[c] = Some(f);
                if first {
                    out.first[c] = Some(f);
                }
                out.count[c] += 1;
            }
        };
        if (pa - pb).abs() <= PI {
            for c in lo.max(0)..=hi.min(n as i64 - 1) {
                visit(c as usize);
            }
        } else {
            // The short arc crosses the strip's start: the columns outside.
            for c in (0..=lo.min(n as i64 - 1) + 2).chain((hi - 2).max(0)..n as i64) {
                if c >= 0 && (c as usize) < n {
                    visit(c as usize);
                }
            }
        }
    }

    /// Takes the last painted fragment off again.
    pub fn unpaint(&mut self) {
        let (Some(mark), Some(_)) = (self.marks.pop(), self.painted.pop()) else {
            return;
        };
        for (c, last, first) in self.log.drain(mark..).rev() {
            let c = c as usize;
            self.columns.last[c] = last;
            if first {
                self.columns.first[c] = None;
            }
            self.columns.count[c] -= 1;
        }
    }
}

/// Paints `painted`, in order, onto the columns at `angles` (as made by
/// [`strip_angles`]).
pub fn strip_columns(tree: &BspTree, eye: DVec2, painted: &[FragId], angles: &[f64]) -> StripColumns {
    let mut s = Strip::new(eye, angles.to_vec());
    s.sync(tree, painted);
    s.columns
}

/// Which painted fragment each column of the strip shows. Back to front,
/// later fragments paint over earlier ones; front to back, a column once
/// covered keeps its first fragment.
pub fn strip_owners(
    tree: &BspTree,
    eye: DVec2,
    painted: &[FragId],
    later_wins: bool,
    angles: &[f64],
) -> Vec<Option<FragId>> {
    let c = strip_columns(tree, eye, painted, angles);
    if later_wins {
        c.last
    } else {
        c.first
    }
}

pub(super) fn seg_spots(a: Pt, b: Pt, m: Pt) -> Vec<(Pt, Anchor)> {
    let d = (b - a).normalize_or_zero();
    let nrm = Pt::new(-d.y, d.x);
    let off = 5.0 + 0.5 * (nrm.x.abs() * m.x + nrm.y.abs() * m.y);
    let mut v = Vec::new();
    for t in [0.5f32, 0.3, 0.7, 0.15, 0.85] {
        let p = a + (b - a) * t;
        v.push((p + nrm * off, Anchor::Center));
        v.push((p - nrm * off, Anchor::Center));
    }
    v
}

/// Which of `samples` directions around the eye, evenly spaced from angle
/// 0, pass through some segment.
/// `y.atan2(x)` to within 1e-5 radians, at a fraction of its cost.
///
/// The strip only uses it to find the run of columns or samples a segment
/// may cover; each run is padded by a whole column (at least 0.004 rad) and
/// its ends are tested exactly, so the error never changes what is seen.
pub(super) fn fast_atan2(y: f64, x: f64) -> f64 {
    use std::f64::consts::{FRAC_PI_2, PI};
    let (ax, ay) = (x.abs(), y.abs());
    if ax == 0.0 && ay == 0.0 {
        return if x.is_sign_negative() {
            PI.copysign(y)
        } else {
            0.0_f64.copysign(y)
        };
    }
    let (z, swap) = if ay > ax { (ax / ay, true) } else { (ay / ax, false) };
    let z2 = z * z;
    // A minimax polynomial for atan on [0, 1].
    let mut a = z
        * (0.999_977_26
            + z2 * (-0.332_623_47
                + z2 * (0.193_543_46 + z2 * (-0.116_432_87 + z2 * (0.052_653_32 - z2 * 0.011_721_20)))));
    if swap {
        a = FRAC_PI_2 - a;
    }
    if x < 0.0 {
        a = PI - a;
    }
    a.copysign(y)
}

fn seen_samples(segments: &[Segment], eye: DVec2, samples: usize) -> Vec<bool> {
    let step = std::f64::consts::TAU / samples as f64;
    let dirs: Vec<DVec2> = (0..samples)
        .map(|k| {
            let th = k as f64 * step;
            DVec2::new(th.cos(), th.sin())
        })
        .collect();
    // Each segment covers a run of samples, less than half the circle: the
    // run's inside is marked at once (a difference array), and the samples
    // near its ends are tested exactly, so the result is that of testing
    // every sample against every segment.
    let mut depth = vec![0i32; samples + 1];
    let mut seen = vec![false; samples];
    for s in segments {
        let (a, b) = (s.a - eye, s.b - eye);
        let w = a.perp_dot(b);
        if w == 0.0 || !w.is_finite() {
            continue;
        }
        // Counter-clockwise from `from` to `to`.
        let (from, to) = if w > 0.0 { (a, b) } else { (b, a) };
        let at_from = fast_atan2(from.y, from.x);
        let lo = at_from.rem_euclid(std::f64::consts::TAU) / step;
        let len = (fast_atan2(to.y, to.x) - at_from).rem_euclid(std::f64::consts::TAU) / step;
        let (k0, k1) = (lo.floor() as i64 - 1, (lo + len).ceil() as i64 + 1);
        let at = |k: i64| k.rem_euclid(samples as i64) as usize;
        if k1 - k0 <= 6 {
            for k in k0..=k1 {
                let i = at(k);
                seen[i] = seen[i] || covers(s, eye, dirs[i]);
            }
            continue;
        }
        for k in (k0..k0 + 3).chain(k1 - 2..=k1) {
            let i = at(k);
            seen[i] = seen[i] || covers(s, eye, dirs[i]);
        }
        // The inside, k0 + 3 ..= k1 - 3, possibly wrapping.
        let (first, last) = (k0 + 3, k1 - 3);
        let (i, j) = (at(first), at(last));
        if i <= j {
            depth[i] += 1;
            depth[j + 1] -= 1;
        } else {
            depth[i] += 1;
            depth[samples] -= 1;
            depth[0] += 1;
            depth[j + 1] -= 1;
        }
    }
    let mut d = 0;
    for (k, seen) in seen.iter_mut().enumerate() {
        d += depth[k];
        *seen = *seen || d > 0;
    }
    seen
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_atan2_is_within_its_bound_everywhere() {
        let mut worst = 0.0f64;
        let (n, mut seed) = (200_000, 0x9e37_79b9_7f4a_7c15u64);
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for k in 0..n {
            let th = k as f64 / n as f64 * std::f64::consts::TAU;
            let r = 10f64.powf(next() * 12.0);
            for (y, x) in [(th.sin() * r, th.cos() * r), (next() * r, next())] {
                worst = worst.max((fast_atan2(y, x) - y.atan2(x)).abs());
            }
        }
        for (y, x) in [
            (0.0, 0.0),
            (-0.0, 0.0),
            (0.0, -0.0),
            (-0.0, -0.0),
            (0.0, -1.0),
            (-0.0, -1.0),
            (1.0, 0.0),
            (-1.0, 0.0),
        ] {
            let (f, e): (f64, f64) = (fast_atan2(y, x), y.atan2(x));
            assert!(
                (f - e).abs() < 1e-5 && f.is_sign_negative() == e.is_sign_negative(),
                "({y}, {x}): {f} vs {e}"
            );
        }
        assert!(worst < 1e-5, "worst error {worst}");
    }

    /// The directions seen, testing every direction against every segment.
    fn seen_brute(segments: &[Segment], eye: DVec2, samples: usize) -> Vec<bool> {
        let step = std::f64::consts::TAU / samples as f64;
        (0..samples)
            .map(|k| {
                let th = k as f64 * step;
                let u = DVec2::new(th.cos(), th.sin());
                segments.iter().any(|s| covers(s, eye, u))
            })
            .collect()
    }

    #[test]
    fn seen_directions_agree_with_testing_every_direction() {
        let mut r = crate::rng::SplitMix64::new(5);
        for case in 0..300 {
            let n = 1 + r.below(40);
            let scale = [0.01, 1.0, 30.0, 1e6][case % 4];
            let eye = DVec2::new(r.unit(), r.unit()) * scale;
            let segs: Vec<Segment> = (0..n)
                .map(|_| {
                    let a = DVec2::new(r.unit() * 2.0 - 1.0, r.unit() * 2.0 - 1.0) * scale * 3.0;
                    // Some segments end exactly on a sample direction.
                    let b = if r.below(4) == 0 {
                        eye + DVec2::new(1.0, 0.0) * scale
                    } else {
                        DVec2::new(r.unit() * 2.0 - 1.0, r.unit() * 2.0 - 1.0) * scale * 3.0
                    };
                    Segment::new(a, b)
                })
                .collect();
            for samples in [720, 37] {
                assert_eq!(
                    seen_samples(&segs, eye, samples),
                    seen_brute(&segs, eye, samples),
                    "case {case}, {samples} samples"
                );
            }
        }
    }
}
