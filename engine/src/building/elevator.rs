//! Elevators: a movable car (a [`Platform`], not structure) in a shaft (structure).
//!
//! The shaft's footprint is cut out of the slab of every storey whose floor lies above the
//! lowest stop and at or below the highest one, and gives a vertical portal there. The shaft
//! walls stand inside the footprint ([`SHAFT_WALL`] thick) on three sides, from the lowest stop
//! up to the ceiling of the storey of the highest stop. The fourth side is open at every stop.
//!
//! # The open side
//! A plan says nothing about where the landing is, so the open side is the one facing the most
//! open floor on the storey the elevator is declared on: for each side, a point 0.6 m out from
//! its middle is scored by whether it stands on that storey's slabs and then by its distance to
//! the nearest wall centre line; the best side is open (ties: −Y, +X, +Y, −X). A shaft placed
//! against an outer wall or in a room corner thus opens towards the room or corridor.
//!
//! # The car
//! The car's mesh is in local coordinates with its origin at the centre of the car floor's top:
//! a 5 cm floor, walls on the three closed sides and a roof at [`CAR_HEIGHT`]. It stands
//! 2 cm clear of the shaft walls. [`Platform::car_origin`] gives the origin's world position
//! at a stop.

use glam::{DVec2, Vec2, Vec3};

use super::assemble::Prepared;
use super::plan::{Direction, Rect};
use super::planar::{project, PRect};
use super::slabs::{region_prism, SlabColors, SLAB_THICKNESS};
use crate::mesh::MeshData;
use crate::scene::SourcePos;

/// The thickness of shaft walls, in metres (less in very small shafts).
pub const SHAFT_WALL: f32 = 0.1;
/// The height of the car's walls above its floor, in metres.
pub const CAR_HEIGHT: f32 = 2.2;
const CAR_CLEARANCE: f64 = 0.02;
const CAR_FLOOR: f64 = 0.05;
const CAR_WALL: f64 = 0.03;
const SHAFT_COLOR: [f32; 3] = [0.55, 0.56, 0.60];
const CAR_COLOR: [f32; 3] = [0.70, 0.72, 0.75];

/// An elevator car: a platform that moves between its stops.
#[derive(Clone, Debug, PartialEq)]
pub struct Platform {
    /// The car's name (from the `elevator` statement).
    pub name: String,
    /// The storey the statement is in.
    pub storey: usize,
    /// The shaft's footprint.
    pub rect: Rect,
    /// The floor heights it stops at, ascending, without repeats.
    pub stops: Vec<f32>,
    /// The open side of the shaft and car.
    pub open_side: Direction,
    /// The plan position of the car's origin (the centre of its floor).
    pub car_center: Vec2,
    /// The car's mesh in local coordinates (origin at the centre of the car floor's top).
    pub car: MeshData,
    /// Indices of the shaft's pieces in [`super::Structure::pieces`].
    pub shaft: Vec<usize>,
    /// The `elevator` statement.
    pub at: SourcePos,
}

impl Platform {
    /// The world position of the car's origin standing at stop `i`.
    #[must_use]
    pub fn car_origin(&self, i: usize) -> Option<Vec3> {
        self.stops.get(i).map(|&z| self.car_center.extend(z))
    }
}

const SIDES: [Direction; 4] = [
    Direction::NegY,
    Direction::PosX,
    Direction::PosY,
    Direction::NegX,
];

fn outward(d: Direction) -> DVec2 {
    match d {
        Direction::PosX => DVec2::X,
        Direction::NegX => DVec2::NEG_X,
        Direction::PosY => DVec2::Y,
        Direction::NegY => DVec2::NEG_Y,
    }
}

/// The three wall bands of `r` (width `w`) on every side but `open`, not overlapping: the back
/// wall spans the full width, the two side walls run from it to the open side.
fn bands(r: &PRect, open: Direction, w: f64) -> [PRect; 3] {
    let (lo, hi) = (r.min, r.max);
    let rect = |ax: f64, ay: f64, bx: f64, by: f64| {
        PRect::from_corners(DVec2::new(ax, ay), DVec2::new(bx, by))
    };
    match open {
        Direction::PosY => [
            rect(lo.x, lo.y, hi.x, lo.y + w),
            rect(lo.x, lo.y + w, lo.x + w, hi.y),
            rect(hi.x - w, lo.y + w, hi.x, hi.y),
        ],
        Direction::NegY => [
            rect(lo.x, hi.y - w, hi.x, hi.y),
            rect(lo.x, lo.y, lo.x + w, hi.y - w),
            rect(hi.x - w, lo.y, hi.x, hi.y - w),
        ],
        Direction::PosX => [
            rect(lo.x, lo.y, lo.x + w, hi.y),
            rect(lo.x + w, lo.y, hi.x, lo.y + w),
            rect(lo.x + w, hi.y - w, hi.x, hi.y),
        ],
        Direction::NegX => [
            rect(hi.x - w, lo.y, hi.x, hi.y),
            rect(lo.x, lo.y, hi.x - w, lo.y + w),
            rect(lo.x, hi.y - w, hi.x - w, hi.y),
        ],
    }
}

/// `r` shrunk by `closed` on every side but `open`, and by `open_gap` on that one.
fn shrink(r: &PRect, open: Direction, closed: f64, open_gap: f64) -> PRect {
    let by = |d: Direction| if d == open { open_gap } else { closed };
    PRect {
        min: DVec2::new(r.min.x + by(Direction::NegX), r.min.y + by(Direction::NegY)),
        max: DVec2::new(r.max.x - by(Direction::PosX), r.max.y - by(Direction::PosY)),
    }
}

/// The sorted, deduplicated stops of an elevator.
#[must_use]
pub(crate) fn sorted_stops(stops: &[f32]) -> Vec<f32> {
    let mut v = stops.to_vec();
    v.sort_by(f32::total_cmp);
    v.dedup_by(|a, b| (*a - *b).abs() <= 1e-4);
    v
}

/// The platform and shaft mesh of elevator `i` of storey `s`.
#[must_use]
pub(crate) fn elevator(p: &Prepared<'_>, s: usize, i: usize) -> (Platform, MeshData) {
    let st = &p.storeys[s];
    let e = &st.elevators[i];
    let r = PRect::of(&e.rect);
    let stops = sorted_stops(&e.stops);
    let bottom = f64::from(stops.first().copied().unwrap_or(st.z));
    let highest = f64::from(stops.last().copied().unwrap_or(st.z));
    let top_storey = p
        .order
        .sorted
        .iter()
        .rev()
        .copied()
        .find(|&u| f64::from(p.storeys[u].z) <= highest + 1e-3)
        .unwrap_or(s);
    let ts = &p.storeys[top_storey];
    let top = (f64::from(ts.z) + f64::from(ts.height) - f64::from(SLAB_THICKNESS))
        .max(bottom + f64::from(CAR_HEIGHT) + 0.1);

    // The open side.
    let net = &p.networks[s];
    let slabs: Vec<PRect> = st.slabs.iter().map(PRect::of).collect();
    let c = r.center();
    let half = (r.max - r.min) * 0.5;
    let mut best = (SIDES[0], false, f64::NEG_INFINITY);
    for side in SIDES {
        let o = outward(side);
        let probe = c + o * (o.abs().dot(half) + 0.6);
        let on_floor = slabs.iter().any(|sl| sl.contains(probe, 0.0));
        let clearance = net
            .subs
            .iter()
            .map(|sub| {
                let (a, b) = (sub.p0, sub.at(sub.len, 0.0));
                let (t, d) = project(probe, a, b);
                if t < 0.0 {
                    (probe - a).length()
                } else if t > sub.len {
                    (probe - b).length()
                } else {
                    d
                }
            })
            .fold(f64::INFINITY, f64::min);
        let better = (on_floor && !best.1) || (on_floor == best.1 && clearance > best.2);
        if better {
            best = (side, on_floor, clearance);
        }
    }
    let open = best.0;

    let min_dim = (r.max.x - r.min.x).min(r.max.y - r.min.y);
    let w = f64::from(SHAFT_WALL).min(min_dim / 4.0);
    let walls = bands(&r, open, w);
    let shaft = region_prism(
        &walls,
        &[],
        &|q| walls.iter().any(|b| b.contains(q, 0.0)),
        top,
        top - bottom,
        SlabColors {
            top: SHAFT_COLOR,
            bottom: SHAFT_COLOR,
            side: SHAFT_COLOR,
        },
    );

    // The car, in local coordinates.
    let inner = shrink(&r, open, w + CAR_CLEARANCE, CAR_CLEARANCE);
    let centre = inner.center();
    let local = PRect {
        min: inner.min - centre,
        max: inner.max - centre,
    };
    let car_colors = SlabColors {
        top: CAR_COLOR,
        bottom: CAR_COLOR,
        side: CAR_COLOR,
    };
    let car_h = f64::from(CAR_HEIGHT);
    let mut car = region_prism(&[local], &[], &|_| false, 0.0, CAR_FLOOR, car_colors);
    let car_walls = bands(&local, open, CAR_WALL.min(min_dim / 8.0));
    car.append(&region_prism(
        &car_walls,
        &[],
        &|q| car_walls.iter().any(|b| b.contains(q, 0.0)),
        car_h,
        car_h,
        car_colors,
    ));
    car.append(&region_prism(
        &[local],
        &[],
        &|_| false,
        car_h + CAR_FLOOR,
        CAR_FLOOR,
        car_colors,
    ));

    (
        Platform {
            name: e.name.clone(),
            storey: s,
            rect: e.rect,
            stops,
            open_side: open,
            car_center: centre.as_vec2(),
            car,
            shaft: Vec::new(),
            at: e.rect.at,
        },
        shaft,
    )
}
