//! Rooms by flood fill over each storey's constrained triangulation, and the portals between
//! them (see [`super::cells`] for the model).

use std::collections::BTreeMap;

use glam::{DVec2, Vec2};
use spade::handles::{FixedFaceHandle, InnerTag};
use spade::Triangulation;

use super::assemble::Prepared;
use super::cells::{Cell, CellGraph, CellId};
use super::error::{PlanError, PlanWarning};
use super::locate::Layer;
use super::network::Network;
use super::plan::OpeningKind;
use super::planar::{project, PRect, EPS_PLAN};
use super::portals::{Portal, PortalKind};
use super::slabs::SLAB_THICKNESS;
use super::triangulate::{triangulate, Planar, Tag, TaggedSeg};
use crate::geom::Aabb;

/// A straight run of open slab edge: its room, whether it runs along y, and its line's
/// coordinate in micrometres.
type RunKey = (CellId, bool, i64);
/// A piece of a run: its extent along the line, and whether the room is on the side of
/// higher coordinates.
type RunPiece = (f64, f64, bool);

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

/// Connected sets of the faces marked in `include`, joined across edges that are neither walls
/// nor openings; each set in order of its first face, faces in discovery order.
fn flood(planar: &Planar, include: &[bool]) -> (Vec<usize>, Vec<Vec<usize>>) {
    let cdt = &planar.cdt;
    let mut set = vec![usize::MAX; include.len()];
    let mut sets: Vec<Vec<usize>> = Vec::new();
    for f in cdt.inner_faces() {
        let fi = f.fix().index();
        if !include[fi] || set[fi] != usize::MAX {
            continue;
        }
        let r = sets.len();
        set[fi] = r;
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
                if include[ni] && set[ni] == usize::MAX {
                    set[ni] = r;
                    members.push(ni);
                    stack.push(nb.fix());
                }
            }
        }
        sets.push(members);
    }
    (set, sets)
}

/// Whether a region lies wholly within the thickness of the walls: thin (twice its area over
/// its boundary length at most the largest half thickness) and with every face's centroid
/// inside some wall piece's band.
fn under_walls(
    planar: &Planar,
    net: &Network,
    members: &[usize],
    handle: &[Option<FixedFaceHandle<InnerTag>>],
    centroid: &[DVec2],
    max_half: f64,
) -> bool {
    let cdt = &planar.cdt;
    let mut mine = vec![false; centroid.len()];
    for &fi in members {
        mine[fi] = true;
    }
    let (mut area, mut boundary) = (0.0, 0.0);
    for h in members.iter().filter_map(|&fi| handle[fi]) {
        let f = cdt.face(h);
        area += f.area();
        for e in f.adjacent_edges() {
            if !e
                .rev()
                .face()
                .as_inner()
                .is_some_and(|g| mine[g.fix().index()])
            {
                boundary += e.length_2().sqrt();
            }
        }
    }
    if boundary <= 0.0 || 2.0 * area / boundary > max_half + EPS_PLAN {
        return false;
    }
    members.iter().all(|&fi| {
        let c = centroid[fi];
        net.subs.iter().any(|sub| {
            let (t, d) = project(c, sub.p0, sub.at(sub.len, 0.0));
            t >= -EPS_PLAN && t <= sub.len + EPS_PLAN && d <= sub.half + EPS_PLAN
        })
    })
}

/// The rooms of one storey: its cells (numbered from the `base` given to [`storey_rooms`]),
/// its point-location layer, its door, window and open-edge portals, and its warnings.
pub(crate) struct StoreyRooms {
    /// The storey's cells: its rooms, then its outdoors.
    pub cells: Vec<Cell>,
    /// Its point-location layer.
    pub layer: Layer,
    /// Its portals (vertical portals are the building's: [`vertical_portals`]).
    pub portals: Vec<Portal>,
    /// What looked wrong.
    pub warnings: Vec<PlanWarning>,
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
    for s in 0..p.storeys.len() {
        let rooms = storey_rooms(p, s, cells.len())?;
        cells.extend(rooms.cells);
        layers.push(rooms.layer);
        portals.extend(rooms.portals);
        warnings.extend(rooms.warnings);
    }
    let (vertical, more) = vertical_portals(p, &layers);
    portals.extend(vertical);
    warnings.extend(more);
    p.warnings.extend(warnings);
    Ok(CellGraph::assemble(cells, portals, layers))
}

/// The rooms of storey `s`, its cells numbered from `base`.
///
/// # Errors
/// A storey that cannot be triangulated (coordinates spade refuses; validation prevents it).
pub(crate) fn storey_rooms(
    p: &Prepared<'_>,
    s: usize,
    base: usize,
) -> Result<StoreyRooms, PlanError> {
    let mut cells: Vec<Cell> = Vec::new();
    let mut portals: Vec<Portal> = Vec::new();
    let mut warnings: Vec<PlanWarning> = Vec::new();
    let frame_min = p.frame.min.as_vec2();
    let frame_max = p.frame.max.as_vec2();
    let layer;
    {
        let st = &p.storeys[s];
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
        let mut on_slab = vec![false; nf];
        let mut tri: Vec<Option<[Vec2; 3]>> = vec![None; nf];
        let mut centroid = vec![DVec2::ZERO; nf];
        let mut all = vec![false; nf];
        let mut handle: Vec<Option<FixedFaceHandle<InnerTag>>> = vec![None; nf];
        for f in cdt.inner_faces() {
            let fi = f.fix().index();
            handle[fi] = Some(f.fix());
            let q = f.positions().map(|v| DVec2::new(v.x, v.y));
            let c = (q[0] + q[1] + q[2]) / 3.0;
            on_slab[fi] = slabs.iter().any(|r| r.contains(c, 0.0));
            tri[fi] = Some(q.map(|v| v.as_vec2()));
            centroid[fi] = c;
            all[fi] = true;
        }
        // Regions closed by walls and openings are rooms whatever the slabs say; the region
        // around the building is indoors only where it is on a slab.
        let (_, regions) = flood(&planar, &all);
        let mut exterior = vec![false; nf];
        for members in &regions {
            let open = members.iter().filter_map(|&fi| handle[fi]).any(|h| {
                cdt.face(h)
                    .adjacent_edges()
                    .iter()
                    .any(|e| e.rev().face().is_outer())
            });
            if open {
                for &fi in members {
                    exterior[fi] = true;
                }
            }
        }
        let inside: Vec<bool> = (0..nf)
            .map(|fi| all[fi] && (on_slab[fi] || !exterior[fi]))
            .collect();
        let (_, mut rooms) = flood(&planar, &inside);
        // A strip of slab outside the walls but under them (a slab drawn to the walls' outer
        // faces) is not a room: it joins the outdoors.
        let max_half = net.subs.iter().map(|x| x.half).fold(0.0, f64::max);
        rooms.retain(|members| {
            !(members.iter().any(|&fi| exterior[fi])
                && under_walls(&planar, net, members, &handle, &centroid, max_half))
        });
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
        let outdoors = cell_id(base + cells.len());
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
        layer = Layer::new(z0, z1, layer_tris, Some(outdoors), frame_min, frame_max);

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

        // Open edges: slab outline between a room and the outdoors, one portal per straight run.
        let mut runs: BTreeMap<RunKey, Vec<RunPiece>> = BTreeMap::new();
        for e in cdt.undirected_edges() {
            let d = e.as_directed();
            if planar.tag(d.fix()) != Some(Tag::Outline) {
                continue;
            }
            let (fa, fb) = (d.face(), d.rev().face());
            let (Some(ca), Some(cb)) = (face_cell[fa.fix().index()], face_cell[fb.fix().index()])
            else {
                continue;
            };
            let (room_face, room) = match (ca == outdoors, cb == outdoors) {
                (false, true) => (fa.fix().index(), ca),
                (true, false) => (fb.fix().index(), cb),
                _ => continue,
            };
            let [a, b] = e.positions().map(|v| DVec2::new(v.x, v.y));
            let side = centroid[room_face];
            // Slab outlines are axis-aligned: x = c (along y) or y = c (along x).
            let along_y = (a.x - b.x).abs() <= (a.y - b.y).abs();
            let (c, lo, hi, room_above) = if along_y {
                (a.x, a.y.min(b.y), a.y.max(b.y), side.x > a.x)
            } else {
                (a.y, a.x.min(b.x), a.x.max(b.x), side.y > a.y)
            };
            #[allow(clippy::cast_possible_truncation)]
            let key = (c * 1e6).round() as i64;
            runs.entry((room, along_y, key))
                .or_default()
                .push((lo, hi, room_above));
        }
        let (zl, zh) = (st.z, st.z + st.height - SLAB_THICKNESS);
        for ((room, along_y, key), mut pieces) in runs {
            pieces.sort_by(|x, y| x.0.total_cmp(&y.0));
            #[allow(clippy::cast_precision_loss)]
            let c = key as f64 * 1e-6;
            let mut merged: Vec<(f64, f64, bool)> = Vec::new();
            for piece in pieces {
                match merged.last_mut() {
                    Some(last) if piece.0 <= last.1 + 1e-6 => last.1 = last.1.max(piece.1),
                    _ => merged.push(piece),
                }
            }
            for (lo, hi, room_above) in merged {
                let at = |u: f64| {
                    if along_y {
                        DVec2::new(c, u)
                    } else {
                        DVec2::new(u, c)
                    }
                };
                let (p0, p1) = (at(lo).as_vec2(), at(hi).as_vec2());
                let mut polygon = vec![p0.extend(zl), p1.extend(zl), p1.extend(zh), p0.extend(zh)];
                // This winding faces +x along y and −y along x; turn it to face the outdoors.
                if room_above == along_y {
                    polygon.reverse();
                }
                // Named after the slab whose edge it is.
                let mid = at((lo + hi) * 0.5);
                let slab_at = st
                    .slabs
                    .iter()
                    .find(|r| {
                        let r = PRect::of(r);
                        r.contains(mid, 1e-6)
                            && !PRect {
                                min: r.min + DVec2::splat(1e-6),
                                max: r.max - DVec2::splat(1e-6),
                            }
                            .contains(mid, 0.0)
                    })
                    .map_or(st.at, |r| r.at);
                portals.push(Portal {
                    a: room,
                    b: outdoors,
                    polygon,
                    kind: PortalKind::Open,
                    at: slab_at,
                });
            }
        }
    }

    Ok(StoreyRooms {
        cells,
        layer,
        portals,
        warnings,
    })
}

/// The vertical portals of the building, through the storeys' `layers`: holes, then elevator
/// shafts, storey by storey; and their warnings.
pub(crate) fn vertical_portals(
    p: &Prepared<'_>,
    layers: &[Layer],
) -> (Vec<Portal>, Vec<PlanWarning>) {
    let mut portals = Vec::new();
    let mut warnings = Vec::new();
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
    (portals, warnings)
}
