//! The window's egui UI: the menu bar, the status line, the help overlay (F1), the options
//! window ([`options_window`]), the numeric offset/rotation dialog ([`transform_dialog`]),
//! the behaviour panel ([`behavior_panel`]), the knapsack panel ([`knapsack_panel`]), the
//! plug-ins panel ([`plugins_panel`]) and the minimap.
//!
//! # Design
//! The UI only shows state and returns the commands clicked, by their stable names and with
//! their arguments (`option.grouping=off`, `selection.offset=1,0,0`, `behavior.add=on-wall`);
//! the window sends them to the app as `Event::Command`s like any shortcut, so whatever the UI
//! does a session can replay, and every string it returns passes [`crate::commands::check`].
//! [`UiState`] holds what the window copies from the app each frame (the status line, the
//! notice, the checks' warnings, the settings, the focal object's behaviour) and what is the UI's own between frames
//! (which windows are open, what is typed into the dialog).

use super::behavior_panel::{self, BehaviorView};
use super::knapsack_panel::{self, KnapsackView};
use super::minimap::{self, MinimapView};
use super::options_window;
use super::plugins_panel::{self, PluginsView};
use super::transform_dialog::{self, TransformInput, TransformView};
use crate::app::{App, Settings, ViewOptions};
use crate::commands::{COMMANDS, EDIT_COMMANDS};

/// What the status line and the overlays show this frame.
#[derive(Clone, Debug, Default)]
pub struct UiState {
    /// The status line.
    pub status: String,
    /// A passing message (a command not built yet, a screenshot written).
    pub message: String,
    /// What the app's last gesture or command could not do (`App::notice`).
    pub notice: Option<String>,
    /// What the checks found (`App::warnings`), each `object: message`, sorted.
    pub warnings: Vec<String>,
    /// Whether the help overlay is open.
    pub help: bool,
    /// Whether the options window is open.
    pub options: bool,
    /// Whether the numeric offset/rotation dialog is open.
    pub transform: bool,
    /// Whether the behaviour panel is shown.
    pub behavior: bool,
    /// The floor-plan minimap of this frame, when it is shown.
    pub minimap: Option<MinimapView>,
    /// The other users' name labels: name, colour, where on the screen (pixels) their eye is.
    pub peer_labels: Vec<(String, [u8; 3], [f32; 2])>,
    /// Plan editing in the minimap, kept between frames.
    pub minimap_edit: minimap::MinimapEdit,
    /// The app's option settings this frame.
    pub settings: Settings,
    /// The app's view options this frame.
    pub view: ViewOptions,
    /// The selection as the dialog shows it (`None`: nothing selected).
    pub selection: Option<TransformView>,
    /// What is typed into the dialog.
    pub transform_input: TransformInput,
    /// The focal object's behaviour (`None`: no focal object).
    pub focal_behavior: Option<BehaviorView>,
    /// Whether the knapsack panel is shown.
    pub knapsack: bool,
    /// The knapsack as the panel shows it.
    pub knapsack_view: KnapsackView,
    /// What is typed into the knapsack panel's rename field.
    pub knapsack_rename: String,
    /// Whether the plug-ins panel is shown.
    pub plugins: bool,
    /// The run-time plug-ins as the panel shows them.
    pub plugins_view: PluginsView,
    /// An unfinished session's journal waiting to be recovered or discarded: what to say.
    pub recovery: Option<String>,
}

impl UiState {
    /// Copies what the windows show from `app`'s last frame (all but the status line, which
    /// the window writes with its frame timings).
    pub fn refresh(&mut self, app: &App) {
        self.minimap = app.options().minimap.then(|| MinimapView::of(app));
        self.peer_labels = peer_labels(app);
        self.notice = app.notice().map(str::to_owned);
        self.warnings = app
            .warnings()
            .all()
            .iter()
            .map(|w| format!("{}: {}", w.object, w.message))
            .collect();
        self.settings.clone_from(app.settings());
        self.view = *app.options();
        self.selection = TransformView::of(app);
        self.focal_behavior = if self.behavior {
            BehaviorView::of(app)
        } else {
            None
        };
        if self.knapsack {
            self.knapsack_view = KnapsackView::of(app);
        }
        if self.plugins {
            self.plugins_view = PluginsView::of(app);
        }
    }

    /// Opens or closes the window `command` stands for (`help`, `edit.options`,
    /// `edit.transform`, `view.behavior`, `view.knapsack`, `view.plugins`); false for any other
    /// command.
    pub fn window_command(&mut self, command: &str) -> bool {
        match command {
            "help" => self.help = !self.help,
            "edit.options" => self.options = true,
            "edit.transform" => self.transform = true,
            "view.behavior" => self.behavior = !self.behavior,
            "view.knapsack" => self.knapsack = !self.knapsack,
            "view.plugins" => self.plugins = !self.plugins,
            _ => return false,
        }
        true
    }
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
    (
        "Shift + left-drag",
        "move the object under the cursor (selecting it) and its group",
    ),
    (
        "Shift + middle-drag",
        "turn the object under the cursor and its group",
    ),
    (
        "Ctrl + drag on a selected object",
        "move or turn the whole selection, grasped there",
    ),
    (
        "Ctrl + click",
        "warp the selection to the surface under the cursor",
    ),
    (
        "Drag back",
        "moving back to where the drag began restores the pose exactly",
    ),
    ("Shift + click on nothing", "clear the selection"),
    (
        "Shift + click on a wall, door or window",
        "select it (Delete deletes it)",
    ),
    (
        "Shift + left-drag on a wall",
        "move it across itself (joined walls stretch, what hangs on it follows); near an end, move that end",
    ),
    (
        "Shift + middle-drag on a wall",
        "turn it about its middle",
    ),
    (
        "Shift + left-drag on a door or window",
        "slide it along its wall",
    ),
    ("Right-drag", "look around (turn and pitch)"),
    (
        "W A S D, arrows",
        "walk forward, left, back, right while held",
    ),
];

/// The menus: (title, command names in order).
const MENUS: &[(&str, &[&str])] = &[
    (
        "File",
        &[
            "file.open",
            "save",
            "file.write_script",
            "file.load_script",
            "screenshot",
            "quit",
        ],
    ),
    (
        "Edit",
        &["undo", "redo", "edit.transform", "simulate", "edit.options"],
    ),
    (
        "Structure",
        &[
            "structure.tool=wall",
            "structure.tool=door",
            "structure.tool=window",
            "structure.tool=select",
            "delete",
        ],
    ),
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
            "view.behavior",
            "view.knapsack",
            "view.plugins",
            "help",
        ],
    ),
];

/// The status line's words for the checks' warnings: the first, and how many more (all of
/// them on hover); `None` when there are none.
#[must_use]
pub fn warnings_status(warnings: &[String]) -> Option<String> {
    let first = warnings.first()?;
    Some(match warnings.len() {
        1 => format!("⚠ {first}"),
        n => format!("⚠ {first} (+{} more)", n - 1),
    })
}

/// The status line's words for a selected wall, door, window or stairs called `name`, while it
/// is dragged (`dragging`) or not.
#[must_use]
pub fn structure_status(name: &str, dragging: bool) -> String {
    if dragging {
        format!("{name} (moving: the storey is rebuilt as it goes)")
    } else {
        format!(
            "{name} (shift-drag moves it, near an end moves the end, shift-middle-drag turns it, \
             Delete deletes it)"
        )
    }
}

/// The status line's words for the structure tool in use (nothing for the select tool).
#[must_use]
pub fn tool_status(tool: walkedit_systems::frame::StructureTool) -> &'static str {
    use walkedit_systems::frame::StructureTool;
    match tool {
        StructureTool::Select => "",
        StructureTool::Wall => "wall tool: click, move, click (Escape stops) | ",
        StructureTool::Door => "door tool: click on a wall | ",
        StructureTool::Window => "window tool: click on a wall | ",
    }
}

/// The status line's words for a drag of `focal` with a moving group of `group` objects (the
/// focal object among them).
#[must_use]
pub fn drag_status(focal: &str, group: usize) -> String {
    format!("moving {focal} (+{} in its group)", group.saturating_sub(1))
}

/// The other users' name labels for `app`'s view: those whose eye is in front of the camera.
fn peer_labels(app: &App) -> Vec<(String, [u8; 3], [f32; 2])> {
    let Some(peers) = app.world().get_resource::<walkedit_systems::frame::Peers>() else {
        return Vec::new();
    };
    let camera = app.camera();
    peers
        .0
        .iter()
        .filter_map(|p| {
            let at =
                crate::app::world_to_pixel(&camera, app.viewport(), p.eye + glam::Vec3::Z * 0.3)?;
            Some((p.user.clone(), p.colour, at))
        })
        .collect()
}

/// Draws the other users' names over their figures.
fn draw_peer_labels(ui: &egui::Ui, labels: &[(String, [u8; 3], [f32; 2])]) {
    let painter = ui.ctx().layer_painter(egui::LayerId::background());
    let scale = ui.ctx().pixels_per_point();
    for (user, [r, g, b], [x, y]) in labels {
        painter.text(
            egui::pos2(x / scale, y / scale),
            egui::Align2::CENTER_BOTTOM,
            user,
            egui::FontId::proportional(14.0),
            egui::Color32::from_rgb(*r, *g, *b),
        );
    }
}

/// Draws the UI into `ui` and returns the commands clicked this frame.
pub fn draw(ui: &mut egui::Ui, state: &mut UiState) -> Vec<String> {
    let mut clicked = Vec::new();
    draw_peer_labels(ui, &state.peer_labels);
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
                            clicked.push((*name).to_owned());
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
            if let Some(notice) = &state.notice {
                ui.separator();
                ui.colored_label(ui.visuals().warn_fg_color, notice);
            }
            if let Some(line) = warnings_status(&state.warnings) {
                ui.separator();
                ui.colored_label(ui.visuals().warn_fg_color, line)
                    .on_hover_text(state.warnings.join("\n"));
            }
            if !state.message.is_empty() {
                ui.separator();
                ui.label(&state.message);
            }
        });
    });
    let ctx = ui.ctx().clone();
    if state.help {
        egui::Window::new("Help (F1)")
            .resizable(false)
            .open(&mut state.help)
            .show(&ctx, |ui| {
                // Taller than a small window: scroll the rest.
                let height = (ctx.content_rect().height() - 120.0).max(120.0);
                egui::ScrollArea::vertical()
                    .max_height(height)
                    .min_scrolled_height(height)
                    .show(ui, |ui| {
                        egui::Grid::new("help").striped(true).show(ui, |ui| {
                            for command in COMMANDS {
                                ui.label(command.shortcut.unwrap_or(""));
                                ui.label(command.name);
                                ui.label(command.help);
                                ui.end_row();
                            }
                            for (form, help) in EDIT_COMMANDS {
                                ui.label("");
                                ui.label(*form);
                                ui.label(*help);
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
            });
    }
    if let Some(view) = &state.minimap {
        egui::Window::new(format!("Minimap: {}", view.storey))
            .id(egui::Id::new("minimap"))
            .default_pos([10.0, 40.0])
            .resizable(false)
            .show(&ctx, |ui| {
                clicked.extend(minimap::draw(ui, view, 240.0, &mut state.minimap_edit));
            });
    }
    if let Some(offer) = &state.recovery {
        egui::Window::new("Recover unsaved edits?")
            .collapsible(false)
            .resizable(false)
            .anchor(egui::Align2::CENTER_CENTER, [0.0, 0.0])
            .show(&ctx, |ui| {
                ui.label(offer.as_str());
                ui.horizontal(|ui| {
                    if ui.button("Recover").clicked() {
                        clicked.push("file.recover".to_owned());
                    }
                    if ui.button("Discard").clicked() {
                        clicked.push("file.discard_journal".to_owned());
                    }
                });
            });
    }
    if state.options {
        egui::Window::new("Options")
            .default_pos([300.0, 40.0])
            .resizable(false)
            .open(&mut state.options)
            .show(&ctx, |ui| {
                clicked.extend(options_window::draw(ui, &state.settings, &state.view));
            });
    }
    if state.transform {
        egui::Window::new("Move or turn by numbers")
            .id(egui::Id::new("transform"))
            .default_pos([300.0, 420.0])
            .resizable(false)
            .open(&mut state.transform)
            .show(&ctx, |ui| {
                clicked.extend(transform_dialog::draw(
                    ui,
                    state.selection.as_ref(),
                    &mut state.transform_input,
                ));
            });
    }
    if state.behavior {
        egui::Window::new("Behaviour")
            .id(egui::Id::new("behavior"))
            .pivot(egui::Align2::RIGHT_TOP)
            .default_pos([ctx.content_rect().right() - 10.0, 40.0])
            .resizable(false)
            .open(&mut state.behavior)
            .show(&ctx, |ui| {
                clicked.extend(behavior_panel::draw(ui, state.focal_behavior.as_ref()));
            });
    }
    if state.knapsack {
        egui::Window::new("Knapsack")
            .id(egui::Id::new("knapsack"))
            .default_pos([10.0, 420.0])
            .resizable(false)
            .open(&mut state.knapsack)
            .show(&ctx, |ui| {
                clicked.extend(knapsack_panel::draw(
                    ui,
                    &state.knapsack_view,
                    &mut state.knapsack_rename,
                ));
            });
    }
    if state.plugins {
        egui::Window::new("Plug-ins")
            .id(egui::Id::new("plugins"))
            .default_pos([340.0, 420.0])
            .resizable(false)
            .open(&mut state.plugins)
            .show(&ctx, |ui| plugins_panel::draw(ui, &state.plugins_view));
    }
    clicked
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use glam::Vec3;
    use walkedit_engine::database::load_text;

    use super::*;
    use crate::input::{CameraMode, CameraPose, Event};
    use crate::window::ui_harness::Harness;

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

    /// A state with a focal object and every window open.
    fn everything_open() -> UiState {
        UiState {
            status: "under cursor: nothing".to_owned(),
            options: true,
            transform: true,
            behavior: true,
            selection: Some(TransformView {
                selected: 1,
                focal: "cup1".to_owned(),
                position: Vec3::new(5.0, 5.0, 0.75),
            }),
            transform_input: TransformInput {
                offset: [0.5, 0.0, 0.0],
                ..TransformInput::default()
            },
            focal_behavior: Some(BehaviorView {
                name: "cup1".to_owned(),
                class: "cup".to_owned(),
                relocation: "on-horizontal".to_owned(),
                chain: vec!["pseudo-gravity".to_owned()],
                relocations: vec!["on-horizontal"],
                associations: vec!["pseudo-gravity", "anti-gravity"],
                rests_on: vec!["table1".to_owned()],
                selected: 1,
            }),
            ..UiState::default()
        }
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
    fn each_window_adds_to_the_frame() {
        let mut base = UiState {
            status: "under cursor: nothing".to_owned(),
            ..UiState::default()
        };
        let without = shapes(&mut base);
        let full = everything_open();
        for (name, mut state) in [
            (
                "recovery",
                UiState {
                    recovery: Some("An unfinished session left 3 unsaved gestures.".into()),
                    ..base.clone()
                },
            ),
            (
                "options",
                UiState {
                    options: true,
                    ..base.clone()
                },
            ),
            (
                "transform",
                UiState {
                    transform: true,
                    selection: full.selection.clone(),
                    ..base.clone()
                },
            ),
            (
                "transform, nothing selected",
                UiState {
                    transform: true,
                    ..base.clone()
                },
            ),
            (
                "behaviour",
                UiState {
                    behavior: true,
                    focal_behavior: full.focal_behavior.clone(),
                    ..base.clone()
                },
            ),
            (
                "knapsack",
                UiState {
                    knapsack: true,
                    ..base.clone()
                },
            ),
        ] {
            let with = shapes(&mut state);
            assert!(with > without, "{name}: {with} shapes, {without} without");
        }
    }

    #[test]
    fn the_help_overlay_lists_the_edit_commands_and_manipulation_bindings() {
        let mut state = UiState {
            help: true,
            ..UiState::default()
        };
        // Tall enough for every row without scrolling.
        let mut h = Harness::with_size(1280.0, 2000.0);
        let mut paint = |ui: &mut egui::Ui| draw(ui, &mut state);
        h.settle(&mut paint);
        for (form, _) in EDIT_COMMANDS {
            assert!(h.shows(form), "help lacks {form}");
        }
        for binding in [
            "Shift + left-drag",
            "Shift + middle-drag",
            "Ctrl + drag on a selected object",
            "Ctrl + click",
            "Drag back",
        ] {
            assert!(h.shows(binding), "help lacks {binding}");
        }
        assert!(h.shows("edit.transform") && h.shows("view.behavior"));
    }

    #[test]
    fn the_status_line_names_the_structure_selected_and_the_tool() {
        use walkedit_systems::frame::StructureTool;
        assert!(structure_status("ground.wall3", false).starts_with("ground.wall3 (shift-drag"));
        assert!(structure_status("ground.wall3", true).contains("rebuilt"));
        assert_eq!(tool_status(StructureTool::Select), "");
        assert!(tool_status(StructureTool::Wall).starts_with("wall tool"));
    }

    #[test]
    fn the_status_line_shows_the_notice_and_the_drag() {
        assert_eq!(drag_status("cup1", 1), "moving cup1 (+0 in its group)");
        assert_eq!(drag_status("table1", 4), "moving table1 (+3 in its group)");
        assert_eq!(drag_status("x", 0), "moving x (+0 in its group)");
        let mut state = UiState {
            status: drag_status("table1", 3),
            notice: Some("nothing to undo".to_owned()),
            ..UiState::default()
        };
        let mut h = Harness::new();
        let mut paint = |ui: &mut egui::Ui| draw(ui, &mut state);
        h.settle(&mut paint);
        assert!(h.shows("moving table1 (+2 in its group)"));
        assert!(h.shows("nothing to undo"));
    }

    #[test]
    fn the_status_line_shows_the_warnings() {
        assert_eq!(warnings_status(&[]), None);
        let warnings = vec![
            "desk: stands in the clear way of door ground.door0".to_owned(),
            "shelf: stands in the clear way of door ground.door1".to_owned(),
        ];
        assert_eq!(
            warnings_status(&warnings[..1]).as_deref(),
            Some("⚠ desk: stands in the clear way of door ground.door0")
        );
        let mut state = UiState {
            status: "under cursor: nothing".to_owned(),
            warnings,
            ..UiState::default()
        };
        let mut h = Harness::new();
        let mut paint = |ui: &mut egui::Ui| draw(ui, &mut state);
        h.settle(&mut paint);
        assert!(h.shows("⚠ desk: stands in the clear way of door ground.door0 (+1 more)"));
    }

    #[test]
    fn menus_open_the_new_windows_by_their_commands() {
        let mut state = UiState::default();
        let mut h = Harness::new();
        let mut paint = |ui: &mut egui::Ui| draw(ui, &mut state);
        h.settle(&mut paint);
        assert!(h.click("Edit", 0, &mut paint).is_empty());
        assert_eq!(
            h.click("move or turn the selection by numbers", 0, &mut paint),
            ["edit.transform"]
        );
        assert!(h.click("View", 0, &mut paint).is_empty());
        assert_eq!(
            h.click("show or hide the behaviour panel", 0, &mut paint),
            ["view.behavior"]
        );
    }

    #[test]
    fn every_command_the_windows_return_is_accepted() {
        let mut state = everything_open();
        let mut h = Harness::new();
        let mut paint = |ui: &mut egui::Ui| draw(ui, &mut state);
        h.settle(&mut paint);
        let mut got = Vec::new();
        for (text, nth) in [
            ("off", 0),
            ("boxes", 0),
            ("transparent", 0),
            ("stats", 0),
            ("Apply offset", 0),
            ("Apply rotation", 0),
            ("remove", 0),
            ("an association…", 0),
            ("anti-gravity", 0),
        ] {
            got.extend(h.click(text, nth, &mut paint));
        }
        assert_eq!(
            got,
            [
                "option.grouping=off",
                "option.select_by=boxes",
                "view.selection_transparent",
                "view.stats",
                "selection.offset=0.5,0,0",
                "selection.rotate=z,90",
                "behavior.remove=pseudo-gravity",
                "behavior.add=anti-gravity",
            ]
        );
        for command in &got {
            assert_eq!(crate::commands::check(command), Ok(()), "{command}");
        }
    }

    /// Draws `state` until settled and clicks each `(text, nth)` in turn; returns the commands.
    fn clicks(h: &mut Harness, state: &mut UiState, texts: &[(&str, usize)]) -> Vec<String> {
        let mut paint = |ui: &mut egui::Ui| draw(ui, state);
        let mut got = h.settle(&mut paint);
        for (text, nth) in texts {
            got.extend(h.click(text, *nth, &mut paint));
        }
        got
    }

    /// Sends `commands` to `app` as one frame's events, and to the UI's windows.
    fn send(app: &mut App, state: &mut UiState, commands: Vec<String>) {
        for command in &commands {
            assert_eq!(crate::commands::check(command), Ok(()), "{command}");
            state.window_command(command);
        }
        let events: Vec<Event> = commands.into_iter().map(Event::Command).collect();
        app.step(&events);
        state.refresh(app);
    }

    #[test]
    fn the_windows_drive_the_app_through_their_commands() {
        let scene = "storey ground 0 3\nslab 0 0 10 10\nbox table 1.2 0.8 0.75\n\
                     instance table1 table translate 5 4 0\n";
        let db = load_text(Path::new("t.walk"), scene).expect("scene loads");
        let pose = CameraPose {
            eye: Vec3::new(5.0, 1.0, 1.6),
            yaw_deg: 90.0,
            pitch_deg: 0.0,
            fov_y_deg: 60.0,
            mode: CameraMode::Fly,
        };
        let mut app = App::new(db, (320, 180), pose);
        app.step(&[]);
        let selected = app.objects().entity(0).expect("an object");
        app.world_mut()
            .resource_mut::<crate::app::Selection>()
            .select_only(selected, Vec3::new(5.0, 4.0, 0.75));
        let mut state = UiState::default();
        state.refresh(&app);
        let mut h = Harness::new();
        let position = |app: &App| {
            Vec3::from(
                app.object_record(0)
                    .expect("an object")
                    .placement
                    .translation,
            )
        };

        // Edit → "move or turn the selection by numbers" opens the dialog; it moves the table.
        let got = clicks(
            &mut h,
            &mut state,
            &[("Edit", 0), ("move or turn the selection by numbers", 0)],
        );
        assert_eq!(got, ["edit.transform"]);
        send(&mut app, &mut state, got);
        assert!(state.transform);
        state.transform_input.offset = [1.0, 0.0, 0.0];
        let got = clicks(&mut h, &mut state, &[("Apply offset", 0)]);
        assert_eq!(got, ["selection.offset=1,0,0"]);
        send(&mut app, &mut state, got);
        assert!((position(&app) - Vec3::new(6.0, 4.0, 0.0)).length() < 1e-5);
        let shown = state.selection.as_ref().expect("still selected");
        assert!((shown.position - Vec3::new(6.0, 4.0, 0.0)).length() < 1e-5);

        // The behaviour panel takes pseudo-gravity out of the chain.
        send(&mut app, &mut state, vec!["view.behavior".to_owned()]);
        let chain = |s: &UiState| s.focal_behavior.as_ref().map(|b| b.chain.clone());
        assert_eq!(chain(&state), Some(vec!["pseudo-gravity".to_owned()]));
        let got = clicks(&mut h, &mut state, &[("remove", 0)]);
        assert_eq!(got, ["behavior.remove=pseudo-gravity"]);
        send(&mut app, &mut state, got);
        assert_eq!(chain(&state), Some(Vec::new()));

        // Edit → undo puts the table back.
        let got = clicks(
            &mut h,
            &mut state,
            &[("Edit", 0), ("undo the last gesture", 0)],
        );
        assert_eq!(got, ["undo"]);
        send(&mut app, &mut state, got);
        assert!((position(&app) - Vec3::new(5.0, 4.0, 0.0)).length() < 1e-5);
        assert_eq!(state.notice, None);
        let got = clicks(
            &mut h,
            &mut state,
            &[("Edit", 0), ("undo the last gesture", 0)],
        );
        send(&mut app, &mut state, got);
        assert_eq!(state.notice.as_deref(), Some("nothing to undo"));
    }

    /// Every window drawn by the real egui renderer on the machine's Vulkan device (lavapipe
    /// on CI), validation-clean; the frame is written to `walkedit-ui-windows.png` in the
    /// system temp folder for a look.
    #[test]
    fn every_window_renders_validation_clean() {
        use walkedit_engine::render::{write_png, EguiFrame, GpuContext, OffscreenEgui};
        let ctx = GpuContext::from_env().unwrap_or_else(|e| {
            panic!(
                "cannot set up Vulkan: {e} (install Mesa's lavapipe: `apt-get install \
                 mesa-vulkan-drivers`)"
            )
        });
        const CLEAR: [u8; 4] = [40, 60, 120, 255];
        let mut state = UiState {
            notice: Some("nothing to undo".to_owned()),
            ..everything_open()
        };
        let egui_ctx = egui::Context::default();
        let mut renderer = OffscreenEgui::new(&ctx).expect("the egui renderer");
        let mut image = None;
        // Windows size themselves in the first frame and fade in over about 0.2 s.
        for step in 0..6 {
            let input = egui::RawInput {
                screen_rect: Some(egui::Rect::from_min_size(
                    egui::Pos2::ZERO,
                    egui::vec2(1280.0, 720.0),
                )),
                time: Some(f64::from(step) * 0.1),
                ..egui::RawInput::default()
            };
            let output = egui_ctx.run_ui(input, |ui| {
                let _ = draw(ui, &mut state);
            });
            let frame = EguiFrame {
                context: &egui_ctx,
                output,
            };
            image = Some(renderer.render(frame, 1280, 720, CLEAR).expect("a frame"));
        }
        let image = image.expect("six frames");
        let _ = write_png(
            &std::env::temp_dir().join("walkedit-ui-windows.png"),
            &image,
        );
        drop(renderer);
        assert_eq!(
            ctx.validation_errors(),
            0,
            "validation errors (printed above)"
        );
        let painted = |x0: u32, y0: u32, x1: u32, y1: u32| {
            let mut n = 0;
            for y in y0..y1 {
                for x in x0..x1 {
                    let at = 4 * (y * image.width + x) as usize;
                    if image.pixels[at..at + 4] != CLEAR {
                        n += 1;
                    }
                }
            }
            n
        };
        // The options, dialog and behaviour windows where they open, and the status line.
        for (name, area) in [
            ("options", (310, 50, 400, 120)),
            ("dialog", (310, 430, 400, 480)),
            ("behaviour", (1100, 50, 1200, 120)),
            ("status line", (0, 700, 1280, 720)),
        ] {
            let (x0, y0, x1, y1) = area;
            let n = painted(x0, y0, x1, y1);
            assert!(n > (x1 - x0) * (y1 - y0) / 2, "{name}: {n} pixels painted");
        }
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
