//! The behaviour panel for the focal object (View → "show or hide the behaviour panel",
//! `view.behavior`): its name and class, its relocation procedure, its ordered chain of
//! association procedures and what it rests on (thesis §3.2.1: "The user can add or remove
//! extra association procedures from the existing set to selected objects during the
//! interactive walkthrough mode").
//!
//! # Design
//! [`BehaviorView::of`] gathers what to show from the app — the focal object's
//! [`Behavior`](walkedit_systems::association::Behavior), the registry's names, its links — as
//! plain data, so the panel is tested without a window. The panel changes nothing itself: a
//! relocation chosen from the combo returns `behavior.relocation=<name>`; each row of the chain
//! has up and down (`behavior.move=<name>,<index>`, the index it moves to) and remove
//! (`behavior.remove=<name>`); the "add" combo lists the registered associations not in the
//! chain (`behavior.add=<name>`, appended at its end). The app applies each command to every
//! selected object, which the panel says; the next frame shows the focal object's new chain.

use crate::app::App;

/// What the panel shows of the focal object this frame.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct BehaviorView {
    /// The focal object's name.
    pub name: String,
    /// Its class's name.
    pub class: String,
    /// Its relocation procedure.
    pub relocation: String,
    /// Its association procedures, in chain order.
    pub chain: Vec<String>,
    /// The registered relocation procedures, in registration order.
    pub relocations: Vec<&'static str>,
    /// The registered association procedures, in registration order.
    pub associations: Vec<&'static str>,
    /// The names of what it rests on.
    pub rests_on: Vec<String>,
    /// How many objects are selected (the commands change them all).
    pub selected: usize,
}

impl BehaviorView {
    /// The focal object of `app`'s last frame; `None` when there is none.
    #[must_use]
    pub fn of(app: &App) -> Option<Self> {
        let selection = app.selection();
        let object = selection.focal?;
        let objects = app.objects();
        let behavior = app.behaviors().of(object);
        let registry = app.registry();
        Some(Self {
            name: objects.name(object).to_owned(),
            class: objects
                .class(object)
                .map_or_else(String::new, |c| c.name.clone()),
            relocation: behavior.relocation,
            chain: behavior.associations,
            relocations: registry.relocation_names(),
            associations: registry.association_names(),
            rests_on: {
                let links = app.links();
                links.names(object).into_iter().map(str::to_owned).collect()
            },
            selected: selection.objects.len(),
        })
    }
}

/// The command giving the selection relocation `name`.
#[must_use]
pub fn relocation_command(name: &str) -> String {
    format!("behavior.relocation={name}")
}

/// The command appending association `name` to the selection's chains.
#[must_use]
pub fn add_command(name: &str) -> String {
    format!("behavior.add={name}")
}

/// The command taking association `name` out of the selection's chains.
#[must_use]
pub fn remove_command(name: &str) -> String {
    format!("behavior.remove={name}")
}

/// The command moving association `name` to place `index` of the chain.
#[must_use]
pub fn move_command(name: &str, index: usize) -> String {
    format!("behavior.move={name},{index}")
}

/// The commands of row `index` of `chain`: (up, down, remove); up is `None` on the first row,
/// down on the last, all `None` past the end.
#[must_use]
pub fn row_commands(
    chain: &[String],
    index: usize,
) -> (Option<String>, Option<String>, Option<String>) {
    let Some(name) = chain.get(index) else {
        return (None, None, None);
    };
    let up = index.checked_sub(1).map(|to| move_command(name, to));
    let down = (index + 1 < chain.len()).then(|| move_command(name, index + 1));
    (up, down, Some(remove_command(name)))
}

/// The registered associations not in `chain`, in registration order (what "add" offers).
#[must_use]
pub fn addable(chain: &[String], associations: &[&'static str]) -> Vec<&'static str> {
    associations
        .iter()
        .copied()
        .filter(|a| !chain.iter().any(|c| c == a))
        .collect()
}

/// Draws the panel into `ui` for `view` (`None`: no focal object); returns the commands
/// clicked.
pub fn draw(ui: &mut egui::Ui, view: Option<&BehaviorView>) -> Vec<String> {
    let mut clicked = Vec::new();
    let Some(v) = view else {
        ui.label("No focal object: shift-click an object to see its behaviour.");
        return clicked;
    };
    ui.heading(format!("{} ({})", v.name, v.class));
    ui.horizontal(|ui| {
        ui.label("relocation");
        egui::ComboBox::from_id_salt("behavior.relocation")
            .selected_text(v.relocation.as_str())
            .show_ui(ui, |ui| {
                for name in &v.relocations {
                    let chosen = *name == v.relocation;
                    if ui.selectable_label(chosen, *name).clicked() && !chosen {
                        clicked.push(relocation_command(name));
                    }
                }
            });
    });
    ui.label("associations, in order:");
    if v.chain.is_empty() {
        ui.label("(none: the relocation alone places it)");
    }
    egui::Grid::new("behavior.chain")
        .striped(true)
        .show(ui, |ui| {
            for (index, name) in v.chain.iter().enumerate() {
                let (up, down, remove) = row_commands(&v.chain, index);
                ui.label(format!("{}.", index + 1));
                ui.label(name.as_str());
                for (label, command) in [("up", up), ("down", down), ("remove", remove)] {
                    let enabled = command.is_some();
                    if ui.add_enabled(enabled, egui::Button::new(label)).clicked() {
                        clicked.extend(command);
                    }
                }
                ui.end_row();
            }
        });
    let offered = addable(&v.chain, &v.associations);
    ui.horizontal(|ui| {
        ui.label("add");
        if offered.is_empty() {
            ui.label("(every association is in the chain)");
            return;
        }
        egui::ComboBox::from_id_salt("behavior.add")
            .selected_text("an association…")
            .show_ui(ui, |ui| {
                for name in &offered {
                    if ui.selectable_label(false, *name).clicked() {
                        clicked.push(add_command(name));
                    }
                }
            });
    });
    let rests_on = if v.rests_on.is_empty() {
        "nothing".to_owned()
    } else {
        v.rests_on.join(", ")
    };
    ui.label(format!("rests on: {rests_on}"));
    ui.separator();
    ui.label(format!(
        "Changes apply to every selected object ({} selected).",
        v.selected
    ));
    clicked
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use glam::Vec3;

    use super::*;
    use crate::commands::check;
    use crate::input::{CameraMode, CameraPose};
    use crate::window::ui_harness::Harness;
    use walkedit_engine::database::load_text;

    fn chain(names: &[&str]) -> Vec<String> {
        names.iter().map(|s| (*s).to_owned()).collect()
    }

    fn view() -> BehaviorView {
        BehaviorView {
            name: "shelf1".to_owned(),
            class: "shelf".to_owned(),
            relocation: "on-horizontal".to_owned(),
            chain: chain(&["pseudo-gravity", "on-wall"]),
            relocations: vec!["on-horizontal", "on-surface"],
            associations: vec!["pseudo-gravity", "anti-gravity", "on-wall"],
            rests_on: vec!["ground.slab0".to_owned()],
            selected: 3,
        }
    }

    #[test]
    fn row_commands_move_up_and_down_and_remove() {
        let c = chain(&["a", "b", "c"]);
        assert_eq!(
            row_commands(&c, 0),
            (
                None,
                Some("behavior.move=a,1".to_owned()),
                Some("behavior.remove=a".to_owned())
            )
        );
        assert_eq!(
            row_commands(&c, 2),
            (
                Some("behavior.move=c,1".to_owned()),
                None,
                Some("behavior.remove=c".to_owned())
            )
        );
        assert_eq!(row_commands(&c, 3), (None, None, None));
        assert_eq!(
            addable(&chain(&["on-wall"]), &["pseudo-gravity", "on-wall"]),
            ["pseudo-gravity"]
        );
        for command in [
            relocation_command("on-surface"),
            add_command("anti-gravity"),
            remove_command("on-wall"),
            move_command("on-wall", 0),
        ] {
            assert_eq!(check(&command), Ok(()), "{command}");
        }
    }

    #[test]
    fn a_row_moved_down_and_up_lands_where_the_app_puts_it() {
        use walkedit_systems::association::{Behavior, BehaviorEdit, Registry};
        let registry = Registry::with_builtins();
        let mut b = Behavior {
            relocation: "on-horizontal".to_owned(),
            associations: chain(&["pseudo-gravity", "anti-gravity"]),
        };
        let (_, down, _) = row_commands(&b.associations, 0);
        let edit = BehaviorEdit::parse(&down.unwrap()).unwrap().unwrap();
        edit.apply(&mut b, &registry).unwrap();
        assert_eq!(b.associations, ["anti-gravity", "pseudo-gravity"]);
        let (up, _, _) = row_commands(&b.associations, 1);
        let edit = BehaviorEdit::parse(&up.unwrap()).unwrap().unwrap();
        edit.apply(&mut b, &registry).unwrap();
        assert_eq!(b.associations, ["pseudo-gravity", "anti-gravity"]);
    }

    #[test]
    fn its_buttons_and_combos_return_the_behaviour_commands() {
        let v = view();
        let mut h = Harness::new();
        let mut paint = |ui: &mut egui::Ui| draw(ui, Some(&v));
        h.settle(&mut paint);
        assert!(h.shows("shelf1 (shelf)"));
        assert!(h.shows("rests on: ground.slab0"));
        assert!(h.shows("Changes apply to every selected object (3 selected)."));
        // The first row's up is disabled; the second row's up moves on-wall to the front.
        assert!(h.click("up", 0, &mut paint).is_empty());
        assert_eq!(h.click("up", 1, &mut paint), ["behavior.move=on-wall,0"]);
        assert_eq!(
            h.click("down", 0, &mut paint),
            ["behavior.move=pseudo-gravity,1"]
        );
        assert_eq!(
            h.click("remove", 1, &mut paint),
            ["behavior.remove=on-wall"]
        );
        // The relocation combo: open it, pick another.
        assert!(h.click("on-horizontal", 0, &mut paint).is_empty());
        assert_eq!(
            h.click("on-surface", 0, &mut paint),
            ["behavior.relocation=on-surface"]
        );
        // The add combo offers only what is not in the chain.
        assert!(h.click("an association…", 0, &mut paint).is_empty());
        assert!(h.shows("anti-gravity"));
        assert_eq!(
            h.click("anti-gravity", 0, &mut paint),
            ["behavior.add=anti-gravity"]
        );
    }

    #[test]
    fn without_a_focal_object_it_says_so() {
        let mut h = Harness::new();
        let mut paint = |ui: &mut egui::Ui| draw(ui, None);
        h.settle(&mut paint);
        assert!(h
            .texts
            .iter()
            .any(|(t, _)| t.starts_with("No focal object")));
    }

    #[test]
    fn the_view_is_the_focal_objects_behaviour() {
        let scene = "storey ground 0 3\nslab 0 0 10 10\nbox lamp 0.3 0.3 0.2\n\
                     behave lamp on-horizontal anti-gravity\nbox cup 0.1 0.1 0.1\n\
                     instance lamp1 lamp translate 5 4 2.8\ninstance cup1 cup translate 2 2 0\n";
        let db = load_text(Path::new("b.walk"), scene).expect("scene loads");
        let pose = CameraPose {
            eye: Vec3::new(5.0, 1.0, 1.6),
            yaw_deg: 90.0,
            pitch_deg: 0.0,
            fov_y_deg: 60.0,
            mode: CameraMode::Fly,
        };
        let mut app = App::builder(db, (320, 180), pose).build().unwrap();
        app.step(&[]);
        assert_eq!(BehaviorView::of(&app), None);
        let lamp = app.object_row("lamp1").unwrap();
        let selected = app.objects().entity(lamp).expect("an object");
        app.world_mut()
            .resource_mut::<crate::app::Selection>()
            .select_only(selected, Vec3::new(5.0, 4.0, 2.9));
        let v = BehaviorView::of(&app).expect("a focal object");
        assert_eq!((v.name.as_str(), v.class.as_str()), ("lamp1", "lamp"));
        assert_eq!(v.relocation, "on-horizontal");
        assert_eq!(v.chain, ["anti-gravity"]);
        assert_eq!(v.relocations, app.registry().relocation_names());
        assert!(v.associations.contains(&"pseudo-gravity"));
        assert_eq!(addable(&v.chain, &v.associations), {
            let mut rest = app.registry().association_names();
            rest.retain(|a| *a != "anti-gravity");
            rest
        });
        assert!(v.rests_on.is_empty(), "nothing has been associated yet");
        assert_eq!(v.selected, 1);
        // The command the panel returns changes the app's behaviour for the selection.
        app.step(&[crate::input::Event::Command(add_command("pseudo-gravity"))]);
        let v = BehaviorView::of(&app).unwrap();
        assert_eq!(v.chain, ["anti-gravity", "pseudo-gravity"]);
    }
}
