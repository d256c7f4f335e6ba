//! Plane geometry in `f64` for floor-plan processing: segment tests, rectangles and a sorted
//! point index. Plans arrive in `f32` metres; working in `f64` keeps junction tests exact to
//! far below the tolerances used (1 mm for statements, 10 µm for computed points).

use glam::{DVec2, Vec2};

use super::plan::Rect;

/// Points closer than this (metres) are one point once they are computed (intersections).
pub(crate) const EPS_POINT: f64 = 1e-5;
/// Plan statements closer than this (metres) are taken to touch (1 mm).
pub(crate) const EPS_PLAN: f64 = 1e-3;

/// The z component of the cross product.
#[must_use]
pub(crate) fn cross(a: DVec2, b: DVec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// The left-hand perpendicular (rotated +90°).
#[must_use]
pub(crate) fn perp(d: DVec2) -> DVec2 {
    DVec2::new(-d.y, d.x)
}

/// `v` as `f64`.
#[must_use]
pub(crate) fn d2(v: Vec2) -> DVec2 {
    DVec2::new(f64::from(v.x), f64::from(v.y))
}

/// Distance along `a → b` of the projection of `p` (in metres from `a`), and the perpendicular
/// distance of `p` from the line. `a != b` is assumed; a zero-length segment gives `(0, |p−a|)`.
#[must_use]
pub(crate) fn project(p: DVec2, a: DVec2, b: DVec2) -> (f64, f64) {
    let ab = b - a;
    let len = ab.length();
    if len <= 0.0 {
        return (0.0, (p - a).length());
    }
    let d = ab / len;
    let ap = p - a;
    (ap.dot(d), cross(d, ap).abs())
}

/// The point where segments `a b` and `c d` cross, when they cross at a single point farther
/// than `eps` (metres, along each) from all four ends.
#[must_use]
pub(crate) fn proper_crossing(a: DVec2, b: DVec2, c: DVec2, d: DVec2, eps: f64) -> Option<DVec2> {
    let r = b - a;
    let s = d - c;
    let (lr, ls) = (r.length(), s.length());
    let denom = cross(r, s);
    if lr <= 0.0 || ls <= 0.0 || denom.abs() <= 1e-12 * lr * ls {
        return None;
    }
    let t = cross(c - a, s) / denom;
    let u = cross(c - a, r) / denom;
    let inside = |f: f64, len: f64| f * len > eps && (1.0 - f) * len > eps;
    (inside(t, lr) && inside(u, ls)).then(|| a + r * t)
}

/// Whether segments `a b` and `c d` lie on one line (within `eps`) and share more than `eps`
/// of their length.
#[must_use]
pub(crate) fn collinear_overlap(a: DVec2, b: DVec2, c: DVec2, d: DVec2, eps: f64) -> bool {
    let len = (b - a).length();
    if len <= 0.0 {
        return false;
    }
    let (tc, dc) = project(c, a, b);
    let (td, dd) = project(d, a, b);
    if dc > eps || dd > eps {
        return false;
    }
    let (lo, hi) = (tc.min(td), tc.max(td));
    hi.min(len) - lo.max(0.0) > eps
}

/// An axis-aligned rectangle in `f64`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PRect {
    /// Minimum corner.
    pub min: DVec2,
    /// Maximum corner.
    pub max: DVec2,
}

impl PRect {
    /// The rectangle of a plan statement, corners sorted.
    #[must_use]
    pub fn of(r: &Rect) -> Self {
        let (a, b) = (d2(r.min), d2(r.max));
        Self {
            min: a.min(b),
            max: a.max(b),
        }
    }

    /// The rectangle spanning two corners, in any order.
    #[must_use]
    pub fn from_corners(a: DVec2, b: DVec2) -> Self {
        Self {
            min: a.min(b),
            max: a.max(b),
        }
    }

    /// Whether `p` lies inside or on the boundary (grown by `eps`).
    #[must_use]
    pub fn contains(&self, p: DVec2, eps: f64) -> bool {
        p.x >= self.min.x - eps
            && p.x <= self.max.x + eps
            && p.y >= self.min.y - eps
            && p.y <= self.max.y + eps
    }

    /// Whether the interiors overlap by more than `eps` on both axes.
    #[must_use]
    pub fn overlaps(&self, o: &Self, eps: f64) -> bool {
        self.min.x + eps < o.max.x
            && o.min.x + eps < self.max.x
            && self.min.y + eps < o.max.y
            && o.min.y + eps < self.max.y
    }

    /// Whether the segment `a`–`b` passes through the interior shrunk by `eps` (a segment
    /// along an edge or ending on it does not).
    #[must_use]
    pub fn crossed_by(&self, a: DVec2, b: DVec2, eps: f64) -> bool {
        let (lo, hi) = (self.min + DVec2::splat(eps), self.max - DVec2::splat(eps));
        if lo.x >= hi.x || lo.y >= hi.y {
            return false;
        }
        // Liang–Barsky: clip the parameter range to the slab of each axis.
        let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
        let d = b - a;
        for (p, dp, l, h) in [(a.x, d.x, lo.x, hi.x), (a.y, d.y, lo.y, hi.y)] {
            if dp.abs() < 1e-12 {
                if p <= l || p >= h {
                    return false;
                }
                continue;
            }
            let (mut u, mut v) = ((l - p) / dp, (h - p) / dp);
            if u > v {
                std::mem::swap(&mut u, &mut v);
            }
            t0 = t0.max(u);
            t1 = t1.min(v);
        }
        (t1 - t0) * d.length() > eps
    }

    /// The centre.
    #[must_use]
    pub fn center(&self) -> DVec2 {
        (self.min + self.max) * 0.5
    }

    /// The four corners, counter-clockwise from the minimum.
    #[must_use]
    pub fn corners(&self) -> [DVec2; 4] {
        [
            self.min,
            DVec2::new(self.max.x, self.min.y),
            self.max,
            DVec2::new(self.min.x, self.max.y),
        ]
    }

    /// The four edges, counter-clockwise.
    #[must_use]
    pub fn edges(&self) -> [(DVec2, DVec2); 4] {
        let c = self.corners();
        [(c[0], c[1]), (c[1], c[2]), (c[2], c[3]), (c[3], c[0])]
    }
}

/// Whether the union of `rects` covers all of `r` (up to `eps` slivers), by coordinate
/// compression over the rectangles' edges.
#[must_use]
pub(crate) fn rect_covered(r: &PRect, rects: &[PRect], eps: f64) -> bool {
    let mut xs = vec![r.min.x, r.max.x];
    let mut ys = vec![r.min.y, r.max.y];
    for o in rects {
        for x in [o.min.x, o.max.x] {
            if x > r.min.x && x < r.max.x {
                xs.push(x);
            }
        }
        for y in [o.min.y, o.max.y] {
            if y > r.min.y && y < r.max.y {
                ys.push(y);
            }
        }
    }
    xs.sort_by(f64::total_cmp);
    ys.sort_by(f64::total_cmp);
    for wx in xs.windows(2) {
        if wx[1] - wx[0] <= eps {
            continue;
        }
        for wy in ys.windows(2) {
            if wy[1] - wy[0] <= eps {
                continue;
            }
            let c = DVec2::new((wx[0] + wx[1]) * 0.5, (wy[0] + wy[1]) * 0.5);
            if !rects.iter().any(|o| o.contains(c, 0.0)) {
                return false;
            }
        }
    }
    true
}

/// Points sorted by x for box queries (`O(log n + k)` per query along x).
pub(crate) struct SortedPoints {
    /// `(x, index)` sorted by x, then by index.
    order: Vec<(f64, usize)>,
}

impl SortedPoints {
    /// Index `points`.
    #[must_use]
    pub fn new(points: &[DVec2]) -> Self {
        let mut order: Vec<(f64, usize)> =
            points.iter().enumerate().map(|(i, p)| (p.x, i)).collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        Self { order }
    }

    /// Indices of the points with `x` in `[x0, x1]` (the caller filters on y), in x order.
    pub fn in_x_range(&self, x0: f64, x1: f64) -> impl Iterator<Item = usize> + '_ {
        let start = self.order.partition_point(|e| e.0 < x0);
        self.order[start..]
            .iter()
            .take_while(move |e| e.0 <= x1)
            .map(|e| e.1)
    }
}

/// Pairs `(i, j)`, `i < j`, of segments whose bounding boxes (grown by `pad`) overlap, in
/// ascending order — a sweep along x, so plans of thousands of segments stay cheap.
#[must_use]
pub(crate) fn candidate_pairs(segs: &[(DVec2, DVec2)], pad: f64) -> Vec<(usize, usize)> {
    let boxes: Vec<PRect> = segs
        .iter()
        .map(|&(a, b)| {
            let r = PRect::from_corners(a, b);
            PRect {
                min: r.min - DVec2::splat(pad),
                max: r.max + DVec2::splat(pad),
            }
        })
        .collect();
    let mut order: Vec<usize> = (0..segs.len()).collect();
    order.sort_by(|&a, &b| boxes[a].min.x.total_cmp(&boxes[b].min.x).then(a.cmp(&b)));
    let mut pairs = Vec::new();
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if boxes[j].min.x > boxes[i].max.x {
                break;
            }
            if boxes[j].min.y <= boxes[i].max.y && boxes[i].min.y <= boxes[j].max.y {
                pairs.push((i.min(j), i.max(j)));
            }
        }
    }
    pairs.sort_unstable();
    pairs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crossings_exclude_touching_ends() {
        let o = DVec2::ZERO;
        let x = DVec2::new(2.0, 0.0);
        let p = proper_crossing(o, x, DVec2::new(1.0, -1.0), DVec2::new(1.0, 1.0), 1e-3);
        assert_eq!(p, Some(DVec2::new(1.0, 0.0)));
        // A T: the second segment ends on the first.
        assert!(proper_crossing(o, x, DVec2::new(1.0, 0.0), DVec2::new(1.0, 1.0), 1e-3).is_none());
        assert!(collinear_overlap(
            o,
            x,
            DVec2::new(1.0, 0.0),
            DVec2::new(3.0, 0.0),
            1e-3
        ));
        assert!(!collinear_overlap(
            o,
            x,
            DVec2::new(2.0, 0.0),
            DVec2::new(3.0, 0.0),
            1e-3
        ));
    }

    #[test]
    fn union_coverage() {
        let a = PRect::from_corners(DVec2::ZERO, DVec2::new(2.0, 1.0));
        let b = PRect::from_corners(DVec2::new(2.0, 0.0), DVec2::new(4.0, 1.0));
        let r = PRect::from_corners(DVec2::new(1.0, 0.2), DVec2::new(3.0, 0.8));
        assert!(rect_covered(&r, &[a, b], 1e-9));
        assert!(!rect_covered(&r, &[a], 1e-9));
    }

    #[test]
    fn candidate_pairs_find_overlapping_boxes_only() {
        let segs = [
            (DVec2::ZERO, DVec2::new(1.0, 0.0)),
            (DVec2::new(0.5, -1.0), DVec2::new(0.5, 1.0)),
            (DVec2::new(5.0, 0.0), DVec2::new(6.0, 0.0)),
        ];
        assert_eq!(candidate_pairs(&segs, 0.0), vec![(0, 1)]);
    }
}
