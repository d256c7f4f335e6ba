//! Rooms by flood fill over each storey's constrained triangulation, and the portals between
//! them (see [`super::cells`] for the model).

use glam::{DVec2, Vec2};
use spade::Triangulation;

use super::assemble::Prepared;
use super::cells::{Cell, CellGraph, CellId};
use super::error::{PlanError, PlanWarning};
use super::locate::Layer;
use super::plan::OpeningKind;
use super::planar::PRect;
use super::portals::{Portal, PortalKind};
use super::slabs::SLAB_THICKNESS;
use super::triangulate::{triangulate, Tag, TaggedSeg};
use crate::geom::Aabb;

fn cell_id(i: usize) -> CellId {
    CellId(u32::try_from(i).unwrap_or(u32::MAX))
}

/// The tagged segments of storey `s`: wall pieces split at their openings, openings, slab
/// outlines and the frame.
fn storey_segments(p: &Prepared<'_>, s: usize) -> Vec<TaggedSeg> {
    let net = &p.networks[s];
    let mut segs = Vec::new();
    for sub in &net.subs {
        let mut breaks = vec![0.0, sub.len];
        for &o in &sub.openings {
            let op = &net.openings[o];
            breaks.push(op.t0);
            breaks.push(op.t1);
        }
        breaks.sort_by(f64::total_cmp);
        breaks.dedup_by(|x, y| (*x - *y).abs() <= 1e-9);
        for w in breaks.windows(2) {
            let mid = (w[0] + w[1]) * 0.5;
            let tag = sub
                .openings
                .iter()
                .copied()
                .find(|&o| net.openings[o].t0 <= mid && net.openings[o].t1 >= mid)
                .map_or(Tag::Wall(sub.wall), Tag::Opening);
            segs.push(TaggedSeg {
                a: sub.at(w[0], 0.0),
                b: sub.at(w[1], 0.0),
                tag,
            });
        }
    }
    for r in &p.storeys[s].slabs {
        for (a, b) in PRect::of(r).edges() {
            segs.push(TaggedSeg {
                a,
                b,
                tag: Tag::Outline,
            });
        }
    }
    for (a, b) in p.frame.edges() {
        segs.push(TaggedSeg {
            a,
            b,
            tag: Tag::Frame,
        });
    }
    segs
}

/// The cells and portals of all storeys.
///
/// # Errors
/// A storey that cannot be triangulated (coordinates spade refuses; validation prevents it).
pub(crate) fn storey_cells(p: &mut Prepared<'_>) -> Result<CellGraph, PlanError> {
    let mut cells: Vec<Cell> = Vec::new();
    let mut portals: Vec<Portal> = Vec::new();
    let mut layers: Vec<Layer> = Vec::new();
    let mut warnings: Vec<PlanWarning> = Vec::new();
    let frame_min = p.frame.min.as_vec2();
    let frame_max = p.frame.max.as_vec2();
    for (s, st) in p.storeys.iter().enumerate() {
        let net = &p.networks[s];
        let planar = triangulate(&storey_segments(p, s)).map_err(|e| {
            PlanError::new(
                st.at,
                format!("the storey's plan cannot be triangulated: {e}"),
            )
        })?;
        if !planar.failed.is_empty() {
            warnings.push(PlanWarning::new(
                st.at,
                format!(
                    "{} plan segments could not be joined exactly; rooms may leak into each other",
                    planar.failed.len()
                ),
            ));
        }
        let cdt = &planar.cdt;
        let slabs: Vec<PRect> = st.slabs.iter().map(PRect::of).collect();
        let nf = cdt.num_all_faces();
        let mut inside = vec![false; nf];
        let mut tri: Vec<Option<[Vec2; 3]>> = vec![None; nf];
        for f in cdt.inner_faces() {
            let q = f.positions().map(|v| DVec2::new(v.x, v.y));
            let c = (q[0] + q[1] + q[2]) / 3.0;
            inside[f.fix().index()] = slabs.iter().any(|r| r.contains(c, 0.0));
            tri[f.fix().index()] = Some(q.map(|v| v.as_vec2()));
        }
        // Flood fill indoor faces across edges that are not walls or openings.
        let mut room = vec![usize::MAX; nf];
        let mut rooms: Vec<Vec<usize>> = Vec::new();
        for f in cdt.inner_faces() {
            let fi = f.fix().index();
            if !inside[fi] || room[fi] != usize::MAX {
                continue;
            }
            let r = rooms.len();
            room[fi] = r;
            let mut members = vec![fi];
            let mut stack = vec![f.fix()];
            while let Some(h) = stack.pop() {
                for e in cdt.face(h).adjacent_edges() {
                    if matches!(planar.tag(e.fix()), Some(Tag::Wall(_) | Tag::Opening(_))) {
                        continue;
                    }
                    let Some(nb) = e.rev().face().as_inner() else {
                        continue;
                    };
                    let ni = nb.fix().index();
                    if inside[ni] && room[ni] == usize::MAX {
                        room[ni] = r;
                        members.push(ni);
                        stack.push(nb.fix());
                    }
                }
            }
            rooms.push(members);
        }
        let base = cells.len();
        let z0 = st.z;
        let z1 = st.z + st.height;
        let mut face_cell = vec![None; nf];
        for (r, members) in rooms.iter().enumerate() {
            let mut triangles = Vec::with_capacity(members.len());
            let mut b = Aabb::EMPTY;
            for &fi in members {
                if let Some(t) = tri[fi] {
                    triangles.push(t);
                    for v in t {
                        b = b.including(v.extend(z0)).including(v.extend(z1));
                    }
                }
                face_cell[fi] = Some(cell_id(base + r));
            }
            cells.push(Cell {
                name: format!("{}.cell{r}", st.name),
                storey: s,
                triangles,
                bounds: b,
                outdoors: false,
            });
        }
        let outdoors = cell_id(cells.len());
        let mut out_tris = Vec::new();
        for f in cdt.inner_faces() {
            let fi = f.fix().index();
            if face_cell[fi].is_none() {
                face_cell[fi] = Some(outdoors);
                if let Some(t) = tri[fi] {
                    out_tris.push(t);
                }
            }
        }
        cells.push(Cell {
            name: format!("{}.outdoors", st.name),
            storey: s,
            triangles: out_tris,
            bounds: Aabb::from_corners(frame_min.extend(z0), frame_max.extend(z1)),
            outdoors: true,
        });
        let layer_tris: Vec<([Vec2; 3], CellId)> = (0..nf)
            .filter_map(|fi| Some((tri[fi]?, face_cell[fi]?)))
            .collect();
        layers.push(Layer::new(
            z0,
            z1,
            layer_tris,
            Some(outdoors),
            frame_min,
            frame_max,
        ));

        // Door and window portals.
        let mut sides: Vec<Option<(CellId, CellId, DVec2)>> = vec![None; st.openings.len()];
        for e in cdt.undirected_edges() {
            let d = e.as_directed();
            let Some(Tag::Opening(k)) = planar.tag(d.fix()) else {
                continue;
            };
            if sides[k].is_some() {
                continue;
            }
            let (fa, fb) = (d.face(), d.rev().face());
            let (Some(ca), Some(cb)) = (face_cell[fa.fix().index()], face_cell[fb.fix().index()])
            else {
                continue;
            };
            if ca != cb {
                let (a, b) = (ca.min(cb), ca.max(cb));
                let fa_of_a = if ca == a { fa } else { fb };
                let centroid = fa_of_a
                    .as_inner()
                    .map(|f| {
                        let q = f.positions();
                        DVec2::new(q[0].x + q[1].x + q[2].x, q[0].y + q[1].y + q[2].y) / 3.0
                    })
                    .unwrap_or_default();
                sides[k] = Some((a, b, centroid));
            }
        }
        let top = f64::from(st.height) - f64::from(SLAB_THICKNESS);
        for (k, o) in st.openings.iter().enumerate() {
            let op = &net.openings[k];
            let Some((a, b, side_a)) = sides[k] else {
                warnings.push(PlanWarning::new(
                    o.at,
                    "opening has the same cell on both sides and joins nothing",
                ));
                continue;
            };
            if op.c1 <= op.c0 || op.z0 >= top {
                continue;
            }
            let sub = &net.subs[op.sub];
            let (p0, p1) = (sub.at(op.c0, 0.0), sub.at(op.c1, 0.0));
            let z = f64::from(st.z);
            let (zl, zh) = (z + op.z0, z + op.z1.min(top));
            let mut poly = vec![
                p0.extend(zl).as_vec3(),
                p1.extend(zl).as_vec3(),
                p1.extend(zh).as_vec3(),
                p0.extend(zh).as_vec3(),
            ];
            // The normal of this winding is the plan direction to the right of p0 → p1.
            let right = DVec2::new(sub.d.y, -sub.d.x);
            if right.dot(side_a - p0) > 0.0 {
                poly.reverse();
            }
            portals.push(Portal {
                a,
                b,
                polygon: poly,
                kind: match o.kind {
                    OpeningKind::Door { .. } => PortalKind::Door,
                    OpeningKind::Window { .. } => PortalKind::Window,
                },
                at: o.at,
            });
        }
    }

    // Vertical portals: holes, then elevator shafts, storey by storey.
    for (u, st) in p.storeys.iter().enumerate() {
        let mut rects: Vec<(PRect, crate::scene::SourcePos, bool)> = st
            .holes
            .iter()
            .map(|h| (PRect::of(h), h.at, true))
            .collect();
        rects.extend(p.shafts[u].iter().map(|&(r, at)| (r, at, false)));
        for (r, at, is_hole) in rects {
            let Some(below) = p.order.below[u] else {
                if is_hole {
                    warnings.push(PlanWarning::new(
                        at,
                        "hole in the lowest storey opens onto nothing",
                    ));
                }
                continue;
            };
            let c = r.center().as_vec2();
            let (Some(a), Some(b)) = (layers[below].locate(c), layers[u].locate(c)) else {
                continue;
            };
            if a == b {
                continue;
            }
            let z = st.z;
            portals.push(Portal {
                a,
                b,
                polygon: r.corners().iter().map(|q| q.as_vec2().extend(z)).collect(),
                kind: PortalKind::Vertical,
                at,
            });
        }
    }
    p.warnings.extend(warnings);
    Ok(CellGraph::assemble(cells, portals, layers))
}
