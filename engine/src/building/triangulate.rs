//! Constrained Delaunay triangulation of tagged plan segments with `spade`.
//!
//! spade accepts constraint edges that touch only at their ends, so the segments are first
//! made into a proper plane graph here, in source coordinates: every crossing point of two
//! segments is computed and added, every segment is split at every vertex lying on it
//! (within 10 µm), and duplicate pieces (a wall on a slab edge) are merged keeping the most
//! important tag. Vertices go in before constraints, and constraints through
//! `try_add_constraint` (which refuses rather than panics); tags are attached to spade's
//! undirected edge indices after the last constraint is in, since spade forgets edge data when
//! it splits an edge. A constraint spade still refuses is reported in [`Planar::failed`].
//! Which faces are "inside" is decided by the caller.

use std::collections::BTreeMap;

use glam::DVec2;
use spade::handles::FixedDirectedEdgeHandle;
use spade::{ConstrainedDelaunayTriangulation, InsertionError, Point2, Triangulation};

use super::planar::{candidate_pairs, project, proper_crossing, SortedPoints, EPS_POINT};

/// The triangulation type used for plans.
pub(crate) type Cdt = ConstrainedDelaunayTriangulation<Point2<f64>>;

/// What a constraint edge is. The derived order is the priority when pieces coincide
/// (smaller wins).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Tag {
    /// Part of an opening (index in the storey's openings).
    Opening(usize),
    /// Part of a wall centre line (index in the storey's walls).
    Wall(usize),
    /// Part of a slab or hole outline.
    Outline,
    /// The frame around the whole plan.
    Frame,
}

/// A plan segment with its tag.
#[derive(Clone, Copy, Debug)]
pub(crate) struct TaggedSeg {
    /// One end.
    pub a: DVec2,
    /// The other end.
    pub b: DVec2,
    /// What it is.
    pub tag: Tag,
}

/// A triangulated plan.
pub(crate) struct Planar {
    /// The triangulation.
    pub cdt: Cdt,
    /// The tag of each undirected edge (by spade's undirected edge index).
    pub tags: Vec<Option<Tag>>,
    /// Constraints spade refused (should not happen after splitting).
    pub failed: Vec<Tag>,
}

impl Planar {
    /// The tag of the edge under a directed edge handle.
    #[must_use]
    pub fn tag(&self, e: FixedDirectedEdgeHandle) -> Option<Tag> {
        self.tags.get(e.as_undirected().index()).copied().flatten()
    }
}

/// Spade refuses coordinates below ~1e-43 in magnitude (other than zero).
fn clean(v: f64) -> f64 {
    if v.abs() < 1e-30 {
        0.0
    } else {
        v
    }
}

/// Triangulates `segs` as constraints.
///
/// # Errors
/// A coordinate spade cannot take (validation keeps coordinates within ±1000 km, so this
/// means a bug upstream).
pub(crate) fn triangulate(segs: &[TaggedSeg]) -> Result<Planar, InsertionError> {
    let mut points: Vec<DVec2> = segs.iter().flat_map(|s| [s.a, s.b]).collect();
    let ends: Vec<(DVec2, DVec2)> = segs.iter().map(|s| (s.a, s.b)).collect();
    for (i, j) in candidate_pairs(&ends, EPS_POINT) {
        if let Some(x) = proper_crossing(segs[i].a, segs[i].b, segs[j].a, segs[j].b, EPS_POINT) {
            points.push(x);
        }
    }
    // Merge points closer than EPS_POINT (first one wins).
    let index = SortedPoints::new(&points);
    let mut vid = vec![usize::MAX; points.len()];
    let mut verts: Vec<DVec2> = Vec::new();
    for k in 0..points.len() {
        if vid[k] != usize::MAX {
            continue;
        }
        let p = points[k];
        let v = verts.len();
        verts.push(p);
        for j in index.in_x_range(p.x - EPS_POINT, p.x + EPS_POINT) {
            if vid[j] == usize::MAX && (points[j] - p).length() <= EPS_POINT {
                vid[j] = v;
            }
        }
    }
    // Split every segment at the vertices on it; merge coinciding pieces.
    let vindex = SortedPoints::new(&verts);
    let mut pieces: BTreeMap<(usize, usize), Tag> = BTreeMap::new();
    for (k, s) in segs.iter().enumerate() {
        let (va, vb) = (vid[2 * k], vid[2 * k + 1]);
        if va == vb {
            continue;
        }
        let (a, b) = (verts[va], verts[vb]);
        let len = (b - a).length();
        let (ylo, yhi) = (a.y.min(b.y) - EPS_POINT, a.y.max(b.y) + EPS_POINT);
        let mut on: Vec<(f64, usize)> = vindex
            .in_x_range(a.x.min(b.x) - EPS_POINT, a.x.max(b.x) + EPS_POINT)
            .filter(|&v| v != va && v != vb && verts[v].y >= ylo && verts[v].y <= yhi)
            .filter_map(|v| {
                let (t, dist) = project(verts[v], a, b);
                (dist <= EPS_POINT && t > EPS_POINT && t < len - EPS_POINT).then_some((t, v))
            })
            .collect();
        on.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
        let mut chain = vec![va];
        chain.extend(on.iter().map(|o| o.1));
        chain.push(vb);
        for w in chain.windows(2) {
            let key = (w[0].min(w[1]), w[0].max(w[1]));
            pieces
                .entry(key)
                .and_modify(|t| *t = (*t).min(s.tag))
                .or_insert(s.tag);
        }
    }
    let mut cdt = Cdt::new();
    let mut handles = Vec::with_capacity(verts.len());
    for v in &verts {
        handles.push(cdt.insert(Point2::new(clean(v.x), clean(v.y)))?);
    }
    let mut added: Vec<(Vec<FixedDirectedEdgeHandle>, Tag)> = Vec::with_capacity(pieces.len());
    let mut failed = Vec::new();
    for (&(a, b), &tag) in &pieces {
        let (ha, hb) = (handles[a], handles[b]);
        if ha == hb {
            continue;
        }
        let edges = cdt.try_add_constraint(ha, hb);
        if edges.is_empty() {
            if let Some(e) = cdt.get_edge_from_neighbors(ha, hb) {
                if e.is_constraint_edge() {
                    added.push((vec![e.fix()], tag));
                    continue;
                }
            }
            failed.push(tag);
        } else {
            added.push((edges, tag));
        }
    }
    let mut tags = vec![None; cdt.num_undirected_edges()];
    for (edges, tag) in added {
        for e in edges {
            let u = e.as_undirected().index();
            if cdt.is_constraint_edge(e.as_undirected()) {
                let slot: &mut Option<Tag> = &mut tags[u];
                *slot = Some(slot.map_or(tag, |t| t.min(tag)));
            }
        }
    }
    Ok(Planar { cdt, tags, failed })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn t_junctions_and_crossings_become_vertices() {
        // A square outline, a wall ending on its bottom edge (T) and a slab edge crossing it.
        let segs = [
            TaggedSeg {
                a: DVec2::new(0.0, 0.0),
                b: DVec2::new(4.0, 0.0),
                tag: Tag::Wall(0),
            },
            TaggedSeg {
                a: DVec2::new(2.0, 0.0),
                b: DVec2::new(2.0, 3.0),
                tag: Tag::Wall(1),
            },
            TaggedSeg {
                a: DVec2::new(-1.0, 1.0),
                b: DVec2::new(5.0, 1.0),
                tag: Tag::Outline,
            },
            TaggedSeg {
                a: DVec2::new(1.0, 0.0),
                b: DVec2::new(3.0, 0.0),
                tag: Tag::Opening(0),
            },
        ];
        let p = triangulate(&segs).expect("triangulates");
        assert!(p.failed.is_empty());
        // Vertices: 0,4,2 on the bottom, (2,3), (-1,1), (5,1), (1,0), (3,0), crossing (2,1).
        assert_eq!(p.cdt.num_vertices(), 9);
        let mut openings = 0;
        let mut walls = 0;
        for e in p.cdt.undirected_edges() {
            match p.tags[e.fix().index()] {
                Some(Tag::Opening(0)) => openings += 1,
                Some(Tag::Wall(_)) => walls += 1,
                _ => {}
            }
        }
        // The opening replaces the wall between x=1 and x=3 (split at the T at x=2).
        assert_eq!(openings, 2);
        // Wall pieces: 0–1, 3–4 on the bottom, 2,0–2,1 and 2,1–2,3 on the stem.
        assert_eq!(walls, 4);
    }
}
