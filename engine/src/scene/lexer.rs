//! Splitting one line of a scene file into tokens.
//!
//! The format is line-oriented, so the lexer works a line at a time: tokens are separated by
//! whitespace, `#` outside a quoted string starts a comment that runs to the end of the line,
//! and `"..."` is a quoted string in which `\"` and `\\` are the only escapes. Each token keeps
//! its 1-based character column so that errors can point at it. A word holding `=` is an
//! option (`key=value`); the parser decides what the other words mean.

/// What a token is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum TokenKind<'a> {
    /// A bare word: a keyword, a name, a number or an option.
    Word(&'a str),
    /// A quoted string, unescaped.
    Quoted(String),
}

/// One token and where it starts.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Token<'a> {
    /// The token.
    pub kind: TokenKind<'a>,
    /// 1-based character column of its first character.
    pub column: u32,
}

impl<'a> Token<'a> {
    /// The word, if the token is a bare word.
    #[must_use]
    pub fn word(&self) -> Option<&'a str> {
        match &self.kind {
            TokenKind::Word(w) => Some(*w),
            TokenKind::Quoted(_) => None,
        }
    }

    /// `(key, value)` if the token is an option `key=value`.
    #[must_use]
    pub fn option(&self) -> Option<(&'a str, &'a str)> {
        self.word().and_then(|w| w.split_once('='))
    }
}

/// A line that cannot be split into tokens.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct LexError {
    /// 1-based character column of the problem.
    pub column: u32,
    /// What is wrong.
    pub message: String,
}

/// A line's tokens, and the column just past its last character (where a missing argument
/// would go).
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Tokens<'a> {
    /// The tokens in order.
    pub tokens: Vec<Token<'a>>,
    /// The column one past the last token's last character.
    pub end_column: u32,
}

fn column(count: usize) -> u32 {
    u32::try_from(count.saturating_add(1)).unwrap_or(u32::MAX)
}

/// Splits `line` (without its line break) into tokens.
pub(crate) fn tokenize(line: &str) -> Result<Tokens<'_>, LexError> {
    let mut tokens = Vec::new();
    let mut end_column = 1;
    // (byte offset, character count before it)
    let mut chars = line.char_indices().enumerate().peekable();
    while let Some(&(count, (start, c))) = chars.peek() {
        if c.is_whitespace() {
            chars.next();
            continue;
        }
        if c == '#' {
            break;
        }
        let col = column(count);
        if c == '"' {
            chars.next();
            let mut text = String::new();
            let mut closed = false;
            while let Some((n, (_, c))) = chars.next() {
                match c {
                    '"' => {
                        closed = true;
                        end_column = column(n + 1);
                        break;
                    }
                    '\\' => match chars.next() {
                        Some((_, (_, e @ ('"' | '\\')))) => text.push(e),
                        Some((_, (_, e))) => {
                            return Err(LexError {
                                column: column(n),
                                message: format!(
                                    "unknown escape `\\{}` in a quoted string (only `\\\"` and `\\\\` are escapes)",
                                    e.escape_default()
                                ),
                            })
                        }
                        None => break,
                    },
                    _ => text.push(c),
                }
            }
            if !closed {
                return Err(LexError {
                    column: col,
                    message: "unterminated quoted string".to_string(),
                });
            }
            if let Some(&(n, (_, next))) = chars.peek() {
                if !next.is_whitespace() && next != '#' {
                    return Err(LexError {
                        column: column(n),
                        message: "a quoted string must be followed by a space".to_string(),
                    });
                }
            }
            tokens.push(Token {
                kind: TokenKind::Quoted(text),
                column: col,
            });
        } else {
            let mut end = line.len();
            while let Some(&(n, (at, c))) = chars.peek() {
                if c.is_whitespace() || c == '#' {
                    end = at;
                    break;
                }
                if c == '"' {
                    return Err(LexError {
                        column: column(n),
                        message: "unexpected `\"` inside a word (quote the whole string)"
                            .to_string(),
                    });
                }
                end_column = column(n + 1);
                chars.next();
            }
            let word = line.get(start..end).unwrap_or_default();
            tokens.push(Token {
                kind: TokenKind::Word(word),
                column: col,
            });
        }
    }
    Ok(Tokens { tokens, end_column })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn words(line: &str) -> Vec<(String, u32)> {
        tokenize(line)
            .unwrap()
            .tokens
            .into_iter()
            .map(|t| match t.kind {
                TokenKind::Word(w) => (w.to_string(), t.column),
                TokenKind::Quoted(q) => (format!("<{q}>"), t.column),
            })
            .collect()
    }

    #[test]
    fn words_strings_comments_and_columns() {
        assert_eq!(
            words("  wall 0 1.5\tthickness=2 # a comment"),
            vec![
                ("wall".into(), 3),
                ("0".into(), 8),
                ("1.5".into(), 10),
                ("thickness=2".into(), 14),
            ]
        );
        assert_eq!(
            words(r#"mesh chair "a \"b\" \\c.obj" up=y"#),
            vec![
                ("mesh".into(), 1),
                ("chair".into(), 6),
                (r#"<a "b" \c.obj>"#.into(), 12),
                ("up=y".into(), 30),
            ]
        );
        assert_eq!(words("x#y"), vec![("x".into(), 1)]);
        assert_eq!(
            words(r##""# not a comment""##),
            vec![("<# not a comment>".into(), 1)]
        );
        // Columns count characters, not bytes.
        assert_eq!(
            words("é ü z"),
            vec![("é".into(), 1), ("ü".into(), 3), ("z".into(), 5)]
        );
    }

    #[test]
    fn end_column_is_past_the_last_token() {
        assert_eq!(tokenize("wall 0 1").unwrap().end_column, 9);
        assert_eq!(tokenize("a \"bc\"  # x").unwrap().end_column, 7);
        assert_eq!(tokenize("").unwrap().end_column, 1);
    }

    #[test]
    fn errors_point_at_the_problem() {
        let e = tokenize(r#"mesh c "abc"#).unwrap_err();
        assert_eq!(e.column, 8);
        assert!(e.message.contains("unterminated"));
        let e = tokenize(r#"mesh c "a\nb""#).unwrap_err();
        assert_eq!(e.column, 10);
        assert!(e.message.contains("escape"));
        let e = tokenize(r#"mesh c "ab"x"#).unwrap_err();
        assert_eq!(e.column, 12);
        let e = tokenize(r#"mesh ab"c""#).unwrap_err();
        assert_eq!(e.column, 8);
        let e = tokenize(r#"mesh "ab\"#).unwrap_err();
        assert_eq!(e.column, 6);
    }
}
