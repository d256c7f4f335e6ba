//! Fuzzes the edit-script reader: no input may panic, every error stays on one line and points
//! at a line of the text, and every script that reads reads back unchanged from its canonical
//! text.

#![no_main]

use libfuzzer_sys::fuzz_target;
use walkedit::script::Script;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    match Script::parse(&text, "fuzz.script") {
        Ok(script) => {
            let canonical = script.to_text();
            let back = Script::parse(&canonical, "canonical.script")
                .unwrap_or_else(|e| panic!("canonical text refused: {e}\n{canonical}"));
            assert_eq!(back, script);
            assert_eq!(back.to_text(), canonical);
        }
        Err(e) => {
            let lines = text.split('\n').count() as u32;
            assert!(e.line >= 1 && e.line <= lines.max(1), "{e}");
            assert!(!e.to_string().contains('\n'), "{e:?}");
        }
    }
});
