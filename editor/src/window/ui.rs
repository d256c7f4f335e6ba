//! The window's egui UI: the menu bar, the status line, the help overlay (F1) and the
//! placeholder windows. It only shows state and returns the commands clicked, by their stable
//! names; the window sends them to the app like any shortcut.

use super::minimap::{self, MinimapView};
use crate::commands::COMMANDS;

/// What the status line and the overlays show this frame.
#[derive(Clone, Debug, Default)]
pub struct UiState {
    /// The status line.
    pub status: String,
    /// A passing message (a command not built yet, a screenshot written).
    pub message: String,
    /// Whether the help overlay is open.
    pub help: bool,
    /// Whether the options placeholder is open.
    pub options: bool,
    /// The floor-plan minimap of this frame, when it is shown.
    pub minimap: Option<MinimapView>,
}

/// The mouse bindings the help overlay lists after the commands.
pub const MOUSE_BINDINGS: &[(&str, &str)] = &[
    (
        "Shift + hover",
        "show the box of the object under the cursor",
    ),
    (
        "Shift + click",
        "select the object under the cursor (only it)",
    ),
    ("Alt + click", "add or remove an object from the selection"),
    ("Right-drag", "look around (turn and pitch)"),
    (
        "W A S D, arrows",
        "walk forward, left, back, right while held",
    ),
];

/// The menus: (title, command names in order).
const MENUS: &[(&str, &[&str])] = &[
    ("File", &["file.open", "save", "screenshot", "quit"]),
    ("Edit", &["undo", "redo", "edit.options"]),
    (
        "View",
        &[
            "view.walk",
            "view.fly",
            "view.toggle_mode",
            "view.selection_solid",
            "view.selection_transparent",
            "view.selection_wireframe",
            "view.selection_box",
            "view.hint_lines",
            "view.portals",
            "view.minimap",
            "view.stats",
            "help",
        ],
    ),
];

/// Draws the UI into `ui` and returns the commands clicked this frame.
pub fn draw(ui: &mut egui::Ui, state: &mut UiState) -> Vec<&'static str> {
    let mut clicked = Vec::new();
    egui::Panel::top("menu").show(ui, |ui| {
        egui::MenuBar::new().ui(ui, |ui| {
            for (title, names) in MENUS {
                ui.menu_button(*title, |ui| {
                    for name in *names {
                        let info = COMMANDS.iter().find(|c| c.name == *name);
                        let label = info.map_or(*name, |c| c.help);
                        let shortcut = info.and_then(|c| c.shortcut).unwrap_or("");
                        let button = egui::Button::new(label).shortcut_text(shortcut);
                        if ui.add(button).clicked() {
                            clicked.push(*name);
                            ui.close();
                        }
                    }
                });
            }
        });
    });
    egui::Panel::bottom("status").show(ui, |ui| {
        ui.horizontal(|ui| {
            ui.label(&state.status);
            if !state.message.is_empty() {
                ui.separator();
                ui.label(&state.message);
            }
        });
    });
    let ctx = ui.ctx().clone();
    if state.help {
        egui::Window::new("Help (F1)")
            .open(&mut state.help)
            .show(&ctx, |ui| {
                egui::Grid::new("help").striped(true).show(ui, |ui| {
                    for command in COMMANDS {
                        ui.label(command.shortcut.unwrap_or(""));
                        ui.label(command.name);
                        ui.label(command.help);
                        ui.end_row();
                    }
                    for (binding, help) in MOUSE_BINDINGS {
                        ui.label(*binding);
                        ui.label("");
                        ui.label(*help);
                        ui.end_row();
                    }
                });
            });
    }
    if let Some(view) = &state.minimap {
        egui::Window::new(format!("Minimap: {}", view.storey))
            .id(egui::Id::new("minimap"))
            .default_pos([10.0, 40.0])
            .resizable(false)
            .show(&ctx, |ui| minimap::draw(ui, view, 240.0));
    }
    if state.options {
        egui::Window::new("Options")
            .open(&mut state.options)
            .show(&ctx, |ui| {
                ui.label("Not yet: the option settings (select by faces or boxes, ...) go here.");
            });
    }
    clicked
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Shapes egui paints for `state` on its second frame (windows size themselves first).
    fn shapes(state: &mut UiState) -> usize {
        let ctx = egui::Context::default();
        let mut clicked = Vec::new();
        let mut count = 0;
        for _ in 0..2 {
            let input = egui::RawInput {
                screen_rect: Some(egui::Rect::from_min_size(
                    egui::Pos2::ZERO,
                    egui::vec2(1280.0, 720.0),
                )),
                ..egui::RawInput::default()
            };
            let mut output = ctx.run_ui(input, |ui| clicked.extend(draw(ui, state)));
            // No renderer takes the font atlas here.
            output.textures_delta.clear();
            count = output.shapes.len();
        }
        assert!(clicked.is_empty(), "nothing was clicked: {clicked:?}");
        count
    }

    #[test]
    fn the_help_overlay_adds_to_the_menu_and_status_line() {
        let mut closed = UiState {
            status: "under cursor: nothing".to_owned(),
            ..UiState::default()
        };
        let mut open = UiState {
            help: true,
            ..closed.clone()
        };
        let without = shapes(&mut closed);
        let with = shapes(&mut open);
        assert!(without > 0);
        assert!(with > without, "{with} shapes with help, {without} without");
        assert!(open.help, "the overlay stays open until closed");
    }

    #[test]
    fn every_menu_item_is_a_listed_command() {
        for (_, names) in MENUS {
            for name in *names {
                assert!(crate::commands::find(name).is_some(), "{name}");
            }
        }
    }
}
