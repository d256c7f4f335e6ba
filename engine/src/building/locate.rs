//! Point location and box queries over the plan triangles of cells, one layer per storey (or
//! per z-slice of a grid): a uniform grid of bins over the layer's extent, each listing the
//! triangles whose bounding boxes reach into it.
//!
//! A layer spans `[z0, z1)` in height. Points not in any triangle of their layer belong to the
//! layer's outdoors cell, if it has one.

use glam::Vec2;

use super::cells::CellId;

/// Relative tolerance of point-in-triangle tests.
const EPS: f32 = 1e-5;

/// The triangles of one storey (or grid slice) and their bins.
#[derive(Clone, Debug)]
pub(crate) struct Layer {
    /// Bottom of the layer.
    pub z0: f32,
    /// Top of the layer (exclusive).
    pub z1: f32,
    /// The cell of everything in the layer's height range that no triangle covers.
    pub outdoors: Option<CellId>,
    /// Counter-clockwise plan triangles with their cells.
    tris: Vec<([Vec2; 3], CellId)>,
    /// Minimum corner of the binned extent.
    min: Vec2,
    /// Maximum corner of the binned extent.
    max: Vec2,
    /// Bins per axis.
    n: [usize; 2],
    /// Start of each bin's list in `items` (length `nx·ny + 1`).
    starts: Vec<u32>,
    /// Triangle indices, bin by bin.
    items: Vec<u32>,
    /// The lowest cell id the triangles name, and how many ids from it they span.
    cell_ids: (u32, u32),
}

fn orient(a: Vec2, b: Vec2, c: Vec2) -> f32 {
    (b - a).perp_dot(c - a)
}

fn contains(t: &[Vec2; 3], p: Vec2) -> bool {
    (0..3).all(|i| {
        let (a, b) = (t[i], t[(i + 1) % 3]);
        let len = (b - a).length();
        orient(a, b, p) >= -EPS * len * len.max(1.0)
    })
}

/// Whether triangle `t` and the rectangle `[min, max]` share a point (separating axes).
fn touches(t: &[Vec2; 3], min: Vec2, max: Vec2) -> bool {
    let tmin = t[0].min(t[1]).min(t[2]);
    let tmax = t[0].max(t[1]).max(t[2]);
    if tmin.x > max.x || tmin.y > max.y || tmax.x < min.x || tmax.y < min.y {
        return false;
    }
    let corners = [min, Vec2::new(max.x, min.y), max, Vec2::new(min.x, max.y)];
    for i in 0..3 {
        let (a, b) = (t[i], t[(i + 1) % 3]);
        let e = b - a;
        let n = Vec2::new(e.y, -e.x);
        let tol = EPS * e.length() * e.length().max(1.0);
        // The triangle lies on the non-positive side of each edge's outward normal.
        if corners.iter().all(|&c| n.dot(c - a) > tol) {
            return false;
        }
    }
    true
}

impl Layer {
    /// A layer over `tris` (any winding), binned over `[min, max]`.
    #[must_use]
    pub fn new(
        z0: f32,
        z1: f32,
        tris: Vec<([Vec2; 3], CellId)>,
        outdoors: Option<CellId>,
        min: Vec2,
        max: Vec2,
    ) -> Self {
        let tris: Vec<([Vec2; 3], CellId)> = tris
            .into_iter()
            .map(|(t, c)| {
                if orient(t[0], t[1], t[2]) < 0.0 {
                    ([t[0], t[2], t[1]], c)
                } else {
                    (t, c)
                }
            })
            .collect();
        #[allow(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            clippy::cast_precision_loss
        )]
        let side = ((tris.len() as f32 / 2.0).sqrt().ceil() as usize).clamp(1, 256);
        let n = [side, side];
        let mut layer = Self {
            z0,
            z1,
            outdoors,
            tris,
            min,
            max,
            n,
            starts: Vec::new(),
            items: Vec::new(),
            cell_ids: (0, 0),
        };
        let (lo, hi) = layer
            .tris
            .iter()
            .fold((u32::MAX, 0), |(lo, hi), (_, c)| (lo.min(c.0), hi.max(c.0)));
        if lo <= hi {
            layer.cell_ids = (lo, hi - lo + 1);
        }
        let mut bins: Vec<Vec<u32>> = vec![Vec::new(); n[0] * n[1]];
        for (i, (t, _)) in layer.tris.iter().enumerate() {
            let lo = layer.bin(t[0].min(t[1]).min(t[2]));
            let hi = layer.bin(t[0].max(t[1]).max(t[2]));
            for y in lo[1]..=hi[1] {
                for x in lo[0]..=hi[0] {
                    bins[y * n[0] + x].push(u32::try_from(i).unwrap_or(u32::MAX));
                }
            }
        }
        let mut start = 0u32;
        for b in &bins {
            layer.starts.push(start);
            start += u32::try_from(b.len()).unwrap_or(0);
        }
        layer.starts.push(start);
        layer.items = bins.into_iter().flatten().collect();
        layer
    }

    /// The bin holding `p`, clamped to the extent.
    fn bin(&self, p: Vec2) -> [usize; 2] {
        let size = (self.max - self.min).max(Vec2::splat(1e-6));
        let f = (p - self.min) / size;
        #[allow(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            clippy::cast_precision_loss
        )]
        let idx = |v: f32, n: usize| -> usize {
            if v.is_nan() {
                return 0;
            }
            ((v * n as f32).floor().max(0.0) as usize).min(n - 1)
        };
        [idx(f.x, self.n[0]), idx(f.y, self.n[1])]
    }

    fn bin_items(&self, x: usize, y: usize) -> &[u32] {
        let k = y * self.n[0] + x;
        &self.items[self.starts[k] as usize..self.starts[k + 1] as usize]
    }

    /// The binned extent: the frame of a plan layer.
    #[must_use]
    pub fn extent(&self) -> (Vec2, Vec2) {
        (self.min, self.max)
    }

    /// Renumbers the cells the layer names through `map` (after another storey's cells were
    /// rebuilt and the later ids moved).
    pub fn renumber(&mut self, map: impl Fn(CellId) -> CellId) {
        for (_, c) in &mut self.tris {
            *c = map(*c);
        }
        self.outdoors = self.outdoors.map(&map);
        let (lo, hi) = self
            .tris
            .iter()
            .fold((u32::MAX, 0), |(lo, hi), (_, c)| (lo.min(c.0), hi.max(c.0)));
        self.cell_ids = if lo <= hi { (lo, hi - lo + 1) } else { (0, 0) };
    }

    /// Whether height `z` is in the layer (`[z0, z1)`).
    #[must_use]
    pub fn holds_z(&self, z: f32) -> bool {
        z >= self.z0 && z < self.z1
    }

    /// The cell of plan point `p`: the lowest cell id among the triangles holding it, else the
    /// outdoors cell.
    #[must_use]
    pub fn locate(&self, p: Vec2) -> Option<CellId> {
        let inside_extent = p.cmpge(self.min).all() && p.cmple(self.max).all();
        if inside_extent {
            let [x, y] = self.bin(p);
            let hit = self
                .bin_items(x, y)
                .iter()
                .map(|&i| &self.tris[i as usize])
                .filter(|(t, _)| contains(t, p))
                .map(|(_, c)| *c)
                .min();
            if hit.is_some() {
                return hit;
            }
        }
        self.outdoors
    }

    /// Adds the cells whose triangles touch the plan rectangle `[min, max]` (and the outdoors
    /// cell when the rectangle reaches beyond the triangulated extent).
    pub fn touching(&self, min: Vec2, max: Vec2, out: &mut Vec<CellId>) {
        let [x0, y0] = self.bin(min);
        let [x1, y1] = self.bin(max);
        // A cell found is not tested again (a large box meets most cells many times over).
        let (lo, span) = self.cell_ids;
        let words = (span as usize).div_ceil(64);
        let mut stack = [0u64; 8];
        let mut heap = Vec::new();
        let found: &mut [u64] = if words <= stack.len() {
            &mut stack[..words]
        } else {
            heap.resize(words, 0);
            &mut heap
        };
        for y in y0..=y1 {
            for x in x0..=x1 {
                for &i in self.bin_items(x, y) {
                    let (t, c) = &self.tris[i as usize];
                    let bit = (c.0 - lo) as usize;
                    if found[bit / 64] & (1 << (bit % 64)) != 0 {
                        continue;
                    }
                    if touches(t, min, max) {
                        found[bit / 64] |= 1 << (bit % 64);
                        out.push(*c);
                    }
                }
            }
        }
        if let Some(o) = self.outdoors {
            if min.cmplt(self.min).any() || max.cmpgt(self.max).any() {
                out.push(o);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangles_and_boxes() {
        let t = [Vec2::ZERO, Vec2::new(2.0, 0.0), Vec2::new(0.0, 2.0)];
        assert!(touches(&t, Vec2::new(0.9, 0.9), Vec2::new(1.5, 1.5)));
        assert!(!touches(&t, Vec2::new(1.1, 1.1), Vec2::new(1.5, 1.5)));
        assert!(touches(&t, Vec2::new(-1.0, -1.0), Vec2::new(0.0, 0.0)));
        let layer = Layer::new(
            0.0,
            3.0,
            vec![
                (t, CellId(4)),
                ([t[1], Vec2::new(2.0, 2.0), t[2]], CellId(2)),
            ],
            Some(CellId(9)),
            Vec2::ZERO,
            Vec2::splat(2.0),
        );
        assert_eq!(layer.locate(Vec2::new(0.5, 0.5)), Some(CellId(4)));
        assert_eq!(layer.locate(Vec2::new(1.5, 1.5)), Some(CellId(2)));
        // On the shared edge: the lower id.
        assert_eq!(layer.locate(Vec2::new(1.0, 1.0)), Some(CellId(2)));
        assert_eq!(layer.locate(Vec2::new(5.0, 1.0)), Some(CellId(9)));
        let mut v = Vec::new();
        layer.touching(Vec2::new(1.8, 1.8), Vec2::new(3.0, 3.0), &mut v);
        assert_eq!(v, vec![CellId(2), CellId(9)]);
    }
}
