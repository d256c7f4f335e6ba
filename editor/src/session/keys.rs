//! The key names a session's `key` events accept: one spelling per key, as the help overlay
//! shows shortcuts (upper-case letters, `F1`..`F12`, named keys).

/// Every key name a `key` event accepts, in the order the format document lists them.
pub const KEYS: &[&str] = &[
    "A",
    "B",
    "C",
    "D",
    "E",
    "F",
    "G",
    "H",
    "I",
    "J",
    "K",
    "L",
    "M",
    "N",
    "O",
    "P",
    "Q",
    "R",
    "S",
    "T",
    "U",
    "V",
    "W",
    "X",
    "Y",
    "Z",
    "0",
    "1",
    "2",
    "3",
    "4",
    "5",
    "6",
    "7",
    "8",
    "9",
    "F1",
    "F2",
    "F3",
    "F4",
    "F5",
    "F6",
    "F7",
    "F8",
    "F9",
    "F10",
    "F11",
    "F12",
    "Escape",
    "Delete",
    "Backspace",
    "Tab",
    "Enter",
    "Space",
    "Up",
    "Down",
    "Left",
    "Right",
    "Home",
    "End",
    "PageUp",
    "PageDown",
    "Insert",
    "Shift",
    "Alt",
    "Ctrl",
];

/// Checks a `key` event's name; the error says what is accepted.
pub fn check_key(name: &str) -> Result<(), String> {
    if KEYS.contains(&name) {
        return Ok(());
    }
    let upper = name.to_ascii_uppercase();
    if name.len() == 1 && KEYS.contains(&upper.as_str()) {
        return Err(format!("key names are upper case: {upper:?}, not {name:?}"));
    }
    if let Some(known) = KEYS.iter().find(|k| k.eq_ignore_ascii_case(name)) {
        return Err(format!("key {name:?} is spelt {known:?}"));
    }
    Err(format!(
        "unknown key {name:?} (letters A-Z, digits 0-9, F1-F12, Escape, Delete, Backspace, Tab, \
         Enter, Space, Up, Down, Left, Right, Home, End, PageUp, PageDown, Insert)"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_are_unique_and_misspellings_get_a_hint() {
        let mut keys = KEYS.to_vec();
        keys.sort_unstable();
        keys.dedup();
        assert_eq!(keys.len(), KEYS.len());
        assert!(check_key("F12").is_ok());
        assert!(check_key("a").unwrap_err().contains("\"A\""));
        assert!(check_key("escape").unwrap_err().contains("\"Escape\""));
        assert!(check_key("F13").unwrap_err().contains("unknown key"));
    }
}
