//! Helpers shared by the building tests: plans written statement by statement, each statement
//! on its own numbered line, and ray counting over meshes.
#![allow(dead_code)]

use glam::{Vec2, Vec3};
use walkedit_engine::building::plan::{
    Direction, Elevator, Opening, OpeningKind, Rect, Slab, Stairs, Storey, Wall,
    DEFAULT_WALL_THICKNESS,
};
use walkedit_engine::geom::{ray_triangle, Ray};
use walkedit_engine::mesh::MeshData;
use walkedit_engine::scene::{FileId, SourcePos};

/// The position of line `line` of file 0.
pub fn pos(line: u32) -> SourcePos {
    SourcePos {
        file: FileId(0),
        line,
        column: 1,
    }
}

/// A storey under construction; every statement gets the next line number.
pub struct Plan {
    pub storey: Storey,
    pub line: u32,
}

impl Plan {
    pub fn new(name: &str, z: f32, height: f32, first_line: u32) -> Self {
        Self {
            storey: Storey {
                name: name.into(),
                z,
                height,
                walls: Vec::new(),
                openings: Vec::new(),
                slabs: Vec::new(),
                holes: Vec::new(),
                stairs: Vec::new(),
                elevators: Vec::new(),
                at: pos(first_line),
            },
            line: first_line,
        }
    }

    fn next(&mut self) -> SourcePos {
        self.line += 1;
        pos(self.line)
    }

    pub fn wall(&mut self, x1: f32, y1: f32, x2: f32, y2: f32) -> SourcePos {
        self.wall_t(x1, y1, x2, y2, DEFAULT_WALL_THICKNESS)
    }

    pub fn wall_t(&mut self, x1: f32, y1: f32, x2: f32, y2: f32, t: f32) -> SourcePos {
        let at = self.next();
        self.storey.walls.push(Wall {
            a: Vec2::new(x1, y1),
            b: Vec2::new(x2, y2),
            thickness: t,
            at,
        });
        at
    }

    /// Walls around a rectangle, counter-clockwise from the minimum corner.
    pub fn room(&mut self, x0: f32, y0: f32, x1: f32, y1: f32) {
        self.wall(x0, y0, x1, y0);
        self.wall(x1, y0, x1, y1);
        self.wall(x1, y1, x0, y1);
        self.wall(x0, y1, x0, y0);
    }

    pub fn door(&mut self, x1: f32, y1: f32, x2: f32, y2: f32, head: f32) -> SourcePos {
        let at = self.next();
        self.storey.openings.push(Opening {
            a: Vec2::new(x1, y1),
            b: Vec2::new(x2, y2),
            kind: OpeningKind::Door { head },
            leaf: None,
            at,
        });
        at
    }

    #[allow(clippy::too_many_arguments)]
    pub fn window(
        &mut self,
        x1: f32,
        y1: f32,
        x2: f32,
        y2: f32,
        sill: f32,
        head: f32,
    ) -> SourcePos {
        let at = self.next();
        self.storey.openings.push(Opening {
            a: Vec2::new(x1, y1),
            b: Vec2::new(x2, y2),
            kind: OpeningKind::Window { sill, head },
            leaf: None,
            at,
        });
        at
    }

    fn rect(&mut self, x0: f32, y0: f32, x1: f32, y1: f32) -> Rect {
        Rect {
            min: Vec2::new(x0, y0),
            max: Vec2::new(x1, y1),
            at: self.next(),
        }
    }

    pub fn slab(&mut self, x0: f32, y0: f32, x1: f32, y1: f32) -> SourcePos {
        let r: Slab = self.rect(x0, y0, x1, y1);
        self.storey.slabs.push(r);
        r.at
    }

    pub fn hole(&mut self, x0: f32, y0: f32, x1: f32, y1: f32) -> SourcePos {
        let r = self.rect(x0, y0, x1, y1);
        self.storey.holes.push(r);
        r.at
    }

    pub fn stairs(
        &mut self,
        x0: f32,
        y0: f32,
        x1: f32,
        y1: f32,
        dir: Direction,
        steps: u32,
    ) -> SourcePos {
        let rect = self.rect(x0, y0, x1, y1);
        self.storey.stairs.push(Stairs { rect, dir, steps });
        rect.at
    }

    pub fn elevator(
        &mut self,
        name: &str,
        x0: f32,
        y0: f32,
        x1: f32,
        y1: f32,
        stops: &[f32],
    ) -> SourcePos {
        let rect = self.rect(x0, y0, x1, y1);
        self.storey.elevators.push(Elevator {
            name: name.into(),
            rect,
            stops: stops.to_vec(),
        });
        rect.at
    }

    pub fn done(self) -> Storey {
        self.storey
    }
}

/// The total area of a mesh's triangles.
pub fn area(m: &MeshData) -> f64 {
    (0..m.triangle_count())
        .map(|i| {
            let [a, b, c] = m.triangle(i).map(|v| v.as_dvec3());
            (b - a).cross(c - a).length() * 0.5
        })
        .sum()
}

/// The signed volume enclosed by a mesh (positive when its faces wind outward).
pub fn volume(m: &MeshData) -> f64 {
    (0..m.triangle_count())
        .map(|i| {
            let [a, b, c] = m.triangle(i).map(|v| v.as_dvec3());
            a.dot(b.cross(c)) / 6.0
        })
        .sum()
}

/// The distinct distances (1e-5 apart) at which a ray crosses the meshes' triangles.
pub fn hits<'a>(
    meshes: impl IntoIterator<Item = &'a MeshData>,
    origin: Vec3,
    dir: Vec3,
) -> Vec<f32> {
    let ray = Ray::new(origin, dir);
    let mut ts = Vec::new();
    for m in meshes {
        for i in 0..m.triangle_count() {
            let [a, b, c] = m.triangle(i);
            if let Some(t) = ray_triangle(&ray, a, b, c) {
                ts.push(t);
            }
        }
    }
    ts.sort_by(f32::total_cmp);
    ts.dedup_by(|x, y| (*x - *y).abs() < 1e-5);
    ts
}

/// Whether two polygons have the same corners (in any order), within `eps`.
pub fn same_corners(a: &[Vec3], b: &[Vec3], eps: f32) -> bool {
    a.len() == b.len()
        && a.iter()
            .all(|p| b.iter().any(|q| (*p - *q).abs().max_element() <= eps))
        && b.iter()
            .all(|p| a.iter().any(|q| (*p - *q).abs().max_element() <= eps))
}
