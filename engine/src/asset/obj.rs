//! Classes from OBJ/MTL files, through `tobj`.
//!
//! Faces are triangulated, `up=y` files are turned Z-up (a rotation of +90° about X:
//! `(x, y, z) → (x, −z, y)`), `scale=` is applied, normals are computed (area-weighted) when the
//! file has none, and each vertex takes the MTL diffuse colour of its face's material. A file
//! that cannot be read, cannot be parsed, has non-finite coordinates or no non-degenerate
//! triangle is an error; a missing MTL library is a warning (the mesh is grey).

use std::path::Path;

use glam::Vec3;

use crate::mesh::{MeshData, MeshGroups};
use crate::scene::UpAxis;

/// The colour of faces without a material (or whose MTL could not be loaded).
pub const DEFAULT_COLOR: [f32; 3] = [0.7, 0.7, 0.7];

/// Why an OBJ file could not be turned into a class mesh.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum ObjError {
    /// The file could not be opened or read.
    #[error("cannot read OBJ file `{path}`")]
    Unreadable {
        /// The file.
        path: String,
    },
    /// `tobj` rejected the contents.
    #[error("OBJ file `{path}` is malformed ({reason})")]
    Malformed {
        /// The file.
        path: String,
        /// tobj's reason.
        reason: String,
    },
    /// A coordinate is NaN or infinite.
    #[error("OBJ file `{path}` has a non-finite vertex coordinate")]
    NonFinite {
        /// The file.
        path: String,
    },
    /// Nothing drawable is left.
    #[error("OBJ file `{path}` has no non-degenerate triangle")]
    Empty {
        /// The file.
        path: String,
    },
}

/// A loaded OBJ mesh and the warnings met on the way.
#[derive(Debug)]
pub struct LoadedObj {
    /// The mesh in class-local coordinates (Z up, scaled).
    pub mesh: MeshData,
    /// Non-fatal problems (missing MTL, dropped degenerate triangles).
    pub warnings: Vec<String>,
    /// The `o`/`g` group of each triangle (a file without names has one group, `unnamed_object`).
    pub groups: MeshGroups,
}

/// Loads an OBJ file as one class mesh.
pub fn load_obj(path: &Path, up: UpAxis, scale: f32) -> Result<LoadedObj, ObjError> {
    let shown = path.display().to_string();
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ..tobj::LoadOptions::default()
    };
    let (models, materials) = tobj::load_obj(path, &options).map_err(|e| match e {
        tobj::LoadError::OpenFileFailed | tobj::LoadError::ReadError => ObjError::Unreadable {
            path: shown.clone(),
        },
        other => ObjError::Malformed {
            path: shown.clone(),
            reason: other.to_string(),
        },
    })?;
    let mut warnings = Vec::new();
    let materials = materials.unwrap_or_else(|e| {
        warnings.push(format!(
            "{shown}: material library not loaded ({e}); faces are grey"
        ));
        Vec::new()
    });
    let convert = |x: f32, y: f32, z: f32| -> Vec3 {
        let p = match up {
            UpAxis::Z => Vec3::new(x, y, z),
            UpAxis::Y => Vec3::new(x, -z, y),
        };
        p * scale
    };
    let mut mesh = MeshData::default();
    let mut groups = MeshGroups::default();
    let mut dropped = 0usize;
    for model in &models {
        let m = &model.mesh;
        let color = m
            .material_id
            .and_then(|id| materials.get(id))
            .and_then(|mat| mat.diffuse)
            .unwrap_or(DEFAULT_COLOR);
        let positions: Vec<Vec3> = m
            .positions
            .chunks_exact(3)
            .map(|p| convert(p[0], p[1], p[2]))
            .collect();
        if positions.iter().any(|p| !p.is_finite()) {
            return Err(ObjError::NonFinite { path: shown });
        }
        let has_normals = m.normals.len() == m.positions.len();
        let normals: Vec<Vec3> = if has_normals {
            m.normals
                .chunks_exact(3)
                .map(|n| (convert(n[0], n[1], n[2]) * scale.signum()).normalize_or_zero())
                .collect()
        } else {
            vec![Vec3::ZERO; positions.len()]
        };
        let base = mesh.positions.len() as u32;
        let mut indices = Vec::with_capacity(m.indices.len());
        for tri in m.indices.chunks_exact(3) {
            if tri.iter().any(|&i| i as usize >= positions.len()) {
                return Err(ObjError::Malformed {
                    path: shown,
                    reason: "a face index is out of range".into(),
                });
            }
            let [a, b, c] = [0, 1, 2].map(|k| positions[tri[k] as usize]);
            if (b - a).cross(c - a).length_squared() <= 0.0 {
                dropped += 1;
                continue;
            }
            indices.extend(tri.iter().map(|&i| i + base));
        }
        groups.push(&model.name, indices.len() / 3);
        mesh.positions.extend(positions);
        mesh.normals.extend(normals);
        mesh.colors
            .extend(std::iter::repeat_n(color, m.positions.len() / 3));
        mesh.indices.extend(indices);
        if !has_normals {
            compute_normals(&mut mesh, base as usize);
        }
    }
    if dropped > 0 {
        warnings.push(format!("{shown}: dropped {dropped} degenerate triangle(s)"));
    }
    if mesh.indices.is_empty() {
        return Err(ObjError::Empty { path: shown });
    }
    // Vertices whose normal came out zero (only on degenerate faces) get +Z.
    for n in &mut mesh.normals {
        if *n == Vec3::ZERO {
            *n = Vec3::Z;
        }
    }
    Ok(LoadedObj {
        mesh,
        warnings,
        groups,
    })
}

/// Area-weighted vertex normals for the vertices from `first` on.
fn compute_normals(mesh: &mut MeshData, first: usize) {
    for tri in mesh.indices.chunks_exact(3) {
        if (tri[0] as usize) < first {
            continue;
        }
        let [a, b, c] = [0, 1, 2].map(|k| mesh.positions[tri[k] as usize]);
        let n = (b - a).cross(c - a);
        for &i in tri {
            mesh.normals[i as usize] += n;
        }
    }
    for n in &mut mesh.normals[first..] {
        *n = n.normalize_or_zero();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp_dir(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("walkedit-obj-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn y_up_quad_with_material_becomes_z_up_coloured_triangles() {
        let dir = temp_dir("quad");
        std::fs::write(dir.join("m.mtl"), "newmtl red\nKd 1 0 0\n").unwrap();
        std::fs::write(
            dir.join("q.obj"),
            "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 2 0\nv 0 2 0\nusemtl red\nf 1 2 3 4\n",
        )
        .unwrap();
        let loaded = load_obj(&dir.join("q.obj"), UpAxis::Y, 2.0).unwrap();
        let m = &loaded.mesh;
        assert_eq!(m.triangle_count(), 2);
        let b = m.bounds();
        // y (0..2) became z (0..4) after scale 2; the quad faced +Z in Y-up terms → now −Y.
        assert_eq!((b.min.z, b.max.z), (0.0, 4.0));
        assert_eq!((b.min.y, b.max.y), (0.0, 0.0));
        assert!(m.colors.iter().all(|c| *c == [1.0, 0.0, 0.0]));
        for n in &m.normals {
            assert!((n.length() - 1.0).abs() < 1e-5);
            assert!(n.y.abs() > 0.99, "computed normal {n}");
        }
        assert!(loaded.warnings.is_empty());
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn bad_files_are_errors_and_missing_mtl_a_warning() {
        let dir = temp_dir("bad");
        assert!(matches!(
            load_obj(&dir.join("none.obj"), UpAxis::Z, 1.0),
            Err(ObjError::Unreadable { .. })
        ));
        std::fs::write(dir.join("flat.obj"), "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n").unwrap();
        assert!(matches!(
            load_obj(&dir.join("flat.obj"), UpAxis::Z, 1.0),
            Err(ObjError::Empty { .. })
        ));
        std::fs::write(dir.join("bad.obj"), "v 0 0 zz\nf 1 2 3\n").unwrap();
        assert!(load_obj(&dir.join("bad.obj"), UpAxis::Z, 1.0).is_err());
        std::fs::write(
            dir.join("nomtl.obj"),
            "mtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        )
        .unwrap();
        let loaded = load_obj(&dir.join("nomtl.obj"), UpAxis::Z, 1.0).unwrap();
        assert_eq!(loaded.mesh.triangle_count(), 1);
        assert_eq!(loaded.warnings.len(), 1, "{:?}", loaded.warnings);
        std::fs::remove_dir_all(dir).unwrap();
    }
}
