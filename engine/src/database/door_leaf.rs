//! Door leaves (thesis §5.3, DESIGN §13 `door … leaf= swing= open=`): the hinged panel of a door
//! opening, a part of the structure that the user opens and closes.
//!
//! # Design
//! A leaf is made as an articulated part is ([`super::joint`]): a class of its own (a slab the
//! opening's width, [`LEAF_THICKNESS`] thick, from the floor to the head, so that closed it
//! seals the opening) drawn in world coordinates at its closed pose, and an object row
//! named after its opening (`<storey>.door<k>`) placed at its hinge's motion. So it is drawn,
//! picked, dragged along its hinge, and stops the walking avatar and collision-checked motion
//! as any part does. It hangs on its opening; its hinge is the vertical line at the hinged end
//! on the face of the wall it swings out of, and its free end is bevelled (the wall side's edge
//! set back to `√(w² − t²)`) so that no point of it ever swings further from the hinge than
//! the far jamb: it touches its jambs, floor and head, and never enters them. Its values are
//! degrees open, 0 to [`MAX_DOOR_OPEN`], whichever way it swings.
//!
//! A closed leaf blocks the portals of its opening ([`DoorLeafDef::portals`]): the visibility
//! walk does not pass them while it is closed.

use glam::{Vec2, Vec3};

use super::joint::Joint;
use crate::building::plan::{
    DoorLeaf, LeafEnd, Opening, OpeningKind, Storey, Swing, MAX_DOOR_OPEN,
};
use crate::building::{CellGraph, PortalId, PortalKind};
use crate::mesh::MeshData;
use crate::scene::{JointKind, SourcePos};

/// A door leaf's thickness, metres.
pub const LEAF_THICKNESS: f32 = 0.04;

/// The colour of door leaves.
pub const LEAF_COLOR: [f32; 3] = [0.62, 0.45, 0.3];

/// Below this many degrees open a leaf is closed: it blocks its portals.
pub const CLOSED_BELOW: f32 = 0.01;

/// One door leaf of the building.
#[derive(Clone, Debug, PartialEq)]
pub struct DoorLeafDef {
    /// Its name, its opening's: `<storey>.door<k>`.
    pub name: String,
    /// The storey (index).
    pub storey: usize,
    /// The opening (index into the storey's openings).
    pub opening: usize,
    /// Its class (index into the database's classes).
    pub class: usize,
    /// Its object row.
    pub row: usize,
    /// Its hinge.
    pub joint: Joint,
    /// The portals of its opening, which it blocks while closed.
    pub portals: Vec<PortalId>,
    /// The `door` statement.
    pub at: SourcePos,
}

impl DoorLeafDef {
    /// Whether a leaf `value` degrees open blocks its portals.
    #[must_use]
    pub fn closes_at(value: f32) -> bool {
        value < CLOSED_BELOW
    }

    /// Adds to `cells` (ascending) the cells on both sides of its portals in `graph`.
    pub fn add_portal_cells(&self, graph: &CellGraph, cells: &mut Vec<crate::building::CellId>) {
        for p in &self.portals {
            if let Some(portal) = graph.portals.get(p.index()) {
                for c in [portal.a, portal.b] {
                    if let Err(at) = cells.binary_search(&c) {
                        cells.insert(at, c);
                    }
                }
            }
        }
    }

    /// How far open a leaf placed at `placement` stands, degrees.
    #[must_use]
    pub fn value_at(&self, placement: glam::Affine3A) -> f32 {
        self.joint.value_of(placement)
    }
}

/// Makes the door leaves of `storeys`: a class each (appended to `classes`) and an object row
/// each (appended to `rows`, at its `open=` value), with the portals of `cells` each blocks.
pub fn make_leaves(
    storeys: &[Storey],
    cells: &CellGraph,
    classes: &mut Vec<super::Class>,
    rows: &mut Vec<super::Instance>,
) -> Vec<DoorLeafDef> {
    let mut leaves = Vec::new();
    for (si, storey) in storeys.iter().enumerate() {
        let mut doors = 0;
        for (oi, opening) in storey.openings.iter().enumerate() {
            if !matches!(opening.kind, OpeningKind::Door { .. }) {
                continue;
            }
            let name = format!("{}.door{doors}", storey.name);
            doors += 1;
            let Some(leaf) = opening.leaf else {
                continue;
            };
            let Some((mesh, joint)) = leaf_geometry(storey, opening, &leaf) else {
                continue;
            };
            let (physics, _) =
                crate::physics::pieces::build(&mesh, crate::physics::pieces::Shape::Convex);
            let class = classes.len();
            classes.push(super::Class {
                name: format!("door-leaf:{name}"),
                bounds: mesh.bounds(),
                mesh,
                behavior: Some(crate::scene::BehaviorDef {
                    class: format!("door-leaf:{name}"),
                    relocation: super::JOINT_RELOCATION.to_owned(),
                    associations: Vec::new(),
                    at: opening.at,
                }),
                at: opening.at,
                physics: std::sync::Arc::new(physics),
                parts: Vec::new(),
                part_of: None,
            });
            let placement = joint.motion(joint.clamp(leaf.open));
            let row = rows.len();
            rows.push(super::Instance {
                name: name.clone(),
                class,
                placement,
                bounds: classes[class].bounds.transformed(&placement),
                cells: Vec::new(),
                slot: None,
                at: opening.at,
                part: None,
                joints: Vec::new(),
            });
            leaves.push(DoorLeafDef {
                name,
                storey: si,
                opening: oi,
                class,
                row,
                joint,
                portals: portals_of(cells, opening.at),
                at: opening.at,
            });
        }
    }
    leaves
}

/// The thickness of the wall whose centre line holds segment `a`–`b` (the default when none
/// of the storey's walls does).
fn wall_thickness(storey: &Storey, a: Vec2, b: Vec2) -> f32 {
    let on = |w: &crate::building::plan::Wall, p: Vec2| {
        let d = w.b - w.a;
        let len = d.length();
        if len <= 0.0 {
            return false;
        }
        let u = d / len;
        let r = p - w.a;
        (r.perp_dot(u)).abs() < 1e-3 && (-1e-3..=len + 1e-3).contains(&r.dot(u))
    };
    storey
        .walls
        .iter()
        .find(|w| on(w, a) && on(w, b))
        .map_or(crate::building::plan::DEFAULT_WALL_THICKNESS, |w| {
            w.thickness
        })
}

/// The mesh (world coordinates, closed) and hinge of the leaf of door `opening` with `leaf`,
/// on `storey`; none for an opening too narrow or low to hold one.
#[must_use]
pub fn leaf_geometry(
    storey: &Storey,
    opening: &Opening,
    leaf: &DoorLeaf,
) -> Option<(MeshData, Joint)> {
    let OpeningKind::Door { head } = opening.kind else {
        return None;
    };
    let (hinge, far) = match leaf.hinge {
        LeafEnd::Start => (opening.a, opening.b),
        LeafEnd::End => (opening.b, opening.a),
    };
    let width = (far - hinge).length();
    if width <= 2.0 * LEAF_THICKNESS || head <= 2.0 * LEAF_THICKNESS {
        return None;
    }
    let u = (far - hinge) / width;
    // Left of a → b.
    let left = (opening.b - opening.a).normalize().perp();
    let n = match leaf.swing {
        Swing::Left => left,
        Swing::Right => -left,
    };
    let face = wall_thickness(storey, opening.a, opening.b) / 2.0;
    let pivot = hinge + n * face;
    let z0 = storey.z;
    let z1 = storey.z + head;
    let at = |along: f32, out: f32, z: f32| {
        let p = pivot + u * along + n * out;
        Vec3::new(p.x, p.y, z)
    };
    let (o0, o1) = (-LEAF_THICKNESS, 0.0);
    // The free end: the swing side's edge at the far jamb, the wall side's set back.
    let (s1, s1_back) = (
        width,
        (width * width - LEAF_THICKNESS * LEAF_THICKNESS).sqrt(),
    );
    // The eight corners in the leaf's own frame (u, n, z).
    let c = [
        at(0.0, o0, z0),
        at(s1_back, o0, z0),
        at(s1, o1, z0),
        at(0.0, o1, z0),
        at(0.0, o0, z1),
        at(s1_back, o0, z1),
        at(s1, o1, z1),
        at(0.0, o1, z1),
    ];
    // u × n is +Z or −Z: wind the faces outward either way.
    let up = u.perp_dot(n) > 0.0;
    let mut mesh = MeshData::default();
    let mut quad = |a: usize, b: usize, cc: usize, d: usize| {
        if up {
            mesh.push_quad(c[a], c[b], c[cc], c[d], LEAF_COLOR);
        } else {
            mesh.push_quad(c[d], c[cc], c[b], c[a], LEAF_COLOR);
        }
    };
    quad(0, 3, 2, 1); // bottom
    quad(4, 5, 6, 7); // top
    quad(0, 1, 5, 4); // the wall side (−n)
    quad(2, 3, 7, 6); // the swing side (+n)
    quad(3, 0, 4, 7); // the hinged end
    quad(1, 2, 6, 5); // the free end
                      // Opening turns u towards n: about +Z when n is u turned left, else about −Z.
    let axis = if up { Vec3::Z } else { Vec3::NEG_Z };
    let joint = Joint {
        kind: JointKind::Hinge {
            pivot: Vec3::new(pivot.x, pivot.y, z0),
        },
        axis,
        min: 0.0,
        max: MAX_DOOR_OPEN,
    };
    Some((mesh, joint))
}

/// The door portals of `cells` that a leaf of the opening from statement `at` blocks.
#[must_use]
pub fn portals_of(cells: &CellGraph, at: SourcePos) -> Vec<PortalId> {
    cells
        .portals
        .iter()
        .enumerate()
        .filter(|(_, p)| p.kind == PortalKind::Door && p.at == at)
        .filter_map(|(i, _)| u32::try_from(i).ok().map(PortalId))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::FileId;

    const AT: SourcePos = SourcePos {
        file: FileId(0),
        line: 1,
        column: 1,
    };

    fn storey() -> Storey {
        Storey {
            name: "g".into(),
            z: 0.0,
            height: 3.0,
            walls: vec![crate::building::plan::Wall {
                a: Vec2::new(4.0, 0.0),
                b: Vec2::new(4.0, 4.0),
                thickness: 0.2,
                at: AT,
            }],
            openings: vec![],
            slabs: vec![],
            holes: vec![],
            stairs: vec![],
            elevators: vec![],
            at: AT,
        }
    }

    #[test]
    fn a_leaf_fills_its_opening_closed_and_swings_out_of_the_wall_face() {
        let s = storey();
        let door = Opening {
            a: Vec2::new(4.0, 1.0),
            b: Vec2::new(4.0, 2.0),
            kind: OpeningKind::Door { head: 2.1 },
            leaf: None,
            at: AT,
        };
        for (hinge, swing, out) in [
            (LeafEnd::Start, Swing::Left, -1.0),
            (LeafEnd::Start, Swing::Right, 1.0),
            (LeafEnd::End, Swing::Left, -1.0),
            (LeafEnd::End, Swing::Right, 1.0),
        ] {
            let leaf = DoorLeaf {
                hinge,
                swing,
                open: 0.0,
            };
            let (mesh, joint) = leaf_geometry(&s, &door, &leaf).expect("a leaf");
            let b = mesh.bounds();
            assert!((b.min.y - 1.0).abs() < 1e-5 && (b.max.y - 2.0).abs() < 1e-5);
            assert!((b.min.z, b.max.z) == (0.0, 2.1), "floor to head: {b:?}");
            // Closed, it stands in the opening on the swing side's face of the wall.
            let face: f32 = 4.0 + out * 0.1;
            assert!((b.min.x.min(b.max.x) - face.min(face - out * 0.04)).abs() < 1e-5);
            // Open 90°, the free end stands out of the wall on the swing side.
            let open = mesh.bounds().transformed(&joint.motion(90.0));
            let centre = open.center();
            assert!(
                (centre.x - 4.0) * out > 0.4,
                "{hinge:?} {swing:?} swings to x {out}: {open:?}"
            );
            // All of it beyond the wall's face: it never enters the wall.
            for x in [open.min.x, open.max.x] {
                assert!((x - face) * out >= -1e-4, "{hinge:?} {swing:?}: {open:?}");
            }
            // At no angle does a corner swing past the far jamb.
            let far = if hinge == LeafEnd::Start { 2.0 } else { 1.0 };
            for deg in 0..=100 {
                let m = joint.motion(deg as f32);
                for p in &mesh.positions {
                    let y = m.transform_point3(*p).y;
                    let beyond = if far > 1.5 { y - far } else { far - y };
                    assert!(beyond <= 1e-5, "{hinge:?} {swing:?} at {deg}°: {y}");
                }
            }
        }
    }
}
