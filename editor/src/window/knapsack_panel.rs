//! The knapsack panel (View → "show or hide the knapsack", `view.knapsack`): the knapsack's
//! scrolling list and its buttons (thesis §3.4.2: "a dialog box with a set of buttons and a
//! scrolling list").
//!
//! # Design
//! [`KnapsackView::of`] copies what to show from the app — each item's focal object's name and
//! how many objects travel with it, the item the commands act on, whether anything is selected
//! — as plain data, so the panel is tested without a window. The panel changes nothing itself:
//! clicking an item returns `knapsack.select=<index>`; the buttons return `knapsack.cut`,
//! `knapsack.copy`, `knapsack.paste`, `knapsack.paste_copy`, `knapsack.delete`, and Rename
//! returns `knapsack.rename=<the name typed>`; the app carries them out (each an undoable
//! chunk of the log) and the next frame's list shows the result.

use crate::app::App;

/// What the panel shows this frame.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct KnapsackView {
    /// Each item: its focal object's name and the number of objects in its group.
    pub items: Vec<(String, usize)>,
    /// The item the commands act on (the picked one, else the last).
    pub current: Option<usize>,
    /// Whether anything is selected in the world (what Cut and Copy take).
    pub has_selection: bool,
}

impl KnapsackView {
    /// The knapsack of `app`'s last frame.
    #[must_use]
    pub fn of(app: &App) -> Self {
        let objects = app.objects();
        let knapsack = app.knapsack();
        Self {
            items: knapsack
                .items
                .iter()
                .map(|item| {
                    let name = item
                        .objects(app.world())
                        .and_then(|(focal, _)| objects.entity(focal))
                        .map_or_else(String::new, |o| objects.name(o).to_owned());
                    (name, item.group.len())
                })
                .collect(),
            current: knapsack.current(),
            has_selection: !app.selection().objects.is_empty(),
        }
    }
}

/// The command picking item `index`.
#[must_use]
pub fn select_command(index: usize) -> String {
    format!("knapsack.select={index}")
}

/// The command renaming the current item's focal object to `name` (trimmed); `None` for an
/// empty name.
#[must_use]
pub fn rename_command(name: &str) -> Option<String> {
    let name = name.trim();
    (!name.is_empty()).then(|| format!("knapsack.rename={name}"))
}

/// Draws the panel into `ui` for `view`, with the rename field holding `rename`; returns the
/// commands clicked.
pub fn draw(ui: &mut egui::Ui, view: &KnapsackView, rename: &mut String) -> Vec<String> {
    let mut clicked = Vec::new();
    ui.horizontal(|ui| {
        for (label, command) in [("Cut", "knapsack.cut"), ("Copy", "knapsack.copy")] {
            if ui
                .add_enabled(view.has_selection, egui::Button::new(label))
                .clicked()
            {
                clicked.push(command.to_owned());
            }
        }
    });
    if view.items.is_empty() {
        ui.label("The knapsack is empty: select an object and Cut or Copy it.");
    }
    egui::ScrollArea::vertical()
        .max_height(160.0)
        .show(ui, |ui| {
            for (index, (name, count)) in view.items.iter().enumerate() {
                let text = if *count > 1 {
                    format!("{name} (+{})", count - 1)
                } else {
                    name.clone()
                };
                let current = view.current == Some(index);
                if ui.selectable_label(current, text).clicked() && !current {
                    clicked.push(select_command(index));
                }
            }
        });
    let has_item = view.current.is_some();
    ui.horizontal(|ui| {
        for (label, command) in [
            ("Paste", "knapsack.paste"),
            ("Paste copy", "knapsack.paste_copy"),
            ("Delete", "knapsack.delete"),
        ] {
            if ui.add_enabled(has_item, egui::Button::new(label)).clicked() {
                clicked.push(command.to_owned());
            }
        }
    });
    ui.horizontal(|ui| {
        ui.add(egui::TextEdit::singleline(rename).desired_width(140.0));
        let command = rename_command(rename);
        let enabled = has_item && command.is_some();
        if ui
            .add_enabled(enabled, egui::Button::new("Rename"))
            .clicked()
        {
            clicked.extend(command);
        }
    });
    clicked
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use glam::Vec3;
    use walkedit_engine::database::load_text;

    use super::*;
    use crate::commands::check;
    use crate::input::{CameraMode, CameraPose, Event};
    use crate::window::ui_harness::Harness;

    fn view() -> KnapsackView {
        KnapsackView {
            items: vec![("desk1".to_owned(), 3), ("cup1_x7k2pq".to_owned(), 1)],
            current: Some(1),
            has_selection: true,
        }
    }

    #[test]
    fn its_list_and_buttons_return_knapsack_commands_the_session_check_accepts() {
        let v = view();
        let mut rename = "desk2".to_owned();
        let mut h = Harness::new();
        let mut paint = |ui: &mut egui::Ui| draw(ui, &v, &mut rename);
        h.settle(&mut paint);
        assert!(h.shows("desk1 (+2)") && h.shows("cup1_x7k2pq"));
        let mut all = Vec::new();
        for label in ["Cut", "Copy", "Paste", "Paste copy", "Delete", "Rename"] {
            all.extend(h.click(label, 0, &mut paint));
        }
        assert_eq!(
            all,
            [
                "knapsack.cut",
                "knapsack.copy",
                "knapsack.paste",
                "knapsack.paste_copy",
                "knapsack.delete",
                "knapsack.rename=desk2"
            ]
        );
        assert_eq!(h.click("desk1 (+2)", 0, &mut paint), ["knapsack.select=0"]);
        assert!(
            h.click("cup1_x7k2pq", 0, &mut paint).is_empty(),
            "already current"
        );
        for command in &all {
            assert_eq!(check(command), Ok(()), "{command}");
        }
        assert_eq!(check(&select_command(0)), Ok(()));
        assert_eq!(rename_command("  "), None);
    }

    #[test]
    fn an_empty_knapsack_offers_only_cut_and_copy() {
        let v = KnapsackView::default();
        let mut rename = String::new();
        let mut h = Harness::new();
        let mut paint = |ui: &mut egui::Ui| draw(ui, &v, &mut rename);
        h.settle(&mut paint);
        assert!(h
            .texts
            .iter()
            .any(|(t, _)| t.starts_with("The knapsack is empty")));
        for label in ["Cut", "Copy", "Paste", "Paste copy", "Delete", "Rename"] {
            assert!(
                h.click(label, 0, &mut paint).is_empty(),
                "{label} is disabled"
            );
        }
    }

    #[test]
    fn the_view_follows_the_apps_knapsack() {
        let scene = "storey ground 0 3\nslab 0 0 10 10\nbox desk 1.2 0.6 0.7\n\
                     instance desk1 desk translate 5 4 0\n";
        let db = load_text(Path::new("k.walk"), scene).expect("scene loads");
        let pose = CameraPose {
            eye: Vec3::new(5.0, 1.0, 1.6),
            yaw_deg: 90.0,
            pitch_deg: -20.0,
            fov_y_deg: 60.0,
            mode: CameraMode::Fly,
        };
        let mut app = App::builder(db, (320, 180), pose).build().unwrap();
        app.step(&[]);
        assert_eq!(KnapsackView::of(&app), KnapsackView::default());
        let selected = app.objects().entity(0).expect("an object");
        app.world_mut()
            .resource_mut::<crate::app::Selection>()
            .select_only(selected, Vec3::new(5.0, 4.0, 0.7));
        app.step(&[Event::Command("knapsack.copy".to_owned())]);
        let v = KnapsackView::of(&app);
        assert_eq!(v.items.len(), 1);
        assert!(v.items[0].0.starts_with("desk1_"), "{:?}", v.items);
        assert_eq!((v.current, v.has_selection), (Some(0), true));
        app.step(&[Event::Command("knapsack.cut".to_owned())]);
        let v = KnapsackView::of(&app);
        assert_eq!(v.items.len(), 2);
        assert_eq!(v.items[1], ("desk1".to_owned(), 1));
        assert!(!v.has_selection, "the cut took the selection");
    }
}
