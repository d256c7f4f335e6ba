//! The `hall`'s articulated furniture (thesis §5.2): a desk and a file cabinet whose drawers
//! slide out, each drawer an open tray (front, bottom, sides, back, handle) in an OBJ group
//! `drawer<k>` of a hollow carcass. Their bounds are those of the rigid [`furniture::desk`] and
//! [`furniture::file_cabinet`], so the offices are laid out the same.

use glam::Vec3;

use crate::mesh::{MeshData, MeshGroups};
use crate::scene::{Axis, JointDef, JointKind};

use super::furniture::{self, DESK_TOP, GREY, METAL, STEEL, WOOD, WOOD_DARK};
use super::layout::UNPLACED;
use super::shapes::{self, Rgb};

/// How far a desk drawer slides out, metres.
pub const DESK_DRAWER_TRAVEL: f32 = 0.35;

/// How far a file-cabinet drawer slides out, metres.
pub const CABINET_DRAWER_TRAVEL: f32 = 0.5;

/// A mesh built group by group.
struct Grouped {
    mesh: MeshData,
    groups: MeshGroups,
}

impl Grouped {
    fn new() -> Self {
        Self {
            mesh: MeshData::default(),
            groups: MeshGroups::default(),
        }
    }

    /// Adds a box to group `group`.
    fn cuboid(&mut self, group: &str, min: Vec3, max: Vec3, color: Rgb) {
        let before = self.mesh.triangle_count();
        shapes::cuboid(&mut self.mesh, min, max, color);
        self.groups.push(group, self.mesh.triangle_count() - before);
    }

    /// An open tray from `min` to `max` (its front at max y), walls `t` thick, with a front
    /// panel of `front` colour standing `proud` beyond max y and a handle in front of it.
    #[allow(clippy::too_many_arguments)]
    fn tray(
        &mut self,
        group: &str,
        min: Vec3,
        max: Vec3,
        t: f32,
        front: Rgb,
        body: Rgb,
        handle_z: f32,
    ) {
        let v = Vec3::new;
        self.cuboid(
            group,
            v(min.x, min.y, min.z),
            v(max.x, max.y - t, min.z + t),
            body,
        );
        self.cuboid(
            group,
            v(min.x, min.y, min.z + t),
            v(max.x, min.y + t, max.z - 0.03),
            body,
        );
        self.cuboid(
            group,
            v(min.x, min.y + t, min.z + t),
            v(min.x + t, max.y - t, max.z - 0.03),
            body,
        );
        self.cuboid(
            group,
            v(max.x - t, min.y + t, min.z + t),
            v(max.x, max.y - t, max.z - 0.03),
            body,
        );
        self.cuboid(
            group,
            v(min.x, max.y - t, min.z),
            v(max.x, max.y, max.z),
            front,
        );
        let cx = (min.x + max.x) / 2.0;
        self.cuboid(
            group,
            v(cx - 0.05, max.y, handle_z - 0.01),
            v(cx + 0.05, max.y + 0.01, handle_z + 0.01),
            METAL,
        );
    }
}

/// The slide of drawer `k` along +Y, out to `travel`.
fn drawer_joint(class: &str, k: usize, travel: f32) -> JointDef {
    JointDef {
        class: class.to_owned(),
        part: format!("drawer{k}"),
        kind: JointKind::Slide,
        axis: Axis::Y,
        min: 0.0,
        max: travel,
        at: UNPLACED,
    }
}

/// A desk like [`furniture::desk`] whose pedestal is a carcass holding three drawers
/// (`drawer0` lowest), and their joints for class `class`.
#[must_use]
pub fn drawer_desk(class: &str) -> (MeshData, MeshGroups, Vec<JointDef>) {
    let mut g = Grouped::new();
    let v = Vec3::new;
    let body = "body";
    g.cuboid(body, v(-0.8, -0.4, 0.72), v(0.8, 0.4, DESK_TOP), WOOD);
    // The pedestal: two sides, a back and a bottom.
    g.cuboid(body, v(-0.78, -0.38, 0.0), v(-0.76, 0.37, 0.72), WOOD_DARK);
    g.cuboid(body, v(-0.38, -0.38, 0.0), v(-0.36, 0.37, 0.72), WOOD_DARK);
    g.cuboid(body, v(-0.76, -0.38, 0.0), v(-0.38, -0.36, 0.72), WOOD_DARK);
    g.cuboid(body, v(-0.76, -0.36, 0.0), v(-0.38, 0.37, 0.02), WOOD_DARK);
    let mut joints = Vec::new();
    for k in 0..3 {
        let z0 = 0.02 + 0.23 * k as f32;
        let group = format!("drawer{k}");
        g.tray(
            &group,
            v(-0.755, -0.34, z0),
            v(-0.385, 0.39, z0 + 0.22),
            0.012,
            WOOD,
            WOOD_DARK,
            z0 + 0.17,
        );
        joints.push(drawer_joint(class, k, DESK_DRAWER_TRAVEL));
    }
    g.cuboid(body, v(0.74, -0.38, 0.0), v(0.78, 0.38, 0.72), WOOD_DARK);
    g.cuboid(body, v(-0.36, -0.36, 0.3), v(0.74, -0.34, 0.72), WOOD_DARK);
    debug_assert_eq!(g.mesh.bounds(), furniture::desk().bounds());
    (g.mesh, g.groups, joints)
}

/// A file cabinet like [`furniture::file_cabinet`], hollow, holding four drawers (`drawer0`
/// lowest), and their joints for class `class`.
#[must_use]
pub fn drawer_cabinet(class: &str) -> (MeshData, MeshGroups, Vec<JointDef>) {
    let mut g = Grouped::new();
    let v = Vec3::new;
    let body = "body";
    g.cuboid(body, v(-0.235, -0.31, 0.0), v(-0.225, 0.29, 1.32), STEEL);
    g.cuboid(body, v(0.225, -0.31, 0.0), v(0.235, 0.29, 1.32), STEEL);
    g.cuboid(body, v(-0.225, -0.31, 0.0), v(0.225, -0.3, 1.32), STEEL);
    g.cuboid(body, v(-0.225, -0.3, 0.0), v(0.225, 0.29, 0.02), STEEL);
    g.cuboid(body, v(-0.225, -0.3, 1.31), v(0.225, 0.29, 1.32), STEEL);
    let mut joints = Vec::new();
    for k in 0..4 {
        let z0 = 0.02 + 0.325 * k as f32;
        let group = format!("drawer{k}");
        g.tray(
            &group,
            v(-0.22, -0.28, z0),
            v(0.22, 0.31, z0 + 0.31),
            0.01,
            furniture::METAL,
            GREY,
            z0 + 0.22,
        );
        joints.push(drawer_joint(class, k, CABINET_DRAWER_TRAVEL));
    }
    // The handles reach y 0.32, inside the rigid cabinet's bounds (its handle tube: 0.33).
    let b = g.mesh.bounds();
    let rigid = furniture::file_cabinet().bounds();
    debug_assert!(b.min.abs_diff_eq(rigid.min, 1e-5) && b.max.y <= rigid.max.y + 1e-5);
    (g.mesh, g.groups, joints)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_drawer_is_a_group_with_triangles_and_a_joint() {
        for (mesh, groups, joints, n) in [
            {
                let (m, g, j) = drawer_desk("desk_drawers");
                (m, g, j, 3)
            },
            {
                let (m, g, j) = drawer_cabinet("file_cabinet_drawers");
                (m, g, j, 4)
            },
        ] {
            assert_eq!(groups.of_triangle.len(), mesh.triangle_count());
            assert_eq!(joints.len(), n);
            for j in &joints {
                let g = groups.index(&j.part).expect("a group per drawer");
                assert!(groups.of_triangle.iter().any(|&t| t as usize == g));
            }
            assert!(groups.index("body").is_some());
            assert_eq!(mesh.degenerate_triangles(), 0);
        }
    }
}
