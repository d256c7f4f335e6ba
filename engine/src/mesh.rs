//! Triangle meshes of object classes and structure.

use glam::Vec3;

use crate::geom::Aabb;

/// An indexed triangle mesh with per-vertex normals and colours (the MTL diffuse colour).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeshData {
    /// Vertex positions (local coordinates, Z up).
    pub positions: Vec<Vec3>,
    /// Unit vertex normals, one per position.
    pub normals: Vec<Vec3>,
    /// Linear RGB diffuse colour, one per position.
    pub colors: Vec<[f32; 3]>,
    /// Three indices per triangle.
    pub indices: Vec<u32>,
}

impl MeshData {
    /// Number of triangles.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// The corners of triangle `i`.
    #[must_use]
    pub fn triangle(&self, i: usize) -> [Vec3; 3] {
        let t = &self.indices[i * 3..i * 3 + 3];
        [
            self.positions[t[0] as usize],
            self.positions[t[1] as usize],
            self.positions[t[2] as usize],
        ]
    }

    /// The bounding box of the vertices.
    #[must_use]
    pub fn bounds(&self) -> Aabb {
        Aabb::from_points(self.positions.iter().copied())
    }

    /// Appends `other`, offsetting its indices.
    pub fn append(&mut self, other: &MeshData) {
        let base = u32::try_from(self.positions.len()).expect("mesh too large for u32 indices");
        self.positions.extend_from_slice(&other.positions);
        self.normals.extend_from_slice(&other.normals);
        self.colors.extend_from_slice(&other.colors);
        self.indices.extend(other.indices.iter().map(|i| i + base));
    }

    /// Adds a flat-shaded triangle (its own three vertices with the face normal).
    pub fn push_triangle(&mut self, a: Vec3, b: Vec3, c: Vec3, color: [f32; 3]) {
        let normal = (b - a).cross(c - a).normalize_or_zero();
        let base = u32::try_from(self.positions.len()).expect("mesh too large for u32 indices");
        self.positions.extend([a, b, c]);
        self.normals.extend([normal; 3]);
        self.colors.extend([color; 3]);
        self.indices.extend([base, base + 1, base + 2]);
    }

    /// Adds a flat-shaded planar quad `a b c d` (counter-clockwise seen from its front).
    pub fn push_quad(&mut self, a: Vec3, b: Vec3, c: Vec3, d: Vec3, color: [f32; 3]) {
        let normal = (b - a).cross(d - a).normalize_or_zero();
        let base = u32::try_from(self.positions.len()).expect("mesh too large for u32 indices");
        self.positions.extend([a, b, c, d]);
        self.normals.extend([normal; 4]);
        self.colors.extend([color; 4]);
        self.indices
            .extend([base, base + 1, base + 2, base, base + 2, base + 3]);
    }

    /// Adds the six faces of an axis-aligned box.
    pub fn push_box(&mut self, b: &Aabb, color: [f32; 3]) {
        let [p000, p100, p010, p110, p001, p101, p011, p111] = b.corners();
        self.push_quad(p000, p010, p110, p100, color); // bottom (−Z)
        self.push_quad(p001, p101, p111, p011, color); // top (+Z)
        self.push_quad(p000, p100, p101, p001, color); // −Y
        self.push_quad(p010, p011, p111, p110, color); // +Y
        self.push_quad(p000, p001, p011, p010, color); // −X
        self.push_quad(p100, p110, p111, p101, color); // +X
    }

    /// Whether every index is in range and every triangle has non-zero area.
    #[must_use]
    pub fn degenerate_triangles(&self) -> usize {
        (0..self.triangle_count())
            .filter(|&i| {
                let [a, b, c] = self.triangle(i);
                (b - a).cross(c - a).length_squared() <= f32::EPSILON * 1e-4
            })
            .count()
    }

    /// The triangles `keep` admits (by triangle index), with only the vertices they use.
    #[must_use]
    pub fn subset(&self, keep: impl Fn(usize) -> bool) -> MeshData {
        let mut out = MeshData::default();
        let mut remap = vec![u32::MAX; self.positions.len()];
        for t in (0..self.triangle_count()).filter(|&t| keep(t)) {
            for &i in &self.indices[t * 3..t * 3 + 3] {
                let i = i as usize;
                if remap[i] == u32::MAX {
                    remap[i] = u32::try_from(out.positions.len())
                        .expect("a subset is no larger than its mesh");
                    out.positions.push(self.positions[i]);
                    out.normals.push(self.normals[i]);
                    out.colors.push(self.colors[i]);
                }
                out.indices.push(remap[i]);
            }
        }
        out
    }
}

/// The named groups of a mesh's triangles (OBJ `o`/`g` names): what a `joint` names as a part.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct MeshGroups {
    /// The group names, in the order first met.
    pub names: Vec<String>,
    /// The group (index into `names`) of each triangle; empty when the mesh has no groups.
    pub of_triangle: Vec<u32>,
}

impl MeshGroups {
    /// The index of the group called `name`.
    #[must_use]
    pub fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// The group of triangle `t` (none for a mesh without groups).
    #[must_use]
    pub fn of(&self, t: usize) -> Option<usize> {
        self.of_triangle.get(t).map(|&g| g as usize)
    }

    /// Adds `count` triangles of group `name` (made when first met).
    pub fn push(&mut self, name: &str, count: usize) {
        let g = self.index(name).unwrap_or_else(|| {
            self.names.push(name.to_owned());
            self.names.len() - 1
        });
        let g = u32::try_from(g).expect("fewer than 2^32 groups");
        self.of_triangle.extend(std::iter::repeat_n(g, count));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_box_has_twelve_outward_triangles() {
        let mut m = MeshData::default();
        let b = Aabb::from_corners(Vec3::ZERO, Vec3::new(1.0, 2.0, 3.0));
        m.push_box(&b, [1.0; 3]);
        assert_eq!(m.triangle_count(), 12);
        assert_eq!(m.bounds(), b);
        let c = b.center();
        for i in 0..12 {
            let [p, q, r] = m.triangle(i);
            let n = (q - p).cross(r - p);
            assert!(
                n.dot((p + q + r) / 3.0 - c) > 0.0,
                "triangle {i} faces inward"
            );
        }
    }
}
