//! Frictionless contact forces: the linear complementarity problem of Baraff 1994 solved by
//! projected Gauss–Seidel (thesis §4.2.4).
//!
//! At each contact `i` (point `pᵢ`, unit normal `nᵢ` pushing the body) the force is `fᵢ nᵢ`
//! and the body's normal acceleration there is `aᵢ`. With no velocity (pseudo-static), the
//! accelerations are linear in the forces, `a = A f + b`: for one body of mass `m` and
//! world inverse inertia `I⁻¹` against static obstacles, with `rᵢ = pᵢ − c` from the centre
//! of mass,
//!
//! `Aᵢⱼ = nᵢ·nⱼ / m + (rᵢ × nᵢ)·I⁻¹(rⱼ × nⱼ)`, `bᵢ = nᵢ·F / m + (rᵢ × nᵢ)·I⁻¹ T`
//!
//! for the external force `F` and torque `T` about `c`. The contacts can push but not pull,
//! and push only where the surfaces stay together: `a ≥ 0`, `f ≥ 0`, `aᵢ fᵢ = 0`. `A` is
//! symmetric positive semi-definite, so projected Gauss–Seidel — `fᵢ ← max(0, fᵢ − aᵢ / Aᵢᵢ)`
//! sweep after sweep — converges to forces meeting those conditions (for redundant contacts,
//! such as the four corners of a box on a floor, to one of the many solutions; they all give
//! the same net force). Everything is in `f64`.

use glam::{DMat3, DVec3};

/// The most sweeps [`solve`] makes.
pub const MAX_SWEEPS: u32 = 400;

/// One contact as the solver sees it: the arm from the centre of mass and the unit normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    /// `pᵢ − c`.
    pub arm: DVec3,
    /// The unit normal pushing the body.
    pub normal: DVec3,
}

/// A rigid body's inertial figures in world axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia {
    /// The mass.
    pub mass: f64,
    /// The inverse of the inertia tensor about the centre of mass, in world axes.
    pub inverse_inertia: DMat3,
}

impl Inertia {
    /// The linear and angular acceleration of the body under force `force` and torque
    /// `torque` (about the centre of mass).
    #[must_use]
    pub fn acceleration(&self, force: DVec3, torque: DVec3) -> (DVec3, DVec3) {
        (force / self.mass, self.inverse_inertia * torque)
    }
}

/// The solved forces.
#[derive(Clone, Debug, PartialEq)]
pub struct Forces {
    /// The force magnitude at each contact (`≥ 0`).
    pub magnitudes: Vec<f64>,
    /// The net contact force.
    pub force: DVec3,
    /// The net contact torque about the centre of mass.
    pub torque: DVec3,
    /// Sweeps made.
    pub sweeps: u32,
    /// The largest violation left: `max(−aᵢ, |aᵢ fᵢ| / scale)` over the contacts, as an
    /// acceleration.
    pub residual: f64,
}

/// Solves the contact LCP of one body with contacts `rows` under the external force `force`
/// and torque `torque`, to `tolerance` (an acceleration, m/s²).
#[must_use]
pub fn solve(rows: &[Row], body: &Inertia, force: DVec3, torque: DVec3, tolerance: f64) -> Forces {
    let n = rows.len();
    // Each row's linear and angular response to a unit force.
    let lin: Vec<DVec3> = rows.iter().map(|r| r.normal / body.mass).collect();
    let ang: Vec<DVec3> = rows
        .iter()
        .map(|r| body.inverse_inertia * r.arm.cross(r.normal))
        .collect();
    let jac: Vec<DVec3> = rows.iter().map(|r| r.arm.cross(r.normal)).collect();
    let diag: Vec<f64> = (0..n)
        .map(|i| rows[i].normal.dot(lin[i]) + jac[i].dot(ang[i]))
        .collect();
    let (a0, alpha0) = body.acceleration(force, torque);
    // The body's accelerations under the forces so far, kept up to date.
    let mut a = a0;
    let mut alpha = alpha0;
    let mut f = vec![0.0; n];
    let accel = |a: DVec3, alpha: DVec3, i: usize| rows[i].normal.dot(a) + jac[i].dot(alpha);
    let mut sweeps = 0;
    let mut residual = f64::INFINITY;
    while sweeps < MAX_SWEEPS {
        sweeps += 1;
        for i in 0..n {
            if diag[i] <= 0.0 {
                continue;
            }
            let next = (f[i] - accel(a, alpha, i) / diag[i]).max(0.0);
            let delta = next - f[i];
            if delta != 0.0 {
                f[i] = next;
                a += lin[i] * delta;
                alpha += ang[i] * delta;
            }
        }
        residual = (0..n)
            .map(|i| {
                let ai = accel(a, alpha, i);
                let pushing = if f[i] > 0.0 { ai.abs() } else { 0.0 };
                (-ai).max(pushing)
            })
            .fold(0.0, f64::max);
        if residual <= tolerance {
            break;
        }
    }
    let mut net_force = DVec3::ZERO;
    let mut net_torque = DVec3::ZERO;
    for (r, &fi) in rows.iter().zip(&f) {
        net_force += r.normal * fi;
        net_torque += r.arm.cross(r.normal) * fi;
    }
    Forces {
        magnitudes: f,
        force: net_force,
        torque: net_torque,
        sweeps,
        residual,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_cube() -> Inertia {
        // A 1 m cube of mass 1: I = m/6 on each axis.
        Inertia {
            mass: 1.0,
            inverse_inertia: DMat3::from_diagonal(DVec3::splat(6.0)),
        }
    }

    fn corners_below() -> Vec<Row> {
        [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)]
            .iter()
            .map(|&(x, y)| Row {
                arm: DVec3::new(x, y, -0.5),
                normal: DVec3::Z,
            })
            .collect()
    }

    const G: DVec3 = DVec3::new(0.0, 0.0, -9.81);

    #[test]
    fn a_box_on_the_floor_is_held_up_exactly() {
        let body = unit_cube();
        let out = solve(&corners_below(), &body, G * body.mass, DVec3::ZERO, 1e-9);
        assert!(out.residual <= 1e-9, "{out:?}");
        assert!((out.force - DVec3::new(0.0, 0.0, 9.81)).length() < 1e-6);
        assert!(out.torque.length() < 1e-6);
        assert!(out.magnitudes.iter().all(|&f| f >= 0.0));
    }

    #[test]
    fn contacts_do_not_pull_a_box_lifted_away() {
        let body = unit_cube();
        let up = DVec3::new(0.0, 0.0, 20.0);
        let out = solve(&corners_below(), &body, up, DVec3::ZERO, 1e-9);
        assert!(out.magnitudes.iter().all(|&f| f == 0.0), "{out:?}");
    }

    #[test]
    fn a_box_on_an_incline_keeps_only_the_downhill_acceleration() {
        let body = unit_cube();
        let slope = 20f64.to_radians();
        let n = DVec3::new(-slope.sin(), 0.0, slope.cos());
        let rows: Vec<Row> = corners_below()
            .iter()
            .map(|r| Row {
                arm: r.arm,
                normal: n,
            })
            .collect();
        let out = solve(&rows, &body, G, DVec3::ZERO, 1e-10);
        let (a, alpha) = body.acceleration(G + out.force, out.torque);
        // Along the slope (down +x) g sin θ, none into it, no spin beyond rounding.
        assert!(a.dot(n).abs() < 1e-7, "{a}");
        assert!((a.length() - 9.81 * slope.sin()).abs() < 1e-6, "{a}");
        assert!(alpha.length() < 1e-6);
    }

    #[test]
    fn a_box_on_one_edge_tips_about_it() {
        // Only the two contacts at x = +0.5; the centre is at x = 0 above: it tips towards −x.
        let body = unit_cube();
        let rows: Vec<Row> = corners_below()
            .into_iter()
            .filter(|r| r.arm.x > 0.0)
            .collect();
        let out = solve(&rows, &body, G, DVec3::ZERO, 1e-10);
        let (a, alpha) = body.acceleration(G + out.force, out.torque);
        for r in &rows {
            let at = a + alpha.cross(r.arm);
            assert!(at.dot(r.normal) > -1e-8, "the contacts never sink: {at}");
        }
        assert!(
            alpha.y < -1e-3,
            "turning about +y negatively tips towards −x: {alpha}"
        );
        assert!(
            out.magnitudes.iter().all(|&f| f > 0.0),
            "still pressed: {out:?}"
        );
    }
}
