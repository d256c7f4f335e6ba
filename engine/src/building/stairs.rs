//! Stairs: a straight flight filling its footprint, rising in its direction from the storey's
//! floor to the next storey's floor (or by the storey height at the top storey).
//!
//! Step `k` (0-based) is a solid column over the `k`-th of `steps` equal strips of the
//! footprint, from the floor up to `z + (k + 1) · rise / steps`; the last tread is level with
//! the floor above. The mesh is the union of the columns: treads, risers, the two stepped side
//! faces, the back face and the bottom.

use glam::DVec2;

use super::emit::{flat_quad, vertical};
use super::plan::{Direction, Stairs};
use super::planar::PRect;
use crate::mesh::MeshData;

/// The colour of stairs.
pub const STAIRS_COLOR: [f32; 3] = [0.60, 0.47, 0.35];

/// The mesh of `st` rising `rise` from the floor at `z`.
#[must_use]
pub(crate) fn stairs_mesh(st: &Stairs, z: f64, rise: f64) -> MeshData {
    let r = PRect::of(&st.rect);
    let (len, width, ud, vd) = match st.dir {
        Direction::PosX | Direction::NegX => {
            (r.max.x - r.min.x, r.max.y - r.min.y, DVec2::X, DVec2::Y)
        }
        Direction::PosY | Direction::NegY => {
            (r.max.y - r.min.y, r.max.x - r.min.x, DVec2::Y, DVec2::X)
        }
    };
    let ud = match st.dir {
        Direction::NegX | Direction::NegY => -ud,
        _ => ud,
    };
    let at = |u: f64, v: f64| match st.dir {
        Direction::PosX => DVec2::new(r.min.x + u, r.min.y + v),
        Direction::NegX => DVec2::new(r.max.x - u, r.min.y + v),
        Direction::PosY => DVec2::new(r.min.x + v, r.min.y + u),
        Direction::NegY => DVec2::new(r.min.x + v, r.max.y - u),
    };
    let c = STAIRS_COLOR;
    let n = st.steps.max(1);
    let run = len / f64::from(n);
    let riser = rise / f64::from(n);
    let mut m = MeshData::default();
    for k in 0..n {
        let (u0, u1) = (run * f64::from(k), run * f64::from(k + 1));
        let (zb, zt) = (z + riser * f64::from(k), z + riser * f64::from(k + 1));
        flat_quad(
            &mut m,
            [at(u0, 0.0), at(u1, 0.0), at(u1, width), at(u0, width)],
            zt,
            true,
            c,
        );
        vertical(&mut m, at(u0, 0.0), at(u0, width), zb, zt, -ud, c);
        vertical(&mut m, at(u0, 0.0), at(u1, 0.0), z, zt, -vd, c);
        vertical(&mut m, at(u0, width), at(u1, width), z, zt, vd, c);
    }
    vertical(&mut m, at(len, 0.0), at(len, width), z, z + rise, ud, c);
    flat_quad(
        &mut m,
        [at(0.0, 0.0), at(len, 0.0), at(len, width), at(0.0, width)],
        z,
        false,
        c,
    );
    m
}
