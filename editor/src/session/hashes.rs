//! The hashes file (`walkedit replay --hashes`): one line per frame, `<frame> <hash>`, the
//! frame a decimal number and the hash 16 lower-case hex digits ([`super::state::StateDoc`]'s
//! hash after that frame). Two runs agree exactly when their files are byte-identical;
//! [`first_difference`] says where they part.

use super::SessionError;

/// One line of a hashes file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FrameHash {
    /// The frame (1 is the first frame run).
    pub frame: u64,
    /// The state hash after it.
    pub hash: u64,
}

/// The text of a hashes file: one `<frame> <16 hex digits>` line per entry, each ended by `\n`.
#[must_use]
pub fn to_text(hashes: &[FrameHash]) -> String {
    let mut out = String::with_capacity(hashes.len() * 24);
    for h in hashes {
        out.push_str(&format!("{} {:016x}\n", h.frame, h.hash));
    }
    out
}

/// Writes the hashes file to `path` atomically ([`crate::atomic_write`]).
pub fn save(path: &std::path::Path, hashes: &[FrameHash]) -> std::io::Result<()> {
    crate::atomic_write::write_atomically(path, to_text(hashes).as_bytes())
}

/// Reads a hashes file; `path` names it in errors. Frames must increase from line to line;
/// a byte-order mark, a `\r` before a line's `\n` and a last line without `\n` are accepted.
pub fn parse(text: &str, path: &str) -> Result<Vec<FrameHash>, SessionError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut out: Vec<FrameHash> = Vec::new();
    for (i, line) in text.split_terminator('\n').enumerate() {
        let line_no = u32::try_from(i + 1).unwrap_or(u32::MAX);
        let line = line.strip_suffix('\r').unwrap_or(line);
        let err = |column: usize, message: String| {
            let column = u32::try_from(column).unwrap_or(u32::MAX);
            SessionError::in_file(path, line_no, column, message)
        };
        let Some((frame_text, hash_text)) = line.split_once(' ') else {
            return Err(err(1, "expected `<frame> <hash>`".to_string()));
        };
        let frame = frame_text
            .parse::<u64>()
            .ok()
            .filter(|_| frame_text.bytes().all(|b| b.is_ascii_digit()))
            .ok_or_else(|| err(1, "the frame must be a whole number".to_string()))?;
        let hash_column = frame_text.chars().count() + 2;
        let hash = (hash_text.len() == 16
            && hash_text
                .bytes()
                .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b)))
        .then(|| u64::from_str_radix(hash_text, 16).ok())
        .flatten()
        .ok_or_else(|| {
            err(
                hash_column,
                "the hash must be 16 lower-case hex digits".to_string(),
            )
        })?;
        if let Some(last) = out.last() {
            if frame <= last.frame {
                return Err(err(
                    1,
                    format!("frame {frame} does not follow frame {}", last.frame),
                ));
            }
        }
        out.push(FrameHash { frame, hash });
    }
    Ok(out)
}

/// The first frame where `a` and `b` differ: a different hash, or a frame only one of them
/// has; `None` when they are equal.
#[must_use]
pub fn first_difference(a: &[FrameHash], b: &[FrameHash]) -> Option<u64> {
    for (x, y) in a.iter().zip(b) {
        if x != y {
            return Some(x.frame.min(y.frame));
        }
    }
    match a.len().cmp(&b.len()) {
        std::cmp::Ordering::Less => Some(b[a.len()].frame),
        std::cmp::Ordering::Greater => Some(a[b.len()].frame),
        std::cmp::Ordering::Equal => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hashes_round_trip_and_bad_lines_are_located() {
        let hashes = [
            FrameHash {
                frame: 1,
                hash: 0xdead_beef,
            },
            FrameHash {
                frame: 2,
                hash: u64::MAX,
            },
        ];
        let text = to_text(&hashes);
        assert_eq!(text, "1 00000000deadbeef\n2 ffffffffffffffff\n");
        assert_eq!(parse(&text, "h.txt").unwrap(), hashes);
        assert_eq!(parse(&text.replace('\n', "\r\n"), "h.txt").unwrap(), hashes);
        assert_eq!(parse(&format!("\u{feff}{text}"), "h.txt").unwrap(), hashes);
        let e = parse("1 00000000deadbeef\n12 00000000DEADBEEF\n", "h.txt").unwrap_err();
        assert_eq!(
            e.to_string(),
            "h.txt:2:4: the hash must be 16 lower-case hex digits"
        );
        let e = parse("2 00000000deadbeef\n1 00000000deadbeef\n", "h.txt").unwrap_err();
        assert_eq!((e.line, e.column), (2, 1));
        assert!(parse("x 00000000deadbeef", "h.txt").is_err());
        assert!(parse("+1 00000000deadbeef", "h.txt").is_err());
        assert_eq!(parse("", "h.txt").unwrap(), []);
    }

    #[test]
    fn first_difference_finds_where_runs_part() {
        let a = [
            FrameHash { frame: 1, hash: 1 },
            FrameHash { frame: 2, hash: 2 },
        ];
        let mut b = a;
        assert_eq!(first_difference(&a, &b), None);
        b[1].hash = 3;
        assert_eq!(first_difference(&a, &b), Some(2));
        assert_eq!(first_difference(&a, &a[..1]), Some(2));
    }
}
