//! [`ViewOptions`] (how the selection and the helpers are shown, how objects are picked), and
//! the view and option commands that change them and the [`Settings`].

use walkedit_ecs::{StateHash, StateHasher};
use walkedit_engine::view::SelectionDisplay;

use super::command::{Command, ViewCommand};
use super::settings::{SelectBy, Settings};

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

/// Applies a view or option command to `view` and `settings`; false when `command` is neither.
pub fn apply_view_command(
    view: &mut ViewOptions,
    settings: &mut Settings,
    command: &Command,
) -> bool {
    match command {
        Command::View(v) => match v {
            ViewCommand::SelectionSolid => view.selection_display = SelectionDisplay::Solid,
            ViewCommand::SelectionTransparent => {
                view.selection_display = SelectionDisplay::Transparent;
            }
            ViewCommand::SelectionWireframe => {
                view.selection_display = SelectionDisplay::Wireframe;
            }
            ViewCommand::SelectionBox => view.selection_display = SelectionDisplay::Box,
            ViewCommand::HintLines => view.hint_lines = !view.hint_lines,
            ViewCommand::Portals => view.portals = !view.portals,
            ViewCommand::Minimap => view.minimap = !view.minimap,
            ViewCommand::Stats => view.stats = !view.stats,
        },
        Command::Option { name, value } => {
            if settings.set(name, value).is_err() {
                return false;
            }
            view.select_by = settings.select_by;
        }
        _ => return false,
    }
    true
}

/// [`apply_view_command`] for a command's text; false when it is not a view or option
/// command, or is refused.
pub fn apply_option_command(
    view: &mut ViewOptions,
    settings: &mut Settings,
    command: &str,
) -> bool {
    Command::parse(command).is_ok_and(|c| apply_view_command(view, settings, &c))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commands_change_the_options() {
        let mut view = ViewOptions::default();
        let mut settings = Settings::default();
        assert!(settings.grouping);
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
        assert!(!settings.grouping);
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
