//! The plug-ins panel (View → "show or hide the plug-ins panel", `view.plugins`): every
//! run-time plug-in loaded, its procedures and systems, and the last error of each — a call
//! that failed, or a reload that did not take.
//!
//! # Design
//! [`PluginsView::of`] copies what to show from the app as plain data, so the panel is tested
//! without a window; the panel only shows (it returns no commands). A plug-in is reloaded by
//! saving its file (the window looks twice a second), not from the panel.

use crate::app::App;

/// One plug-in's row.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PluginRow {
    /// Its file, as given.
    pub file: String,
    /// Its relocations and associations.
    pub procedures: Vec<String>,
    /// Its systems.
    pub systems: Vec<String>,
    /// Why its last reload failed (the old version runs), if it did.
    pub reload_error: Option<String>,
    /// Its last failed call, and how many calls failed.
    pub last_error: Option<(String, u64)>,
}

/// What the panel shows this frame.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PluginsView {
    /// One row per plug-in, in load order.
    pub rows: Vec<PluginRow>,
}

impl PluginsView {
    /// The plug-ins of `app`.
    #[must_use]
    pub fn of(app: &App) -> Self {
        let rows = app
            .script_plugins()
            .0
            .iter()
            .map(|p| {
                let status = p.host.status();
                PluginRow {
                    file: p.file.display().to_string(),
                    procedures: p.procedures.iter().map(|s| (*s).to_owned()).collect(),
                    systems: p.systems.iter().map(|s| (*s).to_owned()).collect(),
                    reload_error: p.reload_error.clone(),
                    last_error: status.last_error.map(|e| (e, status.failures)),
                }
            })
            .collect();
        Self { rows }
    }
}

/// The words listing `names` (or saying there are none).
fn list(names: &[String]) -> String {
    if names.is_empty() {
        "none".to_owned()
    } else {
        names.join(", ")
    }
}

/// Draws the panel into `ui` for `view`.
pub fn draw(ui: &mut egui::Ui, view: &PluginsView) {
    if view.rows.is_empty() {
        ui.label(
            "No run-time plug-ins. Load one with `plugin \"file.luau\"` in the scene, \
             --plugin FILE, or a file in ~/.config/walkedit/plugins.",
        );
        return;
    }
    for row in &view.rows {
        ui.strong(&row.file);
        ui.label(format!("procedures: {}", list(&row.procedures)));
        ui.label(format!("systems: {}", list(&row.systems)));
        if let Some(why) = &row.reload_error {
            ui.colored_label(
                egui::Color32::from_rgb(230, 120, 60),
                format!("not reloaded: {why}"),
            );
        }
        match &row.last_error {
            Some((error, failures)) => {
                ui.colored_label(
                    egui::Color32::from_rgb(230, 80, 80),
                    format!("last error ({failures} failed calls): {error}"),
                );
            }
            None => {
                ui.label("no errors");
            }
        }
        ui.separator();
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use glam::Vec3;
    use walkedit_engine::database::load_text;

    use super::*;
    use crate::input::{CameraMode, CameraPose};
    use crate::window::ui_harness::Harness;

    #[test]
    fn the_panel_lists_each_plugin_with_its_procedures_systems_and_last_error() {
        let dir = std::env::temp_dir().join(format!("walkedit-panel-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("panel.luau");
        std::fs::write(
            &file,
            "walkedit.association('nudge', function() error('always') end)\n\
             walkedit.system('idle', { after = 'sync_spatial' }, function() end)\n",
        )
        .unwrap();
        let db = load_text(
            Path::new("room.walk"),
            "storey g 0 3\nslab 0 0 4 4\nbox b 1 1 1\nbehave b on-horizontal nudge\ninstance a b translate 2 2 0\n",
        )
        .unwrap();
        let pose = CameraPose {
            eye: Vec3::new(2.0, 0.2, 1.6),
            yaw_deg: 90.0,
            pitch_deg: -30.0,
            fov_y_deg: 60.0,
            mode: CameraMode::Fly,
        };
        let mut app = App::builder(db, (320, 180), pose)
            .script_plugins(std::slice::from_ref(&file))
            .and_then(crate::app::AppBuilder::build)
            .unwrap();
        let view = PluginsView::of(&app);
        assert_eq!(view.rows.len(), 1);
        assert_eq!(view.rows[0].procedures, ["nudge"]);
        assert_eq!(view.rows[0].systems, ["idle"]);
        assert_eq!(view.rows[0].last_error, None);

        use crate::input::{Button, Event, Mods};
        let shift = Mods {
            shift: true,
            ..Mods::default()
        };
        app.step(&[
            Event::PointerWorld(Vec3::new(2.0, 2.0, 1.0)),
            Event::Down(Button::Left, shift),
        ]);
        app.step(&[Event::PointerWorld(Vec3::new(2.5, 2.0, 1.0))]);
        app.step(&[Event::Up(Button::Left, shift)]);
        let view = PluginsView::of(&app);
        let (error, failures) = view.rows[0].last_error.clone().expect("the call failed");
        assert!(error.starts_with("panel.luau:1: always"), "{error}");
        assert!(failures >= 1);

        let mut h = Harness::new();
        h.settle(&mut |ui| {
            draw(ui, &view);
            Vec::new()
        });
        assert!(h.shows(&file.display().to_string()), "the file is listed");
        assert!(h.shows("procedures: nudge"));
        assert!(h.shows("systems: idle"));
        assert!(
            h.shows(&format!("last error ({failures} failed calls): {error}")),
            "the error is shown"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
