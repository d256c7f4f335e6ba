//! The canonical text of a script.

use std::fmt::Write as _;

use glam::Affine3A;

use super::{Script, ScriptOp, HEADER};

/// A name as a token: bare when it is plain, else quoted with `\"` and `\\` escaped.
fn name(out: &mut String, text: &str) {
    let plain = !text.is_empty()
        && text
            .chars()
            .all(|c| !c.is_whitespace() && c != '"' && c != '#' && c != '\\');
    if plain {
        out.push_str(text);
    } else {
        out.push_str(&walkedit_engine::scene::write::quoted(text));
    }
}

/// A float in its shortest exact form (`-0` as `0`).
fn number(out: &mut String, v: f32) {
    if v == 0.0 {
        out.push('0');
    } else {
        let _ = write!(out, "{v}");
    }
}

/// The 3×4 matrix of `m`, row by row.
fn matrix(out: &mut String, m: &Affine3A) {
    let cols = [
        m.matrix3.x_axis,
        m.matrix3.y_axis,
        m.matrix3.z_axis,
        m.translation,
    ];
    for row in 0..3 {
        for col in cols {
            out.push(' ');
            number(out, col[row]);
        }
    }
}

/// A structure edit's line: `<verb> <storey> [<index>] <numbers>…`.
fn structure(out: &mut String, storey: &str, edit: &walkedit_engine::building::PlanEdit) {
    use walkedit_engine::building::plan::OpeningKind;
    use walkedit_engine::building::PlanEdit;
    let (verb, index, numbers): (&str, Option<usize>, Vec<f32>) = match edit {
        PlanEdit::MoveWall { wall, a, b } => ("move-wall", Some(*wall), vec![a.x, a.y, b.x, b.y]),
        PlanEdit::AddWall(w) => (
            "add-wall",
            None,
            vec![w.a.x, w.a.y, w.b.x, w.b.y, w.thickness],
        ),
        PlanEdit::DeleteWall(i) => ("delete-wall", Some(*i), Vec::new()),
        PlanEdit::AddOpening(o) => match o.kind {
            OpeningKind::Door { head } => {
                ("add-door", None, vec![o.a.x, o.a.y, o.b.x, o.b.y, head])
            }
            OpeningKind::Window { sill, head } => (
                "add-window",
                None,
                vec![o.a.x, o.a.y, o.b.x, o.b.y, sill, head],
            ),
        },
        PlanEdit::MoveOpening { opening, a, b } => {
            ("move-opening", Some(*opening), vec![a.x, a.y, b.x, b.y])
        }
        PlanEdit::DeleteOpening(k) => ("delete-opening", Some(*k), Vec::new()),
    };
    out.push_str(verb);
    out.push(' ');
    name(out, storey);
    if let Some(i) = index {
        let _ = write!(out, " {i}");
    }
    for v in numbers {
        out.push(' ');
        number(out, v);
    }
}

impl Script {
    /// The canonical text: the header, then one operation per line.
    #[must_use]
    pub fn to_text(&self) -> String {
        let mut out = String::from(HEADER);
        out.push('\n');
        for op in &self.ops {
            match op {
                ScriptOp::Move { name: n, placement } => {
                    out.push_str("move ");
                    name(&mut out, n);
                    matrix(&mut out, placement);
                }
                ScriptOp::Copy { source, name: n } => {
                    out.push_str("copy ");
                    name(&mut out, source);
                    out.push(' ');
                    name(&mut out, n);
                }
                ScriptOp::Delete { name: n } => {
                    out.push_str("delete ");
                    name(&mut out, n);
                }
                ScriptOp::Restore { name: n } => {
                    out.push_str("restore ");
                    name(&mut out, n);
                }
                ScriptOp::Rename { from, to } => {
                    out.push_str("rename ");
                    name(&mut out, from);
                    out.push(' ');
                    name(&mut out, to);
                }
                ScriptOp::Structure { storey, edit } => structure(&mut out, storey, edit),
                ScriptOp::Chunk => out.push_str("chunk"),
            }
            out.push('\n');
        }
        out
    }
}
