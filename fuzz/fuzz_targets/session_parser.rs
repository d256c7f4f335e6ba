//! Fuzzes the session, state and hashes readers: no input may panic, every error must point at
//! a line and column inside the text and stay on one line, and every session that reads must
//! read back unchanged from its canonical text (likewise a state document).

#![no_main]

use libfuzzer_sys::fuzz_target;
use walkedit::session::hashes;
use walkedit::session::state::StateDoc;
use walkedit::session::{Session, SessionError};

/// Panics unless `err` points inside `text` (a column may be one past the end of its line).
fn assert_inside(err: &SessionError, text: &str) {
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
    match Session::parse(&text, "fuzz.json") {
        Ok(session) => {
            let canonical = session.to_json();
            let back = Session::parse(&canonical, "canonical.json")
                .unwrap_or_else(|e| panic!("canonical text refused: {e}\n{canonical}"));
            assert_eq!(back, session);
            assert_eq!(back.to_json(), canonical);
            let _ = session.frame_count();
            for events in session.frames_expanded().take(1000) {
                let _ = events.len();
            }
        }
        Err(err) => assert_inside(&err, &text),
    }
    match StateDoc::parse(&text, "fuzz.json") {
        Ok(state) => {
            let back = StateDoc::parse(&state.to_json(), "canonical.json")
                .unwrap_or_else(|e| panic!("canonical state refused: {e}"));
            assert_eq!(back, state);
        }
        Err(err) => assert_inside(&err, &text),
    }
    match hashes::parse(&text, "fuzz.txt") {
        Ok(list) => assert_eq!(
            hashes::parse(&hashes::to_text(&list), "c.txt").unwrap(),
            list
        ),
        Err(err) => assert_inside(&err, &text),
    }
});
