//! Wavefront OBJ and MTL text of a class mesh.
//!
//! Each distinct vertex colour becomes a material (`Kd` diffuse colour) named `m<k>` in order
//! of first use; triangles are written in mesh order, switching material with `usemtl` where
//! the colour changes, so reading the file back gives the same triangles in the same order.
//! Positions and normals are written with the shortest text that reads back to the same
//! `f32`. A Y-up file stores the world point `(x, y, z)` as `(x, z, −y)`, which the loader's
//! Y-up conversion `(x, y, z) ↦ (x, −z, y)` (a quarter turn about X) turns back.

use std::fmt::Write as _;

use crate::mesh::{MeshData, MeshGroups};
use crate::scene::UpAxis;

/// The OBJ and MTL texts of a mesh.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ObjFiles {
    /// The `.obj` text.
    pub obj: String,
    /// The `.mtl` text.
    pub mtl: String,
}

/// Writes `mesh` as OBJ text referring to the material library `mtl_file` (a file name beside
/// the OBJ), and that library's text; with `groups`, each run of a group's triangles under its
/// `g` line (else all under `o <name>`).
#[must_use]
pub fn obj_files(
    mesh: &MeshData,
    groups: Option<&MeshGroups>,
    name: &str,
    mtl_file: &str,
    up: UpAxis,
) -> ObjFiles {
    let mut palette: Vec<[f32; 3]> = Vec::new();
    let mut material = |c: [f32; 3]| match palette.iter().position(|p| *p == c) {
        Some(i) => i,
        None => {
            palette.push(c);
            palette.len() - 1
        }
    };
    let stored = |v: glam::Vec3| match up {
        UpAxis::Z => v,
        UpAxis::Y => glam::Vec3::new(v.x, v.z, -v.y),
    };
    let mut obj = String::with_capacity(mesh.positions.len() * 60);
    let up_name = match up {
        UpAxis::Z => "z",
        UpAxis::Y => "y",
    };
    let _ = writeln!(
        obj,
        "# {name}: {} triangles, {up_name} up, metres",
        mesh.triangle_count()
    );
    let _ = writeln!(obj, "mtllib {mtl_file}");
    let _ = writeln!(obj, "o {name}");
    for p in &mesh.positions {
        let p = stored(*p);
        let _ = writeln!(obj, "v {} {} {}", p.x, p.y, p.z);
    }
    for n in &mesh.normals {
        let n = stored(*n);
        let _ = writeln!(obj, "vn {} {} {}", n.x, n.y, n.z);
    }
    let mut current = None;
    let mut group = None;
    for (k, t) in mesh.indices.chunks_exact(3).enumerate() {
        let of = groups.and_then(|g| g.of(k));
        if of.is_some() && of != group {
            let name = groups
                .and_then(|g| g.names.get(of?))
                .map_or("", String::as_str);
            let _ = writeln!(obj, "g {name}");
            group = of;
            // A new group starts a new model: its material is given again.
            current = None;
        }
        let m = material(mesh.colors[t[0] as usize]);
        if current != Some(m) {
            let _ = writeln!(obj, "usemtl m{m}");
            current = Some(m);
        }
        let (a, b, c) = (t[0] + 1, t[1] + 1, t[2] + 1);
        let _ = writeln!(obj, "f {a}//{a} {b}//{b} {c}//{c}");
    }
    let mut mtl = String::new();
    let _ = writeln!(mtl, "# materials of {name}");
    for (i, [r, g, b]) in palette.iter().enumerate() {
        let _ = writeln!(
            mtl,
            "newmtl m{i}\nKd {r} {g} {b}\nKa 0 0 0\nKs 0 0 0\nillum 1"
        );
    }
    ObjFiles { obj, mtl }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn materials_follow_colour_runs() {
        let mut m = MeshData::default();
        m.push_triangle(Vec3::ZERO, Vec3::X, Vec3::Y, [1.0, 0.0, 0.0]);
        m.push_triangle(Vec3::ZERO, Vec3::Y, Vec3::Z, [0.0, 1.0, 0.0]);
        m.push_triangle(Vec3::ZERO, Vec3::Z, Vec3::X, [1.0, 0.0, 0.0]);
        let f = obj_files(&m, None, "t", "t.mtl", UpAxis::Z);
        let uses: Vec<&str> = f.obj.lines().filter(|l| l.starts_with("usemtl")).collect();
        assert_eq!(uses, ["usemtl m0", "usemtl m1", "usemtl m0"]);
        assert_eq!(f.mtl.matches("newmtl").count(), 2);
        assert!(f.mtl.contains("Kd 0 1 0"));
    }

    #[test]
    fn y_up_stores_z_as_y() {
        let mut m = MeshData::default();
        m.push_triangle(Vec3::ZERO, Vec3::X, Vec3::new(0.0, 2.0, 3.0), [1.0; 3]);
        let f = obj_files(&m, None, "t", "t.mtl", UpAxis::Y);
        assert!(f.obj.lines().any(|l| l == "v 0 3 -2"), "{}", f.obj);
    }

    #[test]
    fn groups_are_written_and_read_back() {
        let (mesh, groups, _) = crate::generate::drawers::drawer_desk("d");
        let f = obj_files(&mesh, Some(&groups), "d", "d.mtl", UpAxis::Z);
        let dir = std::env::temp_dir().join(format!("walkedit-objg-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("d.obj"), &f.obj).unwrap();
        std::fs::write(dir.join("d.mtl"), &f.mtl).unwrap();
        let loaded = crate::asset::load_obj(&dir.join("d.obj"), UpAxis::Z, 1.0).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(loaded.mesh.triangle_count(), mesh.triangle_count());
        let names = |g: &MeshGroups| -> Vec<String> {
            g.of_triangle
                .iter()
                .map(|&i| g.names[i as usize].clone())
                .collect()
        };
        assert_eq!(names(&loaded.groups), names(&groups));
    }
}
