//! winit's keys and modifiers in the session's terms: key names as `docs/session-format.md`
//! spells them, [`Mods`], and the shortcuts that stand for commands.

use winit::keyboard::{KeyCode, ModifiersState};

use crate::input::Mods;

/// The session name of a physical key (layout independent, so W/A/S/D sit where they are on
/// any keyboard); `None` for keys a session cannot name (modifiers, media keys...).
#[must_use]
pub fn key_name(code: KeyCode) -> Option<&'static str> {
    use KeyCode as K;
    const LETTERS: [&str; 26] = [
        "A", "B", "C", "D", "E", "F", "G", "H", "I", "J", "K", "L", "M", "N", "O", "P", "Q", "R",
        "S", "T", "U", "V", "W", "X", "Y", "Z",
    ];
    let letters = [
        K::KeyA,
        K::KeyB,
        K::KeyC,
        K::KeyD,
        K::KeyE,
        K::KeyF,
        K::KeyG,
        K::KeyH,
        K::KeyI,
        K::KeyJ,
        K::KeyK,
        K::KeyL,
        K::KeyM,
        K::KeyN,
        K::KeyO,
        K::KeyP,
        K::KeyQ,
        K::KeyR,
        K::KeyS,
        K::KeyT,
        K::KeyU,
        K::KeyV,
        K::KeyW,
        K::KeyX,
        K::KeyY,
        K::KeyZ,
    ];
    if let Some(i) = letters.iter().position(|&k| k == code) {
        return Some(LETTERS[i]);
    }
    Some(match code {
        K::Digit0 => "0",
        K::Digit1 => "1",
        K::Digit2 => "2",
        K::Digit3 => "3",
        K::Digit4 => "4",
        K::Digit5 => "5",
        K::Digit6 => "6",
        K::Digit7 => "7",
        K::Digit8 => "8",
        K::Digit9 => "9",
        K::F1 => "F1",
        K::F2 => "F2",
        K::F3 => "F3",
        K::F4 => "F4",
        K::F5 => "F5",
        K::F6 => "F6",
        K::F7 => "F7",
        K::F8 => "F8",
        K::F9 => "F9",
        K::F10 => "F10",
        K::F11 => "F11",
        K::F12 => "F12",
        K::Escape => "Escape",
        K::Delete => "Delete",
        K::Backspace => "Backspace",
        K::Tab => "Tab",
        K::Enter | K::NumpadEnter => "Enter",
        K::Space => "Space",
        K::ArrowUp => "Up",
        K::ArrowDown => "Down",
        K::ArrowLeft => "Left",
        K::ArrowRight => "Right",
        K::Home => "Home",
        K::End => "End",
        K::PageUp => "PageUp",
        K::PageDown => "PageDown",
        K::Insert => "Insert",
        _ => return None,
    })
}

/// winit's modifier state as [`Mods`] (the super/logo key is not one of the editor's).
#[must_use]
pub fn mods_of(state: ModifiersState) -> Mods {
    Mods {
        shift: state.shift_key(),
        alt: state.alt_key(),
        ctrl: state.control_key(),
    }
}

/// The `Key("Shift"|"Alt"|"Ctrl", mods)` events that take the modifiers from `old` to `new`,
/// each carrying the modifiers held after it (so letting go of shift carries no `shift`).
#[must_use]
pub fn modifier_events(old: Mods, new: Mods) -> Vec<(&'static str, Mods)> {
    let mut events = Vec::new();
    let mut now = old;
    if old.shift != new.shift {
        now.shift = new.shift;
        events.push(("Shift", now));
    }
    if old.alt != new.alt {
        now.alt = new.alt;
        events.push(("Alt", now));
    }
    if old.ctrl != new.ctrl {
        now.ctrl = new.ctrl;
        events.push(("Ctrl", now));
    }
    events
}

/// Whether a key walks while it is held (one `Key` event per frame): W/A/S/D and the arrows.
#[must_use]
pub fn is_walk_key(name: &str) -> bool {
    matches!(
        name,
        "W" | "A" | "S" | "D" | "Up" | "Down" | "Left" | "Right"
    )
}

/// The command a key with modifiers is the shortcut of (`commands::COMMANDS`' shortcuts).
#[must_use]
pub fn shortcut(key: &str, mods: Mods) -> Option<&'static str> {
    if mods.alt {
        return None;
    }
    if mods.ctrl {
        return Some(match (key, mods.shift) {
            ("Z", false) => "undo",
            ("Z", true) | ("Y", false) => "redo",
            ("S", false) => "save",
            ("O", false) => "file.open",
            ("Q", false) => "quit",
            ("X", false) => "knapsack.cut",
            ("C", false) => "knapsack.copy",
            ("V", false) => "knapsack.paste",
            _ => return None,
        });
    }
    if mods.shift {
        return None;
    }
    Some(match key {
        "Delete" => "delete",
        "F1" => "help",
        "F12" => "screenshot",
        "Tab" => "view.toggle_mode",
        "Escape" => "selection.clear",
        "H" => "view.hint_lines",
        "M" => "view.minimap",
        "E" => "elevator.ride",
        "U" => "selection.whole",
        "O" => "door.toggle",
        "B" => "structure.tool=wall",
        "N" => "structure.tool=door",
        "I" => "structure.tool=window",
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::commands;
    use crate::session::check_key;

    #[test]
    fn key_names_are_the_session_spellings() {
        assert_eq!(key_name(KeyCode::KeyW), Some("W"));
        assert_eq!(key_name(KeyCode::ArrowLeft), Some("Left"));
        assert_eq!(key_name(KeyCode::F1), Some("F1"));
        assert_eq!(key_name(KeyCode::ShiftLeft), None);
        for code in [
            KeyCode::KeyA,
            KeyCode::Digit7,
            KeyCode::Escape,
            KeyCode::PageDown,
        ] {
            let name = key_name(code).expect("a named key");
            assert!(check_key(name).is_ok(), "{name}");
        }
    }

    #[test]
    fn shortcuts_name_listed_commands() {
        let ctrl = Mods {
            ctrl: true,
            ..Mods::NONE
        };
        let ctrl_shift = Mods {
            shift: true,
            ..ctrl
        };
        assert_eq!(shortcut("Z", ctrl), Some("undo"));
        assert_eq!(shortcut("Z", ctrl_shift), Some("redo"));
        assert_eq!(shortcut("Y", ctrl), Some("redo"));
        assert_eq!(shortcut("Delete", Mods::NONE), Some("delete"));
        assert_eq!(shortcut("E", Mods::NONE), Some("elevator.ride"));
        assert_eq!(shortcut("S", ctrl), Some("save"));
        assert_eq!(shortcut("S", Mods::NONE), None, "S alone walks back");
        assert_eq!(shortcut("Delete", ctrl), None);
        assert_eq!(shortcut("Tab", Mods::NONE), Some("view.toggle_mode"));
        assert_eq!(shortcut("Escape", Mods::NONE), Some("selection.clear"));
        assert_eq!(shortcut("W", Mods::NONE), None);
        for key in [
            "Z", "Y", "S", "O", "Q", "X", "C", "V", "Delete", "F1", "F12", "Tab",
        ] {
            for mods in [Mods::NONE, ctrl, ctrl_shift] {
                if let Some(name) = shortcut(key, mods) {
                    assert!(commands::find(name).is_some(), "{name}");
                }
            }
        }
    }

    #[test]
    fn modifier_changes_are_one_key_event_each() {
        let shift = Mods {
            shift: true,
            ..Mods::NONE
        };
        assert_eq!(modifier_events(Mods::NONE, shift), vec![("Shift", shift)]);
        assert_eq!(
            modifier_events(shift, Mods::NONE),
            vec![("Shift", Mods::NONE)]
        );
        assert!(modifier_events(shift, shift).is_empty());
    }
}
