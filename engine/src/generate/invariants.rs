//! Checks that a generated scene is physically plausible: every instance rests where its
//! behaviour says it belongs and nothing intersects.
//!
//! World bounds of an instance are its class mesh's bounds (or a primitive's declared box)
//! under [`InstanceDef::placement`]. The checks, in the order violations are reported:
//!
//! 1. instance names are unique and every class referenced exists;
//! 2. every instance has a support: objects under pseudo-gravity stand on a slab top (at the
//!    storey's z, over a slab and clear of its holes) or on an upward-facing face of another
//!    object's mesh, under the centre of their bottom; ceiling fixtures (`anti-gravity`) have
//!    their top at the ceiling ([`super::ceiling`]) under a slab of the storey above; wall
//!    objects (`on-wall`) have their back (local −Y) flush on a wall face, along the wall,
//!    clear of its openings, above the floor and below the ceiling;
//! 3. no instance cuts more than 1 mm into a wall's solid (centre line ± thickness/2, full
//!    storey height, minus door and window openings), a flight of stairs or an elevator shaft;
//! 4. no two instances' bounds overlap by more than 1 mm unless one rests on the other
//!    (directly or through a chain of supports).
//!
//! Support relations hold to 0.1 mm.

use std::borrow::Cow;
use std::collections::{BTreeSet, HashMap};

use glam::{Affine3A, Vec2, Vec3, Vec3A};

use crate::building::plan::{OpeningKind, Rect, Storey, Wall};
use crate::geom::Aabb;
use crate::mesh::MeshData;
use crate::scene::{ClassSource, SceneAst};

use super::{ceiling, primitive_bounds, primitive_mesh, Generated};

/// How far apart two surfaces may be and still touch.
pub const TOUCH: f32 = 1e-4;
/// How deep two solids may overlap before it counts.
pub const OVERLAP: f32 = 1e-3;

/// The first thing found wrong, naming the instance.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Violation {
    /// Two instances share a name.
    #[error("instance name `{0}` is used more than once")]
    DuplicateName(String),
    /// An instance names a class that is not declared.
    #[error("instance `{instance}` is of undeclared class `{class}`")]
    UnknownClass {
        /// The instance.
        instance: String,
        /// The class it names.
        class: String,
    },
    /// An instance rests on nothing.
    #[error("instance `{instance}` does not rest on anything: {why}")]
    Unsupported {
        /// The instance.
        instance: String,
        /// What was looked for.
        why: String,
    },
    /// An instance cuts into structure.
    #[error("instance `{instance}` cuts {depth} m into {what}")]
    InStructure {
        /// The instance.
        instance: String,
        /// The wall, stairs or shaft.
        what: String,
        /// The smallest overlap over the separating axes.
        depth: f32,
    },
    /// Two instances overlap though neither rests on the other.
    #[error("instances `{a}` and `{b}` overlap by {depth} m")]
    Overlap {
        /// The first (in statement order).
        a: String,
        /// The second.
        b: String,
        /// The smallest overlap over the axes.
        depth: f32,
    },
}

/// What a scene that passed was found to contain.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Report {
    /// Instances checked.
    pub instances: usize,
    /// Standing on a slab.
    pub on_floor: usize,
    /// Resting on another object.
    pub on_objects: usize,
    /// Flush on a wall.
    pub on_walls: usize,
    /// Hanging from a ceiling.
    pub on_ceilings: usize,
    /// Triangles of all instances (each counts its class mesh).
    pub triangles: usize,
}

/// What an instance rests on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Support {
    Floor,
    Object(usize),
    Wall,
    Ceiling,
}

/// How a class expects to be supported, from its behaviour's associations.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Expect {
    Gravity,
    Wall,
    Ceiling,
}

struct Class<'a> {
    mesh: Cow<'a, MeshData>,
    bounds: Aabb,
    expect: Expect,
    /// Unit normals of the mesh's triangles.
    normals: Vec<Vec3>,
}

struct Inst {
    placement: Affine3A,
    inverse: Affine3A,
    bounds: Aabb,
    class: usize,
}

/// A solid part of a wall: along the centre line from `s0` to `s1` (distances from `a`), from
/// `z0` to `z1`.
struct Piece {
    a: Vec2,
    u: Vec2,
    t: f32,
    s0: f32,
    s1: f32,
    z0: f32,
    z1: f32,
    bounds: Aabb,
}

/// Checks the scene; `Ok` with counts, or the first violation.
///
/// # Errors
/// The first [`Violation`] found.
pub fn check(g: &Generated) -> Result<Report, Violation> {
    check_ast(&g.ast, |name| g.mesh(name))
}

/// Checks a scene given its AST and the meshes of its mesh classes.
///
/// # Errors
/// The first [`Violation`] found.
pub fn check_ast<'a>(
    ast: &'a SceneAst,
    mesh_of: impl Fn(&str) -> Option<&'a MeshData>,
) -> Result<Report, Violation> {
    let mut class_index = HashMap::new();
    let mut classes = Vec::new();
    for c in &ast.classes {
        let mesh = match &c.source {
            ClassSource::Mesh { .. } => match mesh_of(&c.name) {
                Some(m) => Cow::Borrowed(m),
                None => continue,
            },
            src => Cow::Owned(primitive_mesh(src).expect("a primitive")),
        };
        let bounds = primitive_bounds(&c.source).unwrap_or_else(|| mesh.bounds());
        let assoc = ast
            .behaviors
            .iter()
            .rev()
            .find(|b| b.class == c.name)
            .map(|b| b.associations.clone())
            .unwrap_or_default();
        let expect = if assoc.iter().any(|a| a == "on-wall") {
            Expect::Wall
        } else if assoc.iter().any(|a| a == "anti-gravity") {
            Expect::Ceiling
        } else {
            Expect::Gravity
        };
        let normals = (0..mesh.triangle_count())
            .map(|i| {
                let [a, b, c] = mesh.triangle(i);
                (b - a).cross(c - a).normalize_or_zero()
            })
            .collect();
        class_index.insert(c.name.as_str(), classes.len());
        classes.push(Class {
            mesh,
            bounds,
            expect,
            normals,
        });
    }

    let mut names = BTreeSet::new();
    let mut insts = Vec::with_capacity(ast.instances.len());
    let mut report = Report {
        instances: ast.instances.len(),
        ..Report::default()
    };
    for i in &ast.instances {
        if !names.insert(i.name.as_str()) {
            return Err(Violation::DuplicateName(i.name.clone()));
        }
        let Some(&class) = class_index.get(i.class.as_str()) else {
            return Err(Violation::UnknownClass {
                instance: i.name.clone(),
                class: i.class.clone(),
            });
        };
        let placement = i.placement();
        report.triangles += classes[class].mesh.triangle_count();
        insts.push(Inst {
            placement,
            inverse: placement.inverse(),
            bounds: classes[class].bounds.transformed(&placement),
            class,
        });
    }

    let grid = Grid::new(insts.iter().map(|i| &i.bounds));
    let mut supports = Vec::with_capacity(insts.len());
    for (k, inst) in insts.iter().enumerate() {
        let name = &ast.instances[k].name;
        let found = match classes[inst.class].expect {
            Expect::Gravity => on_floor(ast, inst)
                .then_some(Support::Floor)
                .or_else(|| on_object(k, &insts, &classes, &grid).map(Support::Object)),
            Expect::Ceiling => on_ceiling(ast, inst).then_some(Support::Ceiling),
            Expect::Wall => on_wall(ast, inst, &classes[inst.class]).then_some(Support::Wall),
        };
        let Some(s) = found else {
            let why = match classes[inst.class].expect {
                Expect::Gravity => format!(
                    "no slab top or object top at z = {} under ({}, {})",
                    inst.bounds.min.z,
                    inst.bounds.center().x,
                    inst.bounds.center().y
                ),
                Expect::Ceiling => format!("no ceiling at its top z = {}", inst.bounds.max.z),
                Expect::Wall => "its back is not flush on a wall face clear of openings".into(),
            };
            return Err(Violation::Unsupported {
                instance: name.clone(),
                why,
            });
        };
        match s {
            Support::Floor => report.on_floor += 1,
            Support::Object(_) => report.on_objects += 1,
            Support::Wall => report.on_walls += 1,
            Support::Ceiling => report.on_ceilings += 1,
        }
        supports.push(s);
    }

    let pieces: Vec<(usize, usize, Piece)> =
        ast.storeys
            .iter()
            .enumerate()
            .flat_map(|(si, s)| {
                s.walls.iter().enumerate().flat_map(move |(wi, w)| {
                    wall_pieces(s, w).into_iter().map(move |p| (si, wi, p))
                })
            })
            .collect();
    let mut solids: Vec<(String, Aabb)> = Vec::new();
    for s in &ast.storeys {
        for (n, st) in s.stairs.iter().enumerate() {
            solids.push((
                format!("stairs {n} of storey `{}`", s.name),
                prism(&st.rect, s.z, s.z + s.height),
            ));
        }
        for e in &s.elevators {
            let lo = e.stops.first().copied().unwrap_or(s.z);
            let hi = e.stops.last().copied().unwrap_or(s.z) + s.height;
            solids.push((
                format!("the shaft of elevator `{}`", e.name),
                prism(&e.rect, lo, hi),
            ));
        }
    }

    let piece_grid = Grid::new(pieces.iter().map(|(_, _, p)| &p.bounds));
    let mut seen = vec![usize::MAX; insts.len()];
    let mut seen_piece = vec![usize::MAX; pieces.len()];
    for (k, inst) in insts.iter().enumerate() {
        let name = &ast.instances[k].name;
        let mut near: Vec<usize> = Vec::new();
        for cell in piece_grid.cells(&inst.bounds) {
            for &q in piece_grid.at(cell) {
                if seen_piece[q] != k {
                    seen_piece[q] = k;
                    near.push(q);
                }
            }
        }
        near.sort_unstable();
        for q in near {
            let (si, wi, p) = &pieces[q];
            if !p.bounds.overlaps(&inst.bounds, OVERLAP) {
                continue;
            }
            if let Some(depth) = piece_overlap(p, &inst.bounds) {
                return Err(Violation::InStructure {
                    instance: name.clone(),
                    what: format!("wall {wi} of storey `{}`", ast.storeys[*si].name),
                    depth,
                });
            }
        }
        for (what, solid) in &solids {
            if solid.overlaps(&inst.bounds, OVERLAP) {
                return Err(Violation::InStructure {
                    instance: name.clone(),
                    what: what.clone(),
                    depth: box_overlap(solid, &inst.bounds),
                });
            }
        }
        let mut others: Vec<usize> = Vec::new();
        for cell in grid.cells(&inst.bounds) {
            for &j in grid.at(cell) {
                if j > k && seen[j] != k {
                    seen[j] = k;
                    others.push(j);
                }
            }
        }
        others.sort_unstable();
        for j in others {
            if !inst.bounds.overlaps(&insts[j].bounds, OVERLAP) {
                continue;
            }
            if rests_on(&supports, k, j) || rests_on(&supports, j, k) {
                continue;
            }
            return Err(Violation::Overlap {
                a: name.clone(),
                b: ast.instances[j].name.clone(),
                depth: box_overlap(&inst.bounds, &insts[j].bounds),
            });
        }
    }
    Ok(report)
}

/// Whether `a` rests on `b`, directly or through other objects.
fn rests_on(supports: &[Support], a: usize, b: usize) -> bool {
    let mut at = a;
    for _ in 0..supports.len() {
        match supports[at] {
            Support::Object(next) if next == b => return true,
            Support::Object(next) => at = next,
            _ => return false,
        }
    }
    false
}

fn prism(r: &Rect, z0: f32, z1: f32) -> Aabb {
    Aabb::from_corners(r.min.extend(z0), r.max.extend(z1))
}

fn box_overlap(a: &Aabb, b: &Aabb) -> f32 {
    (a.max.min(b.max) - a.min.max(b.min)).min_element()
}

fn in_rect(r: &Rect, p: Vec2) -> bool {
    p.x >= r.min.x - TOUCH
        && p.x <= r.max.x + TOUCH
        && p.y >= r.min.y - TOUCH
        && p.y <= r.max.y + TOUCH
}

/// Whether plan point `p` is over a slab of storey `s` and not over one of its holes.
fn over_slab(s: &Storey, p: Vec2) -> bool {
    let inside_hole = |r: &Rect| p.x > r.min.x && p.x < r.max.x && p.y > r.min.y && p.y < r.max.y;
    s.slabs.iter().any(|r| in_rect(r, p)) && !s.holes.iter().any(inside_hole)
}

fn on_floor(ast: &SceneAst, inst: &Inst) -> bool {
    let b = &inst.bounds;
    let c = b.center().truncate();
    ast.storeys.iter().any(|s| {
        (b.min.z - s.z).abs() < TOUCH
            && over_slab(s, c)
            && !s.holes.iter().any(|h| {
                b.min.x + OVERLAP < h.max.x
                    && h.min.x + OVERLAP < b.max.x
                    && b.min.y + OVERLAP < h.max.y
                    && h.min.y + OVERLAP < b.max.y
            })
    })
}

fn on_ceiling(ast: &SceneAst, inst: &Inst) -> bool {
    let b = &inst.bounds;
    let c = b.center().truncate();
    ast.storeys.iter().any(|s| {
        let top = ceiling(s.z, s.height);
        (b.max.z - top).abs() < TOUCH
            && b.min.z >= s.z
            && ast
                .storeys
                .iter()
                .any(|above| (above.z - (s.z + s.height)).abs() < TOUCH && over_slab(above, c))
    })
}

/// The object whose mesh has an upward face under the centre of `k`'s bottom.
fn on_object(k: usize, insts: &[Inst], classes: &[Class<'_>], grid: &Grid) -> Option<usize> {
    let b = &insts[k].bounds;
    let q = Vec3::new(b.center().x, b.center().y, b.min.z);
    let cell = grid.cell_of(q.truncate());
    let mut candidates: Vec<usize> = grid.at(cell).iter().copied().filter(|&j| j != k).collect();
    candidates.sort_unstable();
    candidates.into_iter().find(|&j| {
        let o = &insts[j];
        let ob = &o.bounds;
        if q.x < ob.min.x - TOUCH
            || q.x > ob.max.x + TOUCH
            || q.y < ob.min.y - TOUCH
            || q.y > ob.max.y + TOUCH
            || q.z < ob.min.z - TOUCH
            || q.z > ob.max.z + TOUCH
        {
            return false;
        }
        let class = &classes[o.class];
        let up = Vec3::from(o.inverse.matrix3 * Vec3A::Z).normalize();
        let local = o.inverse.transform_point3(q);
        (0..class.mesh.triangle_count()).any(|t| {
            if class.normals[t].dot(up) < 0.9999 {
                return false;
            }
            let [p0, p1, p2] = class.mesh.triangle(t);
            if (local - p0).dot(class.normals[t]).abs() > TOUCH {
                return false;
            }
            inside_triangle(local, p0, p1, p2, class.normals[t])
        })
    })
}

/// Whether `p` (in the triangle's plane) lies inside it, with a small tolerance.
fn inside_triangle(p: Vec3, a: Vec3, b: Vec3, c: Vec3, n: Vec3) -> bool {
    let tol = -1e-6;
    (b - a).cross(p - a).dot(n) >= tol
        && (c - b).cross(p - b).dot(n) >= tol
        && (a - c).cross(p - c).dot(n) >= tol
}

fn on_wall(ast: &SceneAst, inst: &Inst, class: &Class<'_>) -> bool {
    let back = Vec3::from(inst.placement.matrix3 * Vec3A::NEG_Y).normalize();
    if back.z.abs() > 1e-4 {
        return false;
    }
    let d = back.truncate().normalize();
    let corners = class
        .bounds
        .corners()
        .map(|c| inst.placement.transform_point3(c));
    let b = &inst.bounds;
    let extreme = corners
        .iter()
        .map(|c| c.truncate().dot(d))
        .fold(f32::NEG_INFINITY, f32::max);
    ast.storeys.iter().any(|s| {
        if b.min.z <= s.z + TOUCH || b.max.z > ceiling(s.z, s.height) + TOUCH {
            return false;
        }
        s.walls.iter().any(|w| {
            let len = w.a.distance(w.b);
            let u = (w.b - w.a) / len;
            let n = u.perp();
            if n.dot(d).abs() < 0.9999 {
                return false;
            }
            let face = w.a.dot(d) - w.thickness * 0.5;
            if (extreme - face).abs() > TOUCH {
                return false;
            }
            let along = corners.iter().map(|c| (c.truncate() - w.a).dot(u));
            let (lo, hi) = along.fold((f32::INFINITY, f32::NEG_INFINITY), |(l, h), x| {
                (l.min(x), h.max(x))
            });
            if lo < -TOUCH || hi > len + TOUCH {
                return false;
            }
            let (z0, z1) = (b.min.z - s.z, b.max.z - s.z);
            !openings_of(s, w).iter().any(|&(s0, s1, oz0, oz1)| {
                s0 + OVERLAP < hi && lo + OVERLAP < s1 && oz0 + OVERLAP < z1 && z0 + OVERLAP < oz1
            })
        })
    })
}

/// The openings in wall `w`: (start, end) along it from `a`, and (bottom, top) above the floor.
fn openings_of(s: &Storey, w: &Wall) -> Vec<(f32, f32, f32, f32)> {
    let len = w.a.distance(w.b);
    let u = (w.b - w.a) / len;
    let n = u.perp();
    s.openings
        .iter()
        .filter(|o| {
            [o.a, o.b].iter().all(|p| {
                let t = (*p - w.a).dot(u);
                (*p - w.a).dot(n).abs() < 1e-3 && t > -1e-3 && t < len + 1e-3
            })
        })
        .map(|o| {
            let (t0, t1) = ((o.a - w.a).dot(u), (o.b - w.a).dot(u));
            let (z0, z1) = match o.kind {
                OpeningKind::Door { head } => (0.0, head),
                OpeningKind::Window { sill, head } => (sill, head),
            };
            (t0.min(t1), t0.max(t1), z0, z1)
        })
        .collect()
}

/// The solid pieces of a wall: full height between openings, above and below them.
fn wall_pieces(s: &Storey, w: &Wall) -> Vec<Piece> {
    let len = w.a.distance(w.b);
    if len == 0.0 {
        return Vec::new();
    }
    let u = (w.b - w.a) / len;
    let openings = openings_of(s, w);
    let mut cuts: Vec<f32> = vec![0.0, len];
    for &(s0, s1, _, _) in &openings {
        cuts.push(s0.clamp(0.0, len));
        cuts.push(s1.clamp(0.0, len));
    }
    cuts.sort_by(f32::total_cmp);
    cuts.dedup();
    let mut out = Vec::new();
    for span in cuts.windows(2) {
        let (s0, s1) = (span[0], span[1]);
        if s1 - s0 < 1e-6 {
            continue;
        }
        let mid = 0.5 * (s0 + s1);
        let mut open: Vec<(f32, f32)> = openings
            .iter()
            .filter(|o| o.0 <= mid && mid <= o.1)
            .map(|o| (o.2, o.3))
            .collect();
        open.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut z = 0.0;
        let mut solid = Vec::new();
        for (o0, o1) in open {
            if o0 > z {
                solid.push((z, o0));
            }
            z = z.max(o1);
        }
        if z < s.height {
            solid.push((z, s.height));
        }
        for (z0, z1) in solid {
            let n = u.perp() * (w.thickness * 0.5);
            let p0 = w.a + u * s0;
            let p1 = w.a + u * s1;
            let bounds =
                Aabb::from_points([p0 + n, p0 - n, p1 + n, p1 - n].map(|p| p.extend(s.z + z0)))
                    .including((p1 + n).extend(s.z + z1));
            out.push(Piece {
                a: w.a,
                u,
                t: w.thickness,
                s0,
                s1,
                z0: s.z + z0,
                z1: s.z + z1,
                bounds,
            });
        }
    }
    out
}

/// The overlap of a box with a wall piece, if deeper than [`OVERLAP`] on every separating
/// axis (x, y, along and across the wall, z).
fn piece_overlap(p: &Piece, b: &Aabb) -> Option<f32> {
    let z = b.max.z.min(p.z1) - b.min.z.max(p.z0);
    let c = b.center().truncate();
    let h = (b.size() * 0.5).truncate();
    let n = p.u.perp();
    let centre = p.a + p.u * (0.5 * (p.s0 + p.s1));
    let half_len = 0.5 * (p.s1 - p.s0);
    let mut depth = z;
    for axis in [Vec2::X, Vec2::Y, p.u, n] {
        let rb = axis.x.abs() * h.x + axis.y.abs() * h.y;
        let rp = axis.dot(p.u).abs() * half_len + axis.dot(n).abs() * p.t * 0.5;
        let gap = axis.dot(c - centre).abs();
        depth = depth.min(rb + rp - gap);
    }
    (depth > OVERLAP).then_some(depth)
}

/// A uniform grid over instance bounds in plan, 1 m cells.
struct Grid {
    cells: HashMap<(i32, i32), Vec<usize>>,
}

impl Grid {
    const CELL: f32 = 1.0;

    fn new<'b>(boxes: impl Iterator<Item = &'b Aabb>) -> Grid {
        let mut grid = Grid {
            cells: HashMap::new(),
        };
        for (k, b) in boxes.enumerate() {
            for c in grid.cells(b) {
                grid.cells.entry(c).or_default().push(k);
            }
        }
        grid
    }

    fn cell_of(&self, p: Vec2) -> (i32, i32) {
        (
            (p.x / Self::CELL).floor() as i32,
            (p.y / Self::CELL).floor() as i32,
        )
    }

    fn cells(&self, b: &Aabb) -> Vec<(i32, i32)> {
        let lo = self.cell_of(b.min.truncate() - Vec2::splat(TOUCH));
        let hi = self.cell_of(b.max.truncate() + Vec2::splat(TOUCH));
        let mut out = Vec::with_capacity(((hi.0 - lo.0 + 1) * (hi.1 - lo.1 + 1)) as usize);
        for x in lo.0..=hi.0 {
            for y in lo.1..=hi.1 {
                out.push((x, y));
            }
        }
        out
    }

    fn at(&self, cell: (i32, i32)) -> &[usize] {
        self.cells.get(&cell).map_or(&[], Vec::as_slice)
    }
}
