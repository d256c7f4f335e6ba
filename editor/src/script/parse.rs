//! Reading a script: one operation per line, `#` comments, names bare or quoted.

use glam::{Affine3A, Mat3A, Vec3A};

use super::{Script, ScriptOp, HEADER};
use crate::session::SessionError;

/// A token and the 1-based character column it starts at.
type Token = (String, u32);

/// Splits a line into tokens (a `#` outside quotes starts a comment).
fn tokens(line: &str) -> Result<Vec<Token>, (u32, String)> {
    let mut out = Vec::new();
    let mut chars = line.chars().enumerate().peekable();
    while let Some(&(i, c)) = chars.peek() {
        let column = u32::try_from(i + 1).unwrap_or(u32::MAX);
        if c.is_whitespace() {
            chars.next();
        } else if c == '#' {
            break;
        } else if c == '"' {
            chars.next();
            let mut text = String::new();
            let mut closed = false;
            while let Some((_, c)) = chars.next() {
                match c {
                    '"' => {
                        closed = true;
                        break;
                    }
                    '\\' => match chars.next() {
                        Some((_, e @ ('"' | '\\'))) => text.push(e),
                        Some((j, e)) => {
                            let at = u32::try_from(j + 1).unwrap_or(u32::MAX);
                            return Err((at, format!("unknown escape `\\{e}` (use \\\" or \\\\)")));
                        }
                        None => break,
                    },
                    c => text.push(c),
                }
            }
            if !closed {
                return Err((column, "a quoted name is not closed".into()));
            }
            out.push((text, column));
        } else {
            let mut text = String::new();
            while let Some(&(_, c)) = chars.peek() {
                if c.is_whitespace() || c == '#' {
                    break;
                }
                text.push(c);
                chars.next();
            }
            out.push((text, column));
        }
    }
    Ok(out)
}

/// The operation of one line's tokens.
fn op(tokens: &[Token], end: u32) -> Result<ScriptOp, (u32, String)> {
    let (verb, at) = &tokens[0];
    let args = &tokens[1..];
    let want = |n: usize, form: &str| -> Result<(), (u32, String)> {
        if args.len() == n {
            Ok(())
        } else if args.len() < n {
            Err((end, format!("`{verb}` needs {form}")))
        } else {
            Err((args[n].1, format!("`{verb}` takes only {form}")))
        }
    };
    let name = |i: usize| -> Result<String, (u32, String)> {
        let (text, column) = &args[i];
        if text.is_empty() {
            Err((*column, "a name may not be empty".into()))
        } else {
            Ok(text.clone())
        }
    };
    Ok(match verb.as_str() {
        "move" => {
            want(13, "a name and 12 numbers (the 3×4 placement, row by row)")?;
            let mut v = [0.0f32; 12];
            for (slot, (text, column)) in v.iter_mut().zip(&args[1..]) {
                *slot = text
                    .parse::<f32>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| (*column, format!("`{text}` is not a finite number")))?;
            }
            let placement = Affine3A {
                matrix3: Mat3A::from_cols(
                    Vec3A::new(v[0], v[4], v[8]),
                    Vec3A::new(v[1], v[5], v[9]),
                    Vec3A::new(v[2], v[6], v[10]),
                ),
                translation: Vec3A::new(v[3], v[7], v[11]),
            };
            ScriptOp::Move {
                name: name(0)?,
                placement,
            }
        }
        "copy" => {
            want(2, "the object copied and the copy's name")?;
            ScriptOp::Copy {
                source: name(0)?,
                name: name(1)?,
            }
        }
        "delete" => {
            want(1, "a name")?;
            ScriptOp::Delete { name: name(0)? }
        }
        "restore" => {
            want(1, "a name")?;
            ScriptOp::Restore { name: name(0)? }
        }
        "rename" => {
            want(2, "the old name and the new one")?;
            ScriptOp::Rename {
                from: name(0)?,
                to: name(1)?,
            }
        }
        "chunk" => {
            want(0, "nothing")?;
            ScriptOp::Chunk
        }
        "move-wall" | "add-wall" | "delete-wall" | "add-door" | "add-window" | "move-opening"
        | "delete-opening" => structure(verb, args, end)?,
        _ => {
            return Err((
                *at,
                format!(
                    "unknown operation `{verb}` (expected move, copy, delete, restore, rename, \
                     chunk, move-wall, add-wall, delete-wall, add-door, add-window, \
                     move-opening or delete-opening)"
                ),
            ))
        }
    })
}

/// A structure edit's line (see [`ScriptOp::Structure`]).
fn structure(verb: &str, args: &[Token], end: u32) -> Result<ScriptOp, (u32, String)> {
    use glam::Vec2;
    use walkedit_engine::building::plan::{drawn_at, Opening, OpeningKind, Wall};
    use walkedit_engine::building::PlanEdit;
    let (indexed, count, form) = match verb {
        "move-wall" => (true, 4, "a storey, a wall index and x1 y1 x2 y2"),
        "add-wall" => (false, 5, "a storey and x1 y1 x2 y2 thickness"),
        "delete-wall" => (true, 0, "a storey and a wall index"),
        "add-door" => (false, 5, "a storey and x1 y1 x2 y2 head"),
        "add-window" => (false, 6, "a storey and x1 y1 x2 y2 sill head"),
        "move-opening" => (true, 4, "a storey, an opening index and x1 y1 x2 y2"),
        _ => (true, 0, "a storey and an opening index"),
    };
    let n = 1 + usize::from(indexed) + count;
    if args.len() != n {
        let column = args.get(n).map_or(end, |t| t.1);
        return Err((column, format!("`{verb}` takes {form}")));
    }
    let storey = args[0].0.clone();
    if storey.is_empty() {
        return Err((args[0].1, "a storey name may not be empty".into()));
    }
    let index = if indexed {
        let (text, column) = &args[1];
        Some(
            text.parse::<usize>()
                .map_err(|_| (*column, format!("`{text}` is not an index (0, 1, …)")))?,
        )
    } else {
        None
    };
    let first = 1 + usize::from(indexed);
    let mut v = Vec::with_capacity(count);
    for (text, column) in &args[first..] {
        v.push(
            text.parse::<f32>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| (*column, format!("`{text}` is not a finite number")))?,
        );
    }
    let i = index.unwrap_or(0);
    let (a, b) = if v.len() >= 4 {
        (Vec2::new(v[0], v[1]), Vec2::new(v[2], v[3]))
    } else {
        (Vec2::ZERO, Vec2::ZERO)
    };
    let opening = |kind| Opening {
        a,
        b,
        kind,
        leaf: None,
        at: drawn_at(0),
    };
    let edit = match verb {
        "move-wall" => PlanEdit::MoveWall { wall: i, a, b },
        "add-wall" => PlanEdit::AddWall(Wall {
            a,
            b,
            thickness: v[4],
            at: drawn_at(0),
        }),
        "delete-wall" => PlanEdit::DeleteWall(i),
        "add-door" => PlanEdit::AddOpening(opening(OpeningKind::Door { head: v[4] })),
        "add-window" => PlanEdit::AddOpening(opening(OpeningKind::Window {
            sill: v[4],
            head: v[5],
        })),
        "move-opening" => PlanEdit::MoveOpening { opening: i, a, b },
        _ => PlanEdit::DeleteOpening(i),
    };
    Ok(ScriptOp::Structure { storey, edit })
}

impl Script {
    /// Reads a script; `file` names it in errors (`file:line:column: message`).
    pub fn parse(text: &str, file: &str) -> Result<Self, SessionError> {
        Self::parse_with_lines(text, file).map(|(script, _)| script)
    }

    /// [`Script::parse`], with the 1-based line of each operation (for errors found when the
    /// script is redone onto a scene).
    pub fn parse_with_lines(text: &str, file: &str) -> Result<(Self, Vec<u32>), SessionError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut lines = text.split('\n').enumerate();
        let err = |line: usize, column: u32, message: String| {
            SessionError::in_file(
                file,
                u32::try_from(line + 1).unwrap_or(u32::MAX),
                column,
                message,
            )
        };
        let header = lines.next().map(|(_, l)| l.strip_suffix('\r').unwrap_or(l));
        if header.map(str::trim_end) != Some(HEADER) {
            return Err(err(
                0,
                1,
                format!("a script starts with the line `{HEADER}`"),
            ));
        }
        let mut ops = Vec::new();
        let mut at = Vec::new();
        for (index, line) in lines {
            let line = line.strip_suffix('\r').unwrap_or(line);
            let tokens = tokens(line).map_err(|(c, m)| err(index, c, m))?;
            if tokens.is_empty() {
                continue;
            }
            let end = u32::try_from(line.chars().count() + 1).unwrap_or(u32::MAX);
            ops.push(op(&tokens, end).map_err(|(c, m)| err(index, c, m))?);
            at.push(u32::try_from(index + 1).unwrap_or(u32::MAX));
        }
        Ok((Self { ops }, at))
    }
}

#[cfg(test)]
mod tests {
    use glam::{Quat, Vec3};

    use super::*;

    #[test]
    fn scripts_read_back_from_their_text_exactly() {
        let placement = Affine3A::from_scale_rotation_translation(
            Vec3::new(1.0, -1.0, 2.5),
            Quat::from_rotation_z(0.3),
            Vec3::new(1.0 / 3.0, -2.0, 1e-7),
        );
        let script = Script {
            ops: vec![
                ScriptOp::Move {
                    name: "desk1".into(),
                    placement,
                },
                ScriptOp::Chunk,
                ScriptOp::Copy {
                    source: "desk1".into(),
                    name: "my desk #2".into(),
                },
                ScriptOp::Rename {
                    from: "my desk #2".into(),
                    to: "desk\"2\\".into(),
                },
                ScriptOp::Delete {
                    name: "cup1".into(),
                },
                ScriptOp::Chunk,
            ],
        };
        let text = script.to_text();
        let back = Script::parse(&text, "s.script").unwrap();
        assert_eq!(back, script);
        assert_eq!(back.to_text(), text);
        assert_eq!(back.chunks(), 2);
    }

    #[test]
    fn bad_lines_are_located() {
        let cases = [
            (
                "move desk1 1 2",
                "s:2:15: `move` needs a name and 12 numbers",
            ),
            ("teleport desk1", "s:2:1: unknown operation `teleport`"),
            ("delete a b", "s:2:10: `delete` takes only a name"),
            ("rename \"a b", "s:2:8: a quoted name is not closed"),
            (
                "move d 1 0 0 0 0 1 0 0 0 0 1 nan",
                "s:2:30: `nan` is not a finite number",
            ),
            (
                "chunk  # done\ncopy \"\" x",
                "s:3:6: a name may not be empty",
            ),
        ];
        for (body, want) in cases {
            let text = format!("{HEADER}\n{body}\n");
            let e = Script::parse(&text, "s").unwrap_err().to_string();
            assert!(e.starts_with(want), "{body:?}: {e}");
        }
        let e = Script::parse("move d", "s").unwrap_err().to_string();
        assert!(e.starts_with("s:1:1: a script starts with"), "{e}");
    }
}
