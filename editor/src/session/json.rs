//! A JSON tree that knows where each value starts, for error messages that point at the bad
//! value rather than at the end of the document.
//!
//! `serde_json` checks the syntax first (its errors carry a line and column, converted here from
//! bytes to characters); the text is then known to be valid JSON, and a small scanner builds a
//! [`Node`] tree recording the line and column of every value and key. Strings are decoded by
//! `serde_json` from their raw token; numbers keep their raw token so each field parses it at
//! the width it needs (`f32` fields parse the decimal text directly, correctly rounded). Keys
//! repeated within one object are refused at the second one.

use super::error::{shown, Spot};

/// A JSON value with the position of its first character.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Node<'a> {
    /// 1-based line.
    pub line: u32,
    /// 1-based character column.
    pub column: u32,
    /// The value.
    pub value: Value<'a>,
}

/// The kinds of JSON value.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Value<'a> {
    /// `null`.
    Null,
    /// `true` or `false`.
    Bool(bool),
    /// A number, as written.
    Number(&'a str),
    /// A string, decoded.
    String(String),
    /// An array.
    Array(Vec<Node<'a>>),
    /// An object, members in the order written.
    Object(Vec<Member<'a>>),
}

/// One `"key": value` of an object.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Member<'a> {
    /// The key, decoded.
    pub key: String,
    /// 1-based line of the key.
    pub line: u32,
    /// 1-based character column of the key.
    pub column: u32,
    /// The value.
    pub value: Node<'a>,
}

impl Node<'_> {
    /// A problem at this value.
    pub fn spot(&self, message: impl Into<String>) -> Spot {
        Spot {
            line: self.line,
            column: self.column,
            message: message.into(),
        }
    }

    /// What kind of value this is, for messages (`a string`, `an array`, ...).
    #[must_use]
    pub fn kind(&self) -> &'static str {
        match self.value {
            Value::Null => "null",
            Value::Bool(_) => "a boolean",
            Value::Number(_) => "a number",
            Value::String(_) => "a string",
            Value::Array(_) => "an array",
            Value::Object(_) => "an object",
        }
    }
}

impl Member<'_> {
    /// A problem at this key.
    pub fn spot(&self, message: impl Into<String>) -> Spot {
        Spot {
            line: self.line,
            column: self.column,
            message: message.into(),
        }
    }
}

/// Parses `text` (a leading byte-order mark is skipped) into a positioned tree.
pub(crate) fn parse(text: &str) -> Result<Node<'_>, Spot> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if let Err(e) = serde_json::from_str::<serde_json::Value>(text) {
        let line = u32::try_from(e.line()).unwrap_or(u32::MAX);
        let column = char_column(text, e.line(), e.column());
        let message = e.to_string();
        // serde_json appends " at line L column C" in bytes; the position is given separately.
        let message = match message.rfind(" at line ") {
            Some(at) => message[..at].to_string(),
            None => message,
        };
        return Err(Spot {
            line,
            column,
            message: format!("JSON syntax: {message}"),
        });
    }
    let mut scanner = Scanner {
        text,
        bytes: text.as_bytes(),
        at: 0,
        line: 1,
        column: 1,
    };
    scanner.value()
}

/// The 1-based character column of serde_json's byte column on `line` (at least 1).
fn char_column(text: &str, line: usize, byte_column: usize) -> u32 {
    let Some(line_text) = text.split('\n').nth(line.saturating_sub(1)) else {
        return 1;
    };
    let chars = line_text
        .char_indices()
        .take_while(|(i, _)| *i < byte_column)
        .count();
    u32::try_from(chars.max(1)).unwrap_or(u32::MAX)
}

/// Walks text already known to be valid JSON.
struct Scanner<'a> {
    text: &'a str,
    bytes: &'a [u8],
    at: usize,
    line: u32,
    column: u32,
}

impl<'a> Scanner<'a> {
    /// Moves one byte on, counting lines and characters.
    fn bump(&mut self) {
        let Some(&b) = self.bytes.get(self.at) else {
            return;
        };
        self.at += 1;
        if b == b'\n' {
            self.line = self.line.saturating_add(1);
            self.column = 1;
        } else if b & 0xC0 != 0x80 {
            self.column = self.column.saturating_add(1);
        }
    }

    fn peek(&self) -> Option<u8> {
        self.bytes.get(self.at).copied()
    }

    fn skip_space(&mut self) {
        while matches!(self.peek(), Some(b' ' | b'\t' | b'\n' | b'\r')) {
            self.bump();
        }
    }

    fn unexpected(&self) -> Spot {
        Spot {
            line: self.line,
            column: self.column,
            message: "JSON syntax: unexpected character".to_string(),
        }
    }

    fn expect(&mut self, byte: u8) -> Result<(), Spot> {
        self.skip_space();
        if self.peek() == Some(byte) {
            self.bump();
            Ok(())
        } else {
            Err(self.unexpected())
        }
    }

    fn value(&mut self) -> Result<Node<'a>, Spot> {
        self.skip_space();
        let (line, column) = (self.line, self.column);
        let value = match self.peek() {
            Some(b'{') => self.object()?,
            Some(b'[') => self.array()?,
            Some(b'"') => Value::String(self.string()?),
            Some(b't') => self.literal("true", Value::Bool(true))?,
            Some(b'f') => self.literal("false", Value::Bool(false))?,
            Some(b'n') => self.literal("null", Value::Null)?,
            Some(b'-' | b'0'..=b'9') => {
                let start = self.at;
                while matches!(
                    self.peek(),
                    Some(b'-' | b'+' | b'.' | b'e' | b'E' | b'0'..=b'9')
                ) {
                    self.bump();
                }
                Value::Number(
                    self.text
                        .get(start..self.at)
                        .ok_or_else(|| self.unexpected())?,
                )
            }
            _ => return Err(self.unexpected()),
        };
        Ok(Node {
            line,
            column,
            value,
        })
    }

    fn literal(&mut self, word: &str, value: Value<'a>) -> Result<Value<'a>, Spot> {
        if self.bytes[self.at..].starts_with(word.as_bytes()) {
            for _ in 0..word.len() {
                self.bump();
            }
            Ok(value)
        } else {
            Err(self.unexpected())
        }
    }

    /// A string token, decoded by serde_json.
    fn string(&mut self) -> Result<String, Spot> {
        let start = self.at;
        self.bump();
        loop {
            match self.peek() {
                None => return Err(self.unexpected()),
                Some(b'"') => {
                    self.bump();
                    break;
                }
                Some(b'\\') => {
                    self.bump();
                    self.bump();
                }
                Some(_) => self.bump(),
            }
        }
        let raw = self
            .text
            .get(start..self.at)
            .ok_or_else(|| self.unexpected())?;
        serde_json::from_str(raw).map_err(|_| self.unexpected())
    }

    fn array(&mut self) -> Result<Value<'a>, Spot> {
        self.bump();
        let mut items = Vec::new();
        self.skip_space();
        if self.peek() == Some(b']') {
            self.bump();
            return Ok(Value::Array(items));
        }
        loop {
            items.push(self.value()?);
            self.skip_space();
            match self.peek() {
                Some(b',') => self.bump(),
                Some(b']') => {
                    self.bump();
                    return Ok(Value::Array(items));
                }
                _ => return Err(self.unexpected()),
            }
        }
    }

    fn object(&mut self) -> Result<Value<'a>, Spot> {
        self.bump();
        let mut members: Vec<Member<'a>> = Vec::new();
        self.skip_space();
        if self.peek() == Some(b'}') {
            self.bump();
            return Ok(Value::Object(members));
        }
        loop {
            self.skip_space();
            let (line, column) = (self.line, self.column);
            if self.peek() != Some(b'"') {
                return Err(self.unexpected());
            }
            let key = self.string()?;
            if members.iter().any(|m| m.key == key) {
                return Err(Spot {
                    line,
                    column,
                    message: format!("key \"{}\" appears twice in this object", shown(&key)),
                });
            }
            self.expect(b':')?;
            let value = self.value()?;
            members.push(Member {
                key,
                line,
                column,
                value,
            });
            self.skip_space();
            match self.peek() {
                Some(b',') => self.bump(),
                Some(b'}') => {
                    self.bump();
                    return Ok(Value::Object(members));
                }
                _ => return Err(self.unexpected()),
            }
        }
    }
}

/// An object's members, checked against the keys it may have.
pub(crate) struct Fields<'n, 'a> {
    /// The object itself (missing fields are reported at its `{`).
    pub node: &'n Node<'a>,
    /// Its members.
    pub members: &'n [Member<'a>],
}

impl<'n, 'a> Fields<'n, 'a> {
    /// The members of `node`, which must be an object (`what` names it in messages) whose keys
    /// are all in `allowed`.
    pub fn of(node: &'n Node<'a>, what: &str, allowed: &[&str]) -> Result<Self, Spot> {
        let Value::Object(members) = &node.value else {
            return Err(node.spot(format!("{what} must be an object, not {}", node.kind())));
        };
        if let Some(m) = members.iter().find(|m| !allowed.contains(&m.key.as_str())) {
            return Err(m.spot(format!(
                "unknown field \"{}\" in {what} (fields: {})",
                shown(&m.key),
                allowed.join(", ")
            )));
        }
        Ok(Self { node, members })
    }

    /// The value of `key`, if present.
    #[must_use]
    pub fn get(&self, key: &str) -> Option<&'n Node<'a>> {
        self.members.iter().find(|m| m.key == key).map(|m| &m.value)
    }

    /// The value of `key`; missing is an error at the object (`what` names it).
    pub fn require(&self, key: &str, what: &str) -> Result<&'n Node<'a>, Spot> {
        self.get(key)
            .ok_or_else(|| self.node.spot(format!("{what} has no \"{key}\"")))
    }
}

/// `node` as a finite 32-bit float.
pub(crate) fn f32_of(node: &Node<'_>, what: &str) -> Result<f32, Spot> {
    let Value::Number(raw) = node.value else {
        return Err(node.spot(format!("{what} must be a number, not {}", node.kind())));
    };
    match raw.parse::<f32>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(node.spot(format!(
            "{what} {raw} is not a finite 32-bit number (at most about 3.4e38)"
        ))),
    }
}

/// `node` as a whole number no larger than `max`.
pub(crate) fn u64_of(node: &Node<'_>, what: &str, max: u64) -> Result<u64, Spot> {
    let Value::Number(raw) = node.value else {
        return Err(node.spot(format!("{what} must be a number, not {}", node.kind())));
    };
    match raw.parse::<u64>() {
        Ok(v) if v <= max => Ok(v),
        Ok(_) => Err(node.spot(format!("{what} {raw} is too large (at most {max})"))),
        Err(_) => Err(node.spot(format!(
            "{what} must be a whole number from 0 to {max}, not {}",
            shown(raw)
        ))),
    }
}

/// `node` as a string.
pub(crate) fn str_of<'n>(node: &'n Node<'_>, what: &str) -> Result<&'n str, Spot> {
    match &node.value {
        Value::String(s) => Ok(s),
        _ => Err(node.spot(format!("{what} must be a string, not {}", node.kind()))),
    }
}

/// `node` as a boolean.
pub(crate) fn bool_of(node: &Node<'_>, what: &str) -> Result<bool, Spot> {
    match node.value {
        Value::Bool(b) => Ok(b),
        _ => Err(node.spot(format!("{what} must be true or false, not {}", node.kind()))),
    }
}

/// `node` as an array.
pub(crate) fn array_of<'n, 'a>(node: &'n Node<'a>, what: &str) -> Result<&'n [Node<'a>], Spot> {
    match &node.value {
        Value::Array(items) => Ok(items),
        _ => Err(node.spot(format!("{what} must be an array, not {}", node.kind()))),
    }
}

/// `node` as an array of exactly `N` finite numbers (`form` shows it, e.g. `[x, y, z]`).
pub(crate) fn floats_of<const N: usize>(
    node: &Node<'_>,
    what: &str,
    form: &str,
) -> Result<[f32; N], Spot> {
    let items = array_of(node, what)?;
    if items.len() != N {
        return Err(node.spot(format!(
            "{what} must be {N} numbers {form}, not {}",
            items.len()
        )));
    }
    let mut out = [0.0; N];
    for (slot, item) in out.iter_mut().zip(items) {
        *slot = f32_of(item, what)?;
    }
    Ok(out)
}

/// An array of strings.
pub(crate) fn strings_of(node: &Node<'_>, what: &str) -> Result<Vec<String>, Spot> {
    array_of(node, what)?
        .iter()
        .map(|item| str_of(item, what).map(str::to_string))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_know_their_line_and_character_column() {
        let tree = parse("{ \"é\": [1,\n  \"x\", true ] }").unwrap();
        let Value::Object(members) = &tree.value else {
            panic!("{tree:?}")
        };
        assert_eq!((members[0].line, members[0].column), (1, 3));
        assert_eq!((members[0].value.line, members[0].value.column), (1, 8));
        let Value::Array(items) = &members[0].value.value else {
            panic!()
        };
        assert_eq!((items[1].line, items[1].column), (2, 3));
        assert_eq!((items[2].line, items[2].column), (2, 8));
    }

    #[test]
    fn syntax_errors_and_repeated_keys_are_located() {
        let e = parse("{\n  \"a\": 1,\n  \"a\": 2 }").unwrap_err();
        assert_eq!((e.line, e.column), (3, 3), "{e:?}");
        let e = parse("{\n \"ü\": tru }").unwrap_err();
        assert_eq!(e.line, 2, "{e:?}");
        assert!(e.message.starts_with("JSON syntax"), "{e:?}");
        let e = parse("[1, 2,]").unwrap_err();
        assert_eq!((e.line, e.column), (1, 7), "{e:?}");
        assert!(parse("\u{feff}[1]").is_ok());
        let e = parse("").unwrap_err();
        assert_eq!((e.line, e.column), (1, 1), "{e:?}");
    }
}
