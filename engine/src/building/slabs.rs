//! Slabs and ceilings: thin solids over a union of rectangles minus others (holes, shafts),
//! triangulated with spade.
//!
//! The rectangles' edges go into a constrained triangulation (spade, via the `triangulate` module); a face is
//! inside when its centroid lies in some included rectangle and in no excluded one (faces never
//! straddle a rectangle edge, since every edge is a constraint). Inside faces give the top face
//! at `z_top` and the bottom face `thickness` below; an edge between an inside and an outside
//! face gives a side face, unless the region just across it is solid anyway (another slab of the
//! same floor), so neighbouring slabs meet without hidden faces.

use glam::DVec2;
use spade::Triangulation;

use super::emit::{flat, vertical};
use super::planar::PRect;
use super::triangulate::{triangulate, Tag, TaggedSeg};
use crate::mesh::MeshData;

/// The thickness of every slab and ceiling, in metres (the top is at the floor height).
pub const SLAB_THICKNESS: f32 = 0.2;
/// The colour of floor surfaces (slab tops).
pub const FLOOR_COLOR: [f32; 3] = [0.55, 0.50, 0.45];
/// The colour of ceiling surfaces (slab bottoms).
pub const CEILING_COLOR: [f32; 3] = [0.92, 0.92, 0.90];

/// The colours of a slab's top, bottom and sides.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SlabColors {
    /// Top face.
    pub top: [f32; 3],
    /// Bottom face.
    pub bottom: [f32; 3],
    /// Side faces.
    pub side: [f32; 3],
}

/// Floor on top, ceiling below.
pub(crate) const SLAB_COLORS: SlabColors = SlabColors {
    top: FLOOR_COLOR,
    bottom: CEILING_COLOR,
    side: CEILING_COLOR,
};

/// A solid over (`include` minus `exclude`) from `z_top − thickness` to `z_top`; side faces are
/// left out where `solid_beyond` says the point just across is solid.
#[must_use]
pub(crate) fn region_prism(
    include: &[PRect],
    exclude: &[PRect],
    solid_beyond: &dyn Fn(DVec2) -> bool,
    z_top: f64,
    thickness: f64,
    colors: SlabColors,
) -> MeshData {
    let mut mesh = MeshData::default();
    let segs: Vec<TaggedSeg> = include
        .iter()
        .chain(exclude)
        .flat_map(|r| r.edges())
        .map(|(a, b)| TaggedSeg {
            a,
            b,
            tag: Tag::Outline,
        })
        .collect();
    let Ok(planar) = triangulate(&segs) else {
        return mesh;
    };
    let cdt = &planar.cdt;
    let inside_point = |p: DVec2| {
        include.iter().any(|r| r.contains(p, 0.0)) && !exclude.iter().any(|r| r.contains(p, 0.0))
    };
    let mut inside = vec![false; cdt.num_all_faces()];
    let z_bottom = z_top - thickness;
    for f in cdt.inner_faces() {
        let p = f.positions().map(|q| DVec2::new(q.x, q.y));
        let c = (p[0] + p[1] + p[2]) / 3.0;
        if inside_point(c) {
            inside[f.fix().index()] = true;
            flat(&mut mesh, p, z_top, true, colors.top);
            flat(&mut mesh, p, z_bottom, false, colors.bottom);
        }
    }
    for e in cdt.undirected_edges() {
        let d = e.as_directed();
        let (fa, fb) = (d.face().fix().index(), d.rev().face().fix().index());
        if inside[fa] == inside[fb] {
            continue;
        }
        let [a, b] = [d.from().position(), d.to().position()].map(|v| DVec2::new(v.x, v.y));
        // The directed edge has its face on the left.
        let dl = DVec2::new(-(b - a).y, (b - a).x).normalize_or_zero();
        let out = if inside[fa] { -dl } else { dl };
        let mid = (a + b) * 0.5;
        if solid_beyond(mid + out * 1e-4) {
            continue;
        }
        vertical(&mut mesh, a, b, z_bottom, z_top, out, colors.side);
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::super::emit::mesh_area;
    use super::*;

    #[test]
    fn a_slab_with_a_hole_has_the_expected_area() {
        let slab = PRect::from_corners(DVec2::ZERO, DVec2::new(4.0, 3.0));
        let hole = PRect::from_corners(DVec2::new(1.0, 1.0), DVec2::new(2.0, 2.0));
        let m = region_prism(&[slab], &[hole], &|_| false, 0.0, 0.2, SLAB_COLORS);
        let faces = 2.0 * (12.0 - 1.0);
        let sides = 0.2 * (14.0 + 4.0);
        assert!(
            (mesh_area(&m) - (faces + sides)).abs() < 1e-5,
            "{}",
            mesh_area(&m)
        );
        // Every top face is inside the slab and outside the hole.
        for i in 0..m.triangle_count() {
            let [a, b, c] = m.triangle(i);
            let g = (a + b + c) / 3.0;
            assert!(g.x >= 0.0 && g.x <= 4.0 && g.y >= 0.0 && g.y <= 3.0);
            assert!(!(g.x > 1.0 && g.x < 2.0 && g.y > 1.0 && g.y < 2.0));
        }
    }
}
