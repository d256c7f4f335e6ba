//! Fuzzes the scene parser and loader: no input may panic, and every error must point at a
//! line and column inside the file it names.
//!
//! The input is read as UTF-8 with invalid bytes replaced (`from_utf8_lossy`; valid UTF-8 is
//! used as is). It is parsed alone with `parse_file`, then split at its first NUL into two
//! files, `main.walk` and `rooms/a.walk`, and loaded from memory with `load_scene_with`, so
//! includes, cross-file checks and error chains are exercised too.

#![no_main]

use std::io;
use std::path::Path;

use libfuzzer_sys::fuzz_target;
use walkedit_engine::scene::{load_scene_with, parse_file, FileId, SceneError};

/// Panics unless `err` points inside `text` (a column may be one past the end of its line).
fn assert_inside(err: &SceneError, text: &str) {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    assert!(err.line >= 1 && err.column >= 1, "{err}");
    let line = text
        .split('\n')
        .nth(err.line as usize - 1)
        .unwrap_or_else(|| panic!("{err}: line past the end"));
    let line = line.strip_suffix('\r').unwrap_or(line);
    let width = line.chars().count() as u64;
    assert!(
        u64::from(err.column) <= width + 1,
        "{err}: column past the end"
    );
    assert!(!err.to_string().contains('\n'), "{err:?}");
}

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Err(err) = parse_file(&text, FileId(0), "fuzz.walk") {
        assert_inside(&err, &text);
    }

    let (main, room) = text.split_once('\0').unwrap_or((&text, ""));
    let mut read = |p: &Path| -> io::Result<String> {
        if p == Path::new("/fuzz/main.walk") {
            Ok(main.to_string())
        } else if p == Path::new("/fuzz/rooms/a.walk") {
            Ok(room.to_string())
        } else {
            Err(io::ErrorKind::NotFound.into())
        }
    };
    if let Err(err) = load_scene_with(Path::new("/fuzz/main.walk"), &mut read) {
        match err.file.as_str() {
            "main.walk" => assert_inside(&err, main),
            "rooms/a.walk" => assert_inside(&err, room),
            other => panic!("{err}: names a file that was never read: {other}"),
        }
    }
});
