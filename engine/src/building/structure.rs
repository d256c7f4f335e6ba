//! Structure: the immovable occluders built from the floor plans — walls, slabs, ceilings,
//! stairs and elevator shafts — that probes hit and the renderer draws.
//!
//! # Naming (DESIGN §13)
//! Every piece is named after its storey and the statement it comes from, so that `rests_on`
//! and error messages can name it:
//!
//! | piece | name | from |
//! |---|---|---|
//! | wall | `<storey>.wall<i>` | the `i`-th `wall` statement of the storey (0-based) |
//! | slab | `<storey>.slab<i>` | the `i`-th `slab` statement, minus the storey's holes, elevator shafts and earlier slabs |
//! | ceiling | `<storey>.ceiling` | the part of the storey's slabs not covered by the slabs of the storey directly above (the whole of them at the top storey); none for a storey without walls (a roof deck or open floor) |
//! | stairs | `<storey>.stairs<i>` | the `i`-th `stairs` statement |
//! | elevator shaft | `<storey>.shaft<i>` | the `i`-th `elevator` statement |
//!
//! The ceiling of a storey is otherwise the underside of the slab above: slabs are
//! [`SLAB_THICKNESS`] thick with their top at the storey's floor height, so walls rise from the
//! floor to `z + height − SLAB_THICKNESS` and meet the slab above without overlap. A statement
//! whose solid comes out empty (a slab wholly covered by earlier slabs) makes no piece.
//!
//! Meshes are in world coordinates with outward face normals and per-vertex colours.

use glam::DVec2;

use super::assemble::Prepared;
use super::elevator::{elevator, Platform};
use super::planar::PRect;
use super::slabs::{region_prism, SLAB_COLORS, SLAB_THICKNESS};
use super::stairs::stairs_mesh;
use super::walls::wall_meshes;
use crate::geom::Aabb;
use crate::mesh::MeshData;
use crate::scene::SourcePos;

/// What a piece of structure is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PieceKind {
    /// A wall, with its openings cut.
    Wall,
    /// A floor slab (its top is the floor, its bottom the ceiling of the storey below).
    Slab,
    /// A ceiling where no slab of the storey above covers the storey.
    Ceiling,
    /// A flight of stairs.
    Stairs,
    /// The walls of an elevator shaft.
    ElevatorShaft,
}

/// One named piece of structure.
#[derive(Clone, Debug, PartialEq)]
pub struct StructurePiece {
    /// `<storey>.wall3` and so on (see the module docs).
    pub name: String,
    /// What it is.
    pub kind: PieceKind,
    /// Index of its storey in the plan's storeys.
    pub storey: usize,
    /// Its geometry, in world coordinates.
    pub mesh: MeshData,
    /// The statement it comes from.
    pub at: SourcePos,
}

/// All structure of a building.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Structure {
    /// The pieces, storey by storey in plan order: walls, slabs, ceiling, stairs, shafts.
    pub pieces: Vec<StructurePiece>,
}

impl Structure {
    /// The piece with this name.
    #[must_use]
    pub fn piece(&self, name: &str) -> Option<&StructurePiece> {
        self.pieces.iter().find(|p| p.name == name)
    }

    /// The number of triangles of all pieces.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.pieces.iter().map(|p| p.mesh.triangle_count()).sum()
    }

    /// The box of each piece, in order.
    #[must_use]
    pub fn piece_bounds(&self) -> Vec<Aabb> {
        self.pieces.iter().map(|p| p.mesh.bounds()).collect()
    }

    /// The box around all pieces.
    #[must_use]
    pub fn bounds(&self) -> Aabb {
        self.pieces
            .iter()
            .fold(Aabb::EMPTY, |b, p| b.union(p.mesh.bounds()))
    }
}

/// Whether `p` is in the floor of storey `s`: in a slab, not in a hole or shaft.
fn in_floor(p: &Prepared<'_>, s: usize, q: DVec2) -> bool {
    let st = &p.storeys[s];
    st.slabs.iter().any(|r| PRect::of(r).contains(q, 0.0))
        && !st.holes.iter().any(|r| PRect::of(r).contains(q, 0.0))
        && !p.shafts[s].iter().any(|(r, _)| r.contains(q, 0.0))
}

/// The wall pieces of storey `s` of a prepared plan, in statement order (a wall whose solid
/// comes out empty makes none).
#[must_use]
pub(crate) fn wall_pieces(p: &Prepared<'_>, s: usize) -> Vec<StructurePiece> {
    let st = &p.storeys[s];
    let top = f64::from(st.height) - f64::from(SLAB_THICKNESS);
    wall_meshes(&p.networks[s], st.walls.len(), f64::from(st.z), top)
        .into_iter()
        .enumerate()
        .filter(|(_, mesh)| mesh.triangle_count() > 0)
        .map(|(i, mesh)| StructurePiece {
            name: format!("{}.wall{i}", st.name),
            kind: PieceKind::Wall,
            storey: s,
            mesh,
            at: st.walls[i].at,
        })
        .collect()
}

/// Builds the structure and the elevator platforms of a prepared plan.
#[must_use]
pub(crate) fn build_structure(p: &Prepared<'_>) -> (Structure, Vec<Platform>) {
    let t = f64::from(SLAB_THICKNESS);
    let mut pieces = Vec::new();
    let mut platforms = Vec::new();
    for (s, st) in p.storeys.iter().enumerate() {
        let z = f64::from(st.z);
        let height = f64::from(st.height);
        let name = &st.name;
        let add = |pieces: &mut Vec<StructurePiece>,
                   piece: String,
                   kind: PieceKind,
                   mesh: MeshData,
                   at: SourcePos| {
            if mesh.triangle_count() > 0 {
                pieces.push(StructurePiece {
                    name: piece,
                    kind,
                    storey: s,
                    mesh,
                    at,
                });
            }
        };
        pieces.extend(wall_pieces(p, s));
        let slabs: Vec<PRect> = st.slabs.iter().map(PRect::of).collect();
        let mut cut: Vec<PRect> = st.holes.iter().map(PRect::of).collect();
        cut.extend(p.shafts[s].iter().map(|(r, _)| *r));
        for (i, r) in slabs.iter().enumerate() {
            let mut exclude = cut.clone();
            exclude.extend_from_slice(&slabs[..i]);
            let mesh = region_prism(
                std::slice::from_ref(r),
                &exclude,
                &|q| in_floor(p, s, q),
                z,
                t,
                SLAB_COLORS,
            );
            add(
                &mut pieces,
                format!("{name}.slab{i}"),
                PieceKind::Slab,
                mesh,
                st.slabs[i].at,
            );
        }
        let above =
            p.order.above[s].filter(|&u| (f64::from(p.storeys[u].z) - (z + height)).abs() <= 1e-3);
        let covered: Vec<PRect> = above
            .map(|u| p.storeys[u].slabs.iter().map(PRect::of).collect())
            .unwrap_or_default();
        let ceiling_at = |q: DVec2| {
            slabs.iter().any(|r| r.contains(q, 0.0)) && !covered.iter().any(|r| r.contains(q, 0.0))
        };
        // A storey without walls (a roof deck, an open floor) is open to the sky: no ceiling.
        if !st.walls.is_empty() {
            let mesh = region_prism(
                &slabs,
                &covered,
                &|q| ceiling_at(q) || above.is_some_and(|u| in_floor(p, u, q)),
                z + height,
                t,
                SLAB_COLORS,
            );
            add(
                &mut pieces,
                format!("{name}.ceiling"),
                PieceKind::Ceiling,
                mesh,
                st.at,
            );
        }
        let rise = p.order.above[s].map_or(height, |u| f64::from(p.storeys[u].z) - z);
        for (i, stairs) in st.stairs.iter().enumerate() {
            add(
                &mut pieces,
                format!("{name}.stairs{i}"),
                PieceKind::Stairs,
                stairs_mesh(stairs, z, rise),
                stairs.rect.at,
            );
        }
        for i in 0..st.elevators.len() {
            let (mut platform, shaft) = elevator(p, s, i);
            if shaft.triangle_count() > 0 {
                platform.shaft.push(pieces.len());
            }
            add(
                &mut pieces,
                format!("{name}.shaft{i}"),
                PieceKind::ElevatorShaft,
                shaft,
                st.elevators[i].rect.at,
            );
            platforms.push(platform);
        }
    }
    (Structure { pieces }, platforms)
}
