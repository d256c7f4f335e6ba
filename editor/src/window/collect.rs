//! The events collected for the next app frame: winit's input, already named in the
//! session's terms ([`super::keys`]), turned into [`Event`]s as `docs/session-format.md`
//! describes them.

use crate::input::{Button, Event, Mods};

use super::keys;

/// Degrees turned per pixel of right-drag.
pub const LOOK_DEG_PER_PIXEL: f32 = 0.2;

/// The input state between app frames: events pending, modifiers and keys and buttons held.
#[derive(Clone, Debug, Default)]
pub struct Collector {
    /// Events for the next app frame.
    pending: Vec<Event>,
    /// The modifiers held.
    mods: Mods,
    /// Walking keys held, in the order pressed.
    held: Vec<&'static str>,
    /// Buttons whose press went to the app (their release goes there too).
    app_buttons: Vec<Button>,
    /// The last pointer position sent.
    cursor: Option<[f32; 2]>,
}

impl Collector {
    /// The modifiers held.
    #[must_use]
    pub fn mods(&self) -> Mods {
        self.mods
    }

    /// Adds an event to the next frame.
    pub fn push(&mut self, event: Event) {
        self.pending.push(event);
    }

    /// The modifiers became `new`: one `Key("Shift"|"Alt"|"Ctrl")` event per change.
    pub fn modifiers(&mut self, new: Mods) {
        for (name, mods) in keys::modifier_events(self.mods, new) {
            self.pending.push(Event::Key(name.to_owned(), mods));
        }
        self.mods = new;
    }

    /// A key went down (`pressed`) or up; returns the command it is the shortcut of, which
    /// the caller sends. Walking keys are held (one `Key` per frame); other keys are one
    /// `Key` event per press, repeats ignored.
    pub fn key(&mut self, name: &'static str, pressed: bool, repeat: bool) -> Option<&'static str> {
        if keys::is_walk_key(name) && !self.mods.ctrl && !self.mods.alt {
            if !pressed {
                self.held.retain(|k| *k != name);
            } else if !self.held.contains(&name) {
                self.held.push(name);
            }
            return None;
        }
        if !pressed {
            self.held.retain(|k| *k != name);
            return None;
        }
        if repeat {
            return None;
        }
        let command = keys::shortcut(name, self.mods);
        if command.is_none() {
            self.pending.push(Event::Key(name.to_owned(), self.mods));
        }
        command
    }

    /// A mouse button went down or up. A press egui wants (`to_egui`) does not reach the app;
    /// a release reaches it when its press did.
    pub fn button(&mut self, button: Button, pressed: bool, to_egui: bool) {
        if pressed {
            if !to_egui {
                self.app_buttons.push(button);
                self.pending.push(Event::Down(button, self.mods));
            }
        } else if let Some(i) = self.app_buttons.iter().position(|b| *b == button) {
            self.app_buttons.remove(i);
            self.pending.push(Event::Up(button, self.mods));
        }
    }

    /// The pointer moved to pixel (`x`, `y`): a `Pointer` event, and a look (`Walk` turn and
    /// pitch) while the right button is held.
    pub fn cursor_moved(&mut self, x: f32, y: f32) {
        if self.cursor == Some([x, y]) {
            return;
        }
        if let (Some([ox, oy]), true) = (self.cursor, self.app_buttons.contains(&Button::Right)) {
            self.pending.push(Event::Walk {
                forward: 0.0,
                strafe: 0.0,
                turn_deg: -(x - ox) * LOOK_DEG_PER_PIXEL,
                pitch_deg: -(y - oy) * LOOK_DEG_PER_PIXEL,
            });
        }
        self.cursor = Some([x, y]);
        self.pending.push(Event::Pointer([x, y]));
    }

    /// The events of the next app frame: those collected, then one `Key` per walking key
    /// held.
    pub fn take_frame(&mut self) -> Vec<Event> {
        let mut events = std::mem::take(&mut self.pending);
        for key in &self.held {
            events.push(Event::Key((*key).to_owned(), self.mods));
        }
        events
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(name: &str, mods: Mods) -> Event {
        Event::Key(name.to_owned(), mods)
    }

    #[test]
    fn held_walk_keys_repeat_every_frame_until_released() {
        let mut c = Collector::default();
        assert_eq!(c.key("W", true, false), None);
        assert_eq!(c.key("W", true, true), None);
        assert_eq!(c.take_frame(), vec![key("W", Mods::NONE)]);
        assert_eq!(c.take_frame(), vec![key("W", Mods::NONE)]);
        c.key("W", false, false);
        assert!(c.take_frame().is_empty());
    }

    #[test]
    fn shortcuts_return_their_command_and_other_keys_are_events() {
        let mut c = Collector::default();
        let ctrl = Mods {
            ctrl: true,
            ..Mods::NONE
        };
        c.modifiers(ctrl);
        assert_eq!(c.key("Z", true, false), Some("undo"));
        assert_eq!(c.key("Z", false, false), None);
        assert_eq!(c.key("W", true, false), None, "Ctrl+W is not a walk");
        c.modifiers(Mods::NONE);
        assert_eq!(c.key("Escape", true, false), Some("selection.clear"));
        assert_eq!(c.key("G", true, false), None);
        assert_eq!(c.key("G", true, true), None);
        assert_eq!(
            c.take_frame(),
            vec![
                key("Ctrl", ctrl),
                key("W", ctrl),
                key("Ctrl", Mods::NONE),
                key("G", Mods::NONE)
            ]
        );
    }

    #[test]
    fn clicks_egui_takes_do_not_reach_the_app_and_right_drag_looks() {
        let mut c = Collector::default();
        c.button(Button::Left, true, true);
        c.button(Button::Left, false, false);
        assert!(c.take_frame().is_empty(), "a menu click selects nothing");
        let shift = Mods {
            shift: true,
            ..Mods::NONE
        };
        c.cursor_moved(10.0, 20.0);
        c.modifiers(shift);
        c.button(Button::Right, true, false);
        c.cursor_moved(15.0, 20.0);
        c.cursor_moved(15.0, 20.0);
        c.button(Button::Right, false, false);
        let frame = c.take_frame();
        assert_eq!(
            frame,
            vec![
                Event::Pointer([10.0, 20.0]),
                key("Shift", shift),
                Event::Down(Button::Right, shift),
                Event::Walk {
                    forward: 0.0,
                    strafe: 0.0,
                    turn_deg: -5.0 * LOOK_DEG_PER_PIXEL,
                    pitch_deg: 0.0
                },
                Event::Pointer([15.0, 20.0]),
                Event::Up(Button::Right, shift),
            ]
        );
    }

    #[test]
    fn middle_button_drags_carry_the_ctrl_modifier() {
        let mut c = Collector::default();
        let ctrl = Mods {
            ctrl: true,
            ..Mods::NONE
        };
        c.modifiers(ctrl);
        c.button(Button::Middle, true, false);
        c.cursor_moved(30.0, 40.0);
        c.button(Button::Middle, false, false);
        c.modifiers(Mods::NONE);
        assert_eq!(
            c.take_frame(),
            vec![
                key("Ctrl", ctrl),
                Event::Down(Button::Middle, ctrl),
                Event::Pointer([30.0, 40.0]),
                Event::Up(Button::Middle, ctrl),
                key("Ctrl", Mods::NONE),
            ],
            "a middle drag turns, and does not look around"
        );
    }
}
