//! Statements written back as scene text, in the canonical form the parser reads.
//!
//! Numbers are written with the shortest representation that reads back to the same `f32`
//! (Rust's `Display` for floats), so writing and re-reading a scene is lossless.

use std::fmt::{self, Write as _};

use crate::building::plan::{
    Direction, Elevator, LeafEnd, Opening, OpeningKind, Rect, Stairs, Storey, Swing, Wall,
};
use crate::scene::ast::{
    Axis, BehaviorDef, ClassDef, ClassSource, InstanceDef, JointDef, JointKind, TransformOp, UpAxis,
};

/// A float as the shortest text that reads back to the same value.
struct Num(f32);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // `-0` reads back as `0.0` with the sign kept, but looks odd in a hand-edited file.
        if self.0 == 0.0 {
            f.write_str("0")
        } else {
            write!(f, "{}", self.0)
        }
    }
}

fn axis(a: Axis) -> &'static str {
    match a {
        Axis::X => "x",
        Axis::Y => "y",
        Axis::Z => "z",
    }
}

/// A name or path as a quoted string, escaping `"` and `\`.
#[must_use]
pub fn quoted(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 2);
    out.push('"');
    for c in text.chars() {
        if c == '"' || c == '\\' {
            out.push('\\');
        }
        out.push(c);
    }
    out.push('"');
    out
}

/// `include "<path>"` (the path relative to the including file's folder, `/` separators).
#[must_use]
pub fn include_line(path: &str) -> String {
    format!("include {}", quoted(path))
}

/// `plugin "<path>"` (the path relative to the declaring file's folder, `/` separators).
#[must_use]
pub fn plugin_line(path: &str) -> String {
    format!("plugin {}", quoted(path))
}

/// `storey <name> <z> <height>`.
#[must_use]
pub fn storey_line(s: &Storey) -> String {
    format!("storey {} {} {}", s.name, Num(s.z), Num(s.height))
}

/// `wall x1 y1 x2 y2 thickness=t`.
#[must_use]
pub fn wall_line(w: &Wall) -> String {
    format!(
        "wall {} {} {} {} thickness={}",
        Num(w.a.x),
        Num(w.a.y),
        Num(w.b.x),
        Num(w.b.y),
        Num(w.thickness)
    )
}

/// `door ... head=h` or `window ... sill=s head=h`.
#[must_use]
pub fn opening_line(o: &Opening) -> String {
    let (a, b) = (o.a, o.b);
    match o.kind {
        OpeningKind::Door { head } => {
            let mut line = format!(
                "door {} {} {} {} head={}",
                Num(a.x),
                Num(a.y),
                Num(b.x),
                Num(b.y),
                Num(head)
            );
            if let Some(leaf) = o.leaf {
                let hinge = match leaf.hinge {
                    LeafEnd::Start => "start",
                    LeafEnd::End => "end",
                };
                let swing = match leaf.swing {
                    Swing::Left => "left",
                    Swing::Right => "right",
                };
                let _ = write!(line, " leaf={hinge} swing={swing} open={}", Num(leaf.open));
            }
            line
        }
        OpeningKind::Window { sill, head } => format!(
            "window {} {} {} {} sill={} head={}",
            Num(a.x),
            Num(a.y),
            Num(b.x),
            Num(b.y),
            Num(sill),
            Num(head)
        ),
    }
}

fn rect(keyword: &str, r: &Rect) -> String {
    format!(
        "{keyword} {} {} {} {}",
        Num(r.min.x),
        Num(r.min.y),
        Num(r.max.x),
        Num(r.max.y)
    )
}

/// `slab x0 y0 x1 y1`.
#[must_use]
pub fn slab_line(r: &Rect) -> String {
    rect("slab", r)
}

/// `hole x0 y0 x1 y1`.
#[must_use]
pub fn hole_line(r: &Rect) -> String {
    rect("hole", r)
}

/// `stairs x0 y0 x1 y1 dir=<d> steps=<n>`.
#[must_use]
pub fn stairs_line(s: &Stairs) -> String {
    let dir = match s.dir {
        Direction::PosX => "+x",
        Direction::NegX => "-x",
        Direction::PosY => "+y",
        Direction::NegY => "-y",
    };
    format!("{} dir={dir} steps={}", rect("stairs", &s.rect), s.steps)
}

/// `elevator <name> x0 y0 x1 y1 stops=z,z,...`.
#[must_use]
pub fn elevator_line(e: &Elevator) -> String {
    let stops: Vec<String> = e.stops.iter().map(|z| Num(*z).to_string()).collect();
    format!(
        "elevator {} {} {} {} {} stops={}",
        e.name,
        Num(e.rect.min.x),
        Num(e.rect.min.y),
        Num(e.rect.max.x),
        Num(e.rect.max.y),
        stops.join(",")
    )
}

/// Every line of a storey: the `storey` statement, then its plan.
#[must_use]
pub fn storey_block(s: &Storey) -> String {
    let mut out = storey_line(s);
    out.push('\n');
    let lines = s
        .walls
        .iter()
        .map(wall_line)
        .chain(s.openings.iter().map(opening_line))
        .chain(s.slabs.iter().map(slab_line))
        .chain(s.holes.iter().map(hole_line))
        .chain(s.stairs.iter().map(stairs_line))
        .chain(s.elevators.iter().map(elevator_line));
    for line in lines {
        out.push_str(&line);
        out.push('\n');
    }
    out
}

/// `mesh`, `box`, `cylinder` or `wedge`; `path` is the OBJ path as it should appear in the file.
#[must_use]
pub fn class_line(c: &ClassDef, path: Option<&str>) -> String {
    match &c.source {
        ClassSource::Mesh { path: p, up, scale } => {
            let shown = path.map_or_else(|| p.display().to_string(), str::to_string);
            let mut line = format!("mesh {} {}", c.name, quoted(&shown));
            if *up == UpAxis::Y {
                line.push_str(" up=y");
            }
            if *scale != 1.0 {
                let _ = write!(line, " scale={}", Num(*scale));
            }
            line
        }
        ClassSource::Box { w, d, h } => {
            format!("box {} {} {} {}", c.name, Num(*w), Num(*d), Num(*h))
        }
        ClassSource::Cylinder { r, h, sides } => {
            format!("cylinder {} {} {} sides={sides}", c.name, Num(*r), Num(*h))
        }
        ClassSource::Wedge { w, d, h } => {
            format!("wedge {} {} {} {}", c.name, Num(*w), Num(*d), Num(*h))
        }
    }
}

/// `behave <class> <relocation> [<association> ...]`.
#[must_use]
pub fn behavior_line(b: &BehaviorDef) -> String {
    let mut line = format!("behave {} {}", b.class, b.relocation);
    for a in &b.associations {
        line.push(' ');
        line.push_str(a);
    }
    line
}

/// `joint <class> <part> slide <axis> <min> <max>` or
/// `joint <class> <part> hinge <axis> <px> <py> <pz> <min> <max>`.
#[must_use]
pub fn joint_line(j: &JointDef) -> String {
    let motion = match j.kind {
        JointKind::Slide => format!("slide {}", axis(j.axis)),
        JointKind::Hinge { pivot } => format!(
            "hinge {} {} {} {}",
            axis(j.axis),
            Num(pivot.x),
            Num(pivot.y),
            Num(pivot.z)
        ),
    };
    format!(
        "joint {} {} {motion} {} {}",
        j.class,
        j.part,
        Num(j.min),
        Num(j.max)
    )
}

/// One transform operation as written in an `instance` statement.
#[must_use]
pub fn op_text(op: &TransformOp) -> String {
    match *op {
        TransformOp::Translate(t) => format!("translate {} {} {}", Num(t.x), Num(t.y), Num(t.z)),
        TransformOp::Rotate(a, deg) => format!("rotate {} {}", axis(a), Num(deg)),
        TransformOp::Scale(s) if s.x == s.y && s.y == s.z => format!("scale {}", Num(s.x)),
        TransformOp::Scale(s) => format!("scale {} {} {}", Num(s.x), Num(s.y), Num(s.z)),
        TransformOp::Mirror(a) => format!("mirror {}", axis(a)),
    }
}

/// `instance <name> <class> [ops...]`.
#[must_use]
pub fn instance_line(i: &InstanceDef) -> String {
    let mut line = format!("instance {} {}", i.name, i.class);
    for op in &i.ops {
        line.push(' ');
        line.push_str(&op_text(op));
    }
    for j in &i.joints {
        let _ = write!(line, " joint {} {}", j.part, Num(j.value));
    }
    line
}
