//! [`ViewOptions`] (how the selection and the helpers are shown, how objects are picked) and
//! [`Settings`] (the `option.<name>=<value>` values of [`super::commands::OPTIONS`]), and the
//! commands that change them.

use walkedit_ecs::{StateHash, StateHasher};
use walkedit_engine::view::SelectionDisplay;

use super::commands::OPTIONS;

/// How the pointer picks objects (thesis §2.3.3).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SelectBy {
    /// The first face the ray meets (the default).
    #[default]
    Faces,
    /// The nearest object whose world box the ray enters (faster, and catches thin objects).
    Boxes,
}

/// The view's display options (resource).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ViewOptions {
    /// How selected objects are drawn (`view.selection_*`).
    pub selection_display: SelectionDisplay,
    /// Axis hint lines through the selection point (`view.hint_lines`).
    pub hint_lines: bool,
    /// The portal/cell debug view (`view.portals`).
    pub portals: bool,
    /// The floor-plan minimap (`view.minimap`).
    pub minimap: bool,
    /// The frame statistics (`view.stats`).
    pub stats: bool,
    /// Picking by faces or boxes (`option.select_by=faces|boxes`).
    pub select_by: SelectBy,
}

impl StateHash for ViewOptions {
    fn state_hash(&self, hasher: &mut StateHasher) {
        let display: u8 = match self.selection_display {
            SelectionDisplay::Solid => 0,
            SelectionDisplay::Transparent => 1,
            SelectionDisplay::Wireframe => 2,
            SelectionDisplay::Box => 3,
        };
        hasher.add(&display);
        hasher.add(&self.hint_lines);
        hasher.add(&self.portals);
        hasher.add(&self.minimap);
        hasher.add(&self.stats);
        hasher.add(&(self.select_by == SelectBy::Boxes));
    }
}

/// The value of every option of [`OPTIONS`], in its order (resource); each starts at its
/// default (the first value listed).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Settings {
    /// One value per entry of [`OPTIONS`].
    pub values: Vec<&'static str>,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            values: OPTIONS.iter().map(|o| o.values[0]).collect(),
        }
    }
}

impl Settings {
    /// The value of option `name`, if it is one.
    #[must_use]
    pub fn get(&self, name: &str) -> Option<&'static str> {
        let at = OPTIONS.iter().position(|o| o.name == name)?;
        self.values.get(at).copied()
    }

    /// Sets `option.<name>=<value>` from its setting text `name=value`; false when the option
    /// or the value is unknown (nothing changes).
    pub fn set(&mut self, setting: &str) -> bool {
        let Some((name, value)) = setting.split_once('=') else {
            return false;
        };
        let Some(at) = OPTIONS.iter().position(|o| o.name == name) else {
            return false;
        };
        let Some(known) = OPTIONS[at].values.iter().find(|v| **v == value) else {
            return false;
        };
        match self.values.get_mut(at) {
            Some(slot) => {
                *slot = known;
                true
            }
            None => false,
        }
    }
}

impl StateHash for Settings {
    fn state_hash(&self, hasher: &mut StateHasher) {
        hasher.add(&self.values.len());
        for value in &self.values {
            hasher.add(*value);
        }
    }
}

/// Applies a view or option command to `view` and `settings`; false when `command` is neither.
pub fn apply_option_command(
    view: &mut ViewOptions,
    settings: &mut Settings,
    command: &str,
) -> bool {
    match command {
        "view.selection_solid" => view.selection_display = SelectionDisplay::Solid,
        "view.selection_transparent" => view.selection_display = SelectionDisplay::Transparent,
        "view.selection_wireframe" => view.selection_display = SelectionDisplay::Wireframe,
        "view.selection_box" => view.selection_display = SelectionDisplay::Box,
        "view.hint_lines" => view.hint_lines = !view.hint_lines,
        "view.portals" => view.portals = !view.portals,
        "view.minimap" => view.minimap = !view.minimap,
        "view.stats" => view.stats = !view.stats,
        _ => {
            let Some(setting) = command.strip_prefix("option.") else {
                return false;
            };
            if !settings.set(setting) {
                return false;
            }
            if let Some(by) = settings.get("select_by") {
                view.select_by = if by == "boxes" {
                    SelectBy::Boxes
                } else {
                    SelectBy::Faces
                };
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commands_change_the_options() {
        let mut view = ViewOptions::default();
        let mut settings = Settings::default();
        assert_eq!(settings.get("grouping"), Some("on"));
        assert!(apply_option_command(
            &mut view,
            &mut settings,
            "option.select_by=boxes"
        ));
        assert_eq!(view.select_by, SelectBy::Boxes);
        assert!(apply_option_command(
            &mut view,
            &mut settings,
            "option.grouping=off"
        ));
        assert_eq!(settings.get("grouping"), Some("off"));
        assert!(!apply_option_command(
            &mut view,
            &mut settings,
            "option.grouping=maybe"
        ));
        assert!(!apply_option_command(&mut view, &mut settings, "undo"));
        assert!(apply_option_command(
            &mut view,
            &mut settings,
            "view.selection_box"
        ));
        assert_eq!(view.selection_display, SelectionDisplay::Box);
        assert!(apply_option_command(
            &mut view,
            &mut settings,
            "view.hint_lines"
        ));
        assert!(view.hint_lines);
    }
}
