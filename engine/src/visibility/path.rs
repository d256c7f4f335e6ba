//! [`walk_path`]: a deterministic scripted walk through the rooms of one storey, for benchmarks
//! of visibility and rendering ("a scripted walk through corridors and rooms").
//!
//! The route is a depth-first tour over the storey's door portals between rooms, from the room
//! with the most doors (the corridor, in an office building; the lowest id on a tie), taking
//! doors in ascending portal id: through a door into a room not yet visited, to the room's
//! visit point, on through its other doors, and back out through the door it came by. A door is
//! passed straight across, from [`DOOR_CLEARANCE`] before its centre to as far beyond it.
//! Within a room the walk goes straight from point to point when the segment stays in the
//! room and meets no structure; otherwise it follows the room's plan triangles (through the
//! midpoints of the edges they share), skipping every point it can see past. The tour ends
//! where it began, so longer walks repeat it.
//!
//! The eye is [`EYE_HEIGHT`] above the floor and looks along the direction of travel (pitch 0);
//! cameras are [`WALK_STEP`] apart along the route. A storey without doors gets a slow turn
//! in place in its first room; a storey without rooms (or out of range) gets no cameras.

use std::collections::BTreeMap;

use glam::{Vec2, Vec3};

use crate::building::{CellGraph, CellId, PortalId, PortalKind};
use crate::database::{ProbeTarget, WorldDb};
use crate::geom::Ray;
use crate::view::Camera;

/// Height of the eye above the floor, in metres.
pub const EYE_HEIGHT: f32 = 1.6;

/// Distance between consecutive cameras along the route, in metres.
pub const WALK_STEP: f32 = 0.25;

/// How far before and after a door's centre its crossing starts and ends, in metres.
pub const DOOR_CLEARANCE: f32 = 0.6;

/// Spacing of the samples that check that a straight segment stays in its room, in metres.
const SAMPLE: f32 = 0.1;

/// Yaw step of the turn in place of a storey without doors, in degrees.
const TURN_STEP_DEG: f32 = 3.0;

/// `steps` cameras of a scripted walk through the rooms of storey `storey` (see the module
/// docs).
#[must_use]
pub fn walk_path(db: &WorldDb, storey: usize, steps: usize) -> Vec<Camera> {
    let Some(plan) = db.scene.ast.storeys.get(storey) else {
        return Vec::new();
    };
    let graph = &db.cells;
    let floor = plan.z;
    let z = floor + EYE_HEIGHT;
    let is_room = |c: CellId| {
        graph
            .cells
            .get(c.index())
            .is_some_and(|cell| cell.storey == storey && !cell.outdoors)
    };
    let rooms: Vec<CellId> = (0..graph.cells.len())
        .map(|c| CellId(u32::try_from(c).unwrap_or(u32::MAX)))
        .filter(|&c| is_room(c))
        .collect();
    let doors = |c: CellId| -> Vec<(PortalId, CellId)> {
        graph
            .neighbours(c)
            .filter(|&(p, other)| {
                other != c && is_room(other) && graph.portals[p.index()].kind == PortalKind::Door
            })
            .collect()
    };
    // The start: most doors, then lowest id.
    let Some(&start) = rooms
        .iter()
        .max_by(|&&a, &&b| doors(a).len().cmp(&doors(b).len()).then_with(|| b.cmp(&a)))
    else {
        return Vec::new();
    };
    let route = Route { db, graph, z };
    let mut points = Vec::new();
    let mut visited = vec![false; graph.cells.len()];
    visited[start.index()] = true;
    let mut crossings = Vec::new();
    tour(start, &doors, &mut visited, &mut crossings);
    if crossings.is_empty() {
        let eye = route.visit_point(start);
        return (0..steps)
            .map(|k| {
                #[allow(clippy::cast_precision_loss)]
                let yaw = (k as f32 * TURN_STEP_DEG) % 360.0;
                Camera::new(eye, yaw, 0.0)
            })
            .collect();
    }
    // Waypoints: each crossing, with the visit point of each room entered for the first time.
    let mut here = start;
    let mut entered = vec![false; graph.cells.len()];
    entered[start.index()] = true;
    points.push(route.visit_point(start));
    for &(p, from, to) in &crossings {
        debug_assert_eq!(from, here);
        let (before, centre, after) = route.door_crossing(p, to);
        route.push_within(from, &mut points, before);
        points.push(centre);
        points.push(after);
        here = to;
        if !entered[to.index()] {
            entered[to.index()] = true;
            route.push_within(to, &mut points, route.visit_point(to));
        }
    }
    let first = points[0];
    route.push_within(here, &mut points, first);
    sample(&points, steps)
}

/// The depth-first tour from `cell`: each crossing as (portal, from, to).
fn tour(
    cell: CellId,
    doors: &dyn Fn(CellId) -> Vec<(PortalId, CellId)>,
    visited: &mut [bool],
    crossings: &mut Vec<(PortalId, CellId, CellId)>,
) {
    for (p, next) in doors(cell) {
        if !visited[next.index()] {
            visited[next.index()] = true;
            crossings.push((p, cell, next));
            tour(next, doors, visited, crossings);
            crossings.push((p, next, cell));
        }
    }
}

/// `steps` cameras every [`WALK_STEP`] along the closed polyline `points`.
fn sample(points: &[Vec3], steps: usize) -> Vec<Camera> {
    let segments: Vec<(Vec3, Vec3, f32)> = points
        .iter()
        .zip(points.iter().cycle().skip(1))
        .map(|(&a, &b)| (a, b, a.distance(b)))
        .filter(|s| s.2 > 1e-4)
        .collect();
    let total: f32 = segments.iter().map(|s| s.2).sum();
    if segments.is_empty() || total <= 0.0 {
        return Vec::new();
    }
    let mut out = Vec::with_capacity(steps);
    let mut seg = 0;
    let mut into = 0.0f32;
    while out.len() < steps {
        let (a, b, len) = segments[seg];
        if into > len {
            into -= len;
            seg = (seg + 1) % segments.len();
            continue;
        }
        let d = b - a;
        let yaw = d.y.atan2(d.x).to_degrees();
        out.push(Camera::new(a + d * (into / len), yaw, 0.0));
        into += WALK_STEP;
    }
    out
}

/// Routing within the rooms of one storey at eye height `z`.
struct Route<'a> {
    db: &'a WorldDb,
    graph: &'a CellGraph,
    z: f32,
}

impl Route<'_> {
    /// The eye point before, at and after door `p` going into `to`.
    fn door_crossing(&self, p: PortalId, to: CellId) -> (Vec3, Vec3, Vec3) {
        let portal = &self.graph.portals[p.index()];
        let mut n = portal.normal().truncate().normalize_or_zero();
        if to != portal.b {
            n = -n;
        }
        let c = portal.center().truncate();
        let at = |q: Vec2| q.extend(self.z);
        (
            at(c - n * DOOR_CLEARANCE),
            at(c),
            at(c + n * DOOR_CLEARANCE),
        )
    }

    /// A point well inside `cell`: its box's centre when that is in the cell and clear of
    /// structure, else the centroid of its largest plan triangle.
    fn visit_point(&self, cell: CellId) -> Vec3 {
        let c = &self.graph.cells[cell.index()];
        let centre = c.bounds.center().truncate().extend(self.z);
        if self.graph.cell_at(centre) == Some(cell) && !self.in_structure(centre) {
            return centre;
        }
        c.triangles
            .iter()
            .max_by(|a, b| area(a).total_cmp(&area(b)))
            .map_or(centre, |t| ((t[0] + t[1] + t[2]) / 3.0).extend(self.z))
    }

    /// Whether a piece of structure holds `p` (a short upward probe meets one from inside).
    fn in_structure(&self, p: Vec3) -> bool {
        let exclude = |id: u32| !matches!(ProbeTarget::from_id(id), ProbeTarget::Structure(_));
        self.db
            .spatial
            .first_hit(&Ray::new(p, Vec3::Z), f32::MAX, &exclude)
            .and_then(|hit| match ProbeTarget::from_id(hit.id) {
                ProbeTarget::Structure(i) => self.db.structure.pieces.get(i).map(|piece| {
                    let [a, b, c] = piece.mesh.triangle(hit.triangle as usize);
                    (b - a).cross(c - a).z > 0.0
                }),
                _ => None,
            })
            .unwrap_or(false)
    }

    /// Whether the straight segment `a`–`b` stays in `cell` and meets no structure.
    fn clear(&self, cell: CellId, a: Vec3, b: Vec3) -> bool {
        let len = a.distance(b);
        #[allow(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            clippy::cast_precision_loss
        )]
        let n = ((len / SAMPLE).ceil() as usize).max(1);
        #[allow(clippy::cast_precision_loss)]
        let in_cell = (0..=n).all(|k| {
            let p = a.lerp(b, k as f32 / n as f32);
            self.graph.cell_at(p) == Some(cell)
        });
        let exclude = |id: u32| !matches!(ProbeTarget::from_id(id), ProbeTarget::Structure(_));
        in_cell && (len < 1e-4 || !self.db.spatial.any_hit(&Ray::new(a, b - a), 1.0, &exclude))
    }

    /// Appends to `points` the way from its last point to `goal` within `cell`, `goal`
    /// included.
    fn push_within(&self, cell: CellId, points: &mut Vec<Vec3>, goal: Vec3) {
        let Some(&from) = points.last() else {
            points.push(goal);
            return;
        };
        if self.clear(cell, from, goal) {
            points.push(goal);
            return;
        }
        let mut way = self.triangle_way(cell, from, goal);
        way.push(goal);
        // String pulling: from each point, on to the furthest point of the way in clear view.
        let mut at = from;
        let mut i = 0;
        while i < way.len() {
            let next = (i..way.len())
                .rev()
                .find(|&j| self.clear(cell, at, way[j]))
                .unwrap_or(i);
            at = way[next];
            points.push(at);
            i = next + 1;
        }
    }

    /// The midpoints of the shared edges along a shortest (fewest triangles) path over the
    /// plan triangles of `cell` from the one holding `a` to the one holding `b`.
    fn triangle_way(&self, cell: CellId, a: Vec3, b: Vec3) -> Vec<Vec3> {
        let tris = &self.graph.cells[cell.index()].triangles;
        let key = |p: Vec2| {
            #[allow(clippy::cast_possible_truncation)]
            let q = |v: f32| (f64::from(v) * 1e4).round() as i64;
            (q(p.x), q(p.y))
        };
        let mut edges: BTreeMap<(Key, Key), Vec<usize>> = BTreeMap::new();
        for (t, tri) in tris.iter().enumerate() {
            for e in 0..3 {
                let (p, q) = (key(tri[e]), key(tri[(e + 1) % 3]));
                edges.entry((p.min(q), p.max(q))).or_default().push(t);
            }
        }
        let mut adjacent: Vec<Vec<(usize, Vec2)>> = vec![Vec::new(); tris.len()];
        for (t, tri) in tris.iter().enumerate() {
            for e in 0..3 {
                let (p, q) = (tri[e], tri[(e + 1) % 3]);
                let (kp, kq) = (key(p), key(q));
                for &u in &edges[&(kp.min(kq), kp.max(kq))] {
                    if u != t {
                        adjacent[t].push((u, (p + q) * 0.5));
                    }
                }
            }
        }
        let nearest = |p: Vec2| {
            (0..tris.len()).min_by(|&i, &j| {
                let ci = (tris[i][0] + tris[i][1] + tris[i][2]) / 3.0;
                let cj = (tris[j][0] + tris[j][1] + tris[j][2]) / 3.0;
                let inside = |t: usize| contains(&tris[t], p);
                inside(j)
                    .cmp(&inside(i))
                    .then(ci.distance_squared(p).total_cmp(&cj.distance_squared(p)))
            })
        };
        let (Some(s), Some(g)) = (nearest(a.truncate()), nearest(b.truncate())) else {
            return Vec::new();
        };
        // Breadth first over triangles.
        let mut came: Vec<Option<(usize, Vec2)>> = vec![None; tris.len()];
        let mut seen = vec![false; tris.len()];
        seen[s] = true;
        let mut queue = std::collections::VecDeque::from([s]);
        while let Some(t) = queue.pop_front() {
            if t == g {
                break;
            }
            for &(u, mid) in &adjacent[t] {
                if !seen[u] {
                    seen[u] = true;
                    came[u] = Some((t, mid));
                    queue.push_back(u);
                }
            }
        }
        let mut way = Vec::new();
        let mut t = g;
        while let Some((prev, mid)) = came[t] {
            way.push(mid.extend(self.z));
            t = prev;
        }
        way.reverse();
        way
    }
}

/// A plan point rounded to 0.1 mm, to match the corners of neighbouring triangles.
type Key = (i64, i64);

fn area(t: &[Vec2; 3]) -> f32 {
    (t[1] - t[0]).perp_dot(t[2] - t[0]).abs() * 0.5
}

fn contains(t: &[Vec2; 3], p: Vec2) -> bool {
    let s = (t[1] - t[0]).perp_dot(t[2] - t[0]).signum();
    (0..3).all(|i| (t[(i + 1) % 3] - t[i]).perp_dot(p - t[i]) * s >= -1e-6)
}
