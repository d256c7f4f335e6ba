//! The options window (Edit → Options, `edit.options`): the collision-modelling test panel of
//! the thesis's WKCM (§4.2.6: collision checking, simulation, the repulsion constant), every
//! option of [`commands::OPTIONS`](crate::commands::OPTIONS) as a row of radio buttons, one per value,
//! the current one marked (thesis §3.2.5: "this assumption may be asserted in the options menu
//! of WALKEDIT"), and the view's display options as radio buttons and toggles.
//!
//! # Design
//! The window changes nothing itself: it shows the app's [`Settings`] and [`ViewOptions`] of
//! this frame and returns the command a click stands for — `option.<name>=<value>` for a
//! value that is not the current one, a `view.*` command for a display choice or toggle —
//! which the window sends to the app like any menu item. The next frame shows the new value
//! because the app changed it, so the window never disagrees with a replayed session.

use walkedit_engine::view::SelectionDisplay;

use crate::app::{Settings, ViewOptions};
use crate::commands::{NumberRange, OPTIONS};

/// Each selection display: its `view.*` command and its label.
pub const DISPLAYS: &[(SelectionDisplay, &str, &str)] = &[
    (SelectionDisplay::Solid, "view.selection_solid", "solid"),
    (
        SelectionDisplay::Transparent,
        "view.selection_transparent",
        "transparent",
    ),
    (
        SelectionDisplay::Wireframe,
        "view.selection_wireframe",
        "wireframe",
    ),
    (SelectionDisplay::Box, "view.selection_box", "box"),
];

/// Each view toggle: its `view.*` command and its label.
pub const TOGGLES: &[(&str, &str)] = &[
    ("view.hint_lines", "hint lines"),
    ("view.portals", "portals"),
    ("view.minimap", "minimap"),
    ("view.stats", "stats"),
];

/// What each option does, shown when the pointer rests on its name.
const OPTION_HELP: &[(&str, &str)] = &[
    ("grouping", "objects resting on the selection move with it"),
    ("select_by", "pick objects by their faces or by their boxes"),
    ("collision", "stop moving objects at what they would hit"),
    (
        "simulation",
        "while held, the object settles under gravity and contact forces and is pulled to the pointer",
    ),
    (
        "repulsion",
        "the repulsion constant k (m³/s²) that lets stuck sliding contacts go; raise it if objects stick, lower it if they bounce",
    ),
    ("scaling", "allow the scaling relocation"),
    ("redo", "what a new edit does with the gestures undone"),
    (
        "one_reference",
        "assume one reference per object and no insertion: search each cell once",
    ),
    (
        "grouping_steps",
        "how many objects the grouping search asks per frame",
    ),
    (
        "eye_height",
        "the walking eye's height over the floor in metres (initial: as found at the start)",
    ),
    (
        "rise",
        "the percentage of a too-low eye height made up each frame (thesis 4.1: 75)",
    ),
    (
        "fall_acceleration",
        "how fast a fall speeds up, metres per second squared",
    ),
    (
        "landing_damping",
        "the speed in m/s a landing takes off the bounce (small falls do not bounce)",
    ),
    (
        "small_step",
        "a drop smaller than this percentage of the eye height is a gentle step down",
    ),
    (
        "toe_hold",
        "how far ahead, in percent of the eye height, a second ray bridges cracks",
    ),
    ("walk_collision", "walking stops at walls and furniture"),
    (
        "capsule_radius",
        "how close in metres the walking body comes to walls and furniture",
    ),
    (
        "step_over",
        "what is lower than this many metres is walked onto, not into",
    ),
    (
        "elevator_speed",
        "how fast elevator cars move, metres per second",
    ),
    (
        "wall_thickness",
        "how thick the wall tool and structure.wall draw walls, metres",
    ),
    ("door_width", "how wide the door tool cuts doors, metres"),
    (
        "door_head",
        "how high above the floor new doors reach, metres",
    ),
    ("window_width", "how wide the window tool cuts windows, metres"),
    (
        "window_sill",
        "how high above the floor new windows begin, metres",
    ),
    (
        "window_head",
        "how high above the floor new windows reach, metres",
    ),
];

/// The height of the scrolled list of options, points (the collision panel above it and the view
/// choices below it keep the window above the dialogs that open under it).
const OPTIONS_HEIGHT: f32 = 120.0;

/// The command setting option `name` to `value`.
#[must_use]
pub fn option_command(name: &str, value: &str) -> String {
    format!("option.{name}={value}")
}

/// Whether view toggle `command` is on in `view`.
#[must_use]
pub fn toggle_is_on(view: &ViewOptions, command: &str) -> bool {
    match command {
        "view.hint_lines" => view.hint_lines,
        "view.portals" => view.portals,
        "view.minimap" => view.minimap,
        "view.stats" => view.stats,
        _ => false,
    }
}

/// The test panel of the thesis's WKCM (§4.2.6): collision checking and simulation on or off,
/// the repulsion constant, and a button settling the selection now.
fn draw_collision_panel(ui: &mut egui::Ui, settings: &Settings, clicked: &mut Vec<String>) {
    ui.heading("Collision modelling");
    ui.horizontal(|ui| {
        for (name, label) in [
            ("collision", "collision checking"),
            ("simulation", "simulation"),
        ] {
            let mut on = settings.text(name).as_deref() == Some("on");
            let help = OPTION_HELP.iter().find(|(n, _)| *n == name);
            if ui
                .checkbox(&mut on, label)
                .on_hover_text(help.map_or("", |(_, h)| *h))
                .clicked()
            {
                clicked.push(option_command(name, if on { "on" } else { "off" }));
            }
        }
    });
    ui.horizontal(|ui| {
        let current = settings.text("repulsion").unwrap_or_default();
        let values = OPTIONS
            .iter()
            .find(|o| o.name == "repulsion")
            .map_or(&[][..], |o| o.values);
        egui::ComboBox::from_label("repulsion k (m³/s²)")
            .selected_text(current)
            .show_ui(ui, |ui| {
                for value in values {
                    let chosen = settings.holds("repulsion", value);
                    if ui.selectable_label(chosen, *value).clicked() && !chosen {
                        clicked.push(option_command("repulsion", value));
                    }
                }
            });
        if ui
            .button("settle now")
            .on_hover_text("let the selection settle under gravity (simulate)")
            .clicked()
        {
            clicked.push("simulate".to_owned());
        }
    });
    ui.separator();
}

/// A number option's field: any value in its range, sent as an option command when changed.
fn number_field(
    ui: &mut egui::Ui,
    settings: &Settings,
    name: &str,
    range: NumberRange,
    clicked: &mut Vec<String>,
) {
    let Some(mut value) = settings
        .text(name)
        .and_then(|text| text.parse::<f64>().ok())
    else {
        return;
    };
    let before = value;
    let speed = (range.max - range.min) / 500.0;
    let field = egui::DragValue::new(&mut value)
        .range(range.min..=range.max)
        .speed(speed);
    let field = if range.whole {
        field.fixed_decimals(0)
    } else {
        field
    };
    if ui.add(field).changed() && value != before {
        clicked.push(option_command(name, &value.to_string()));
    }
}

/// Draws the options' rows into `ui`; returns the commands clicked.
pub fn draw(ui: &mut egui::Ui, settings: &Settings, view: &ViewOptions) -> Vec<String> {
    let mut clicked = Vec::new();
    draw_collision_panel(ui, settings, &mut clicked);
    // The list scrolls: with the gravity options it is taller than the room above the
    // dialogs that open below it.
    egui::ScrollArea::vertical()
        .id_salt("options_list")
        .max_height(OPTIONS_HEIGHT)
        .show(ui, |ui| {
            egui::Grid::new("options").striped(true).show(ui, |ui| {
                for option in OPTIONS {
                    let help = OPTION_HELP.iter().find(|(n, _)| *n == option.name);
                    ui.label(option.name)
                        .on_hover_text(help.map_or("", |(_, h)| *h));
                    ui.horizontal(|ui| {
                        for value in option.values {
                            let chosen = settings.holds(option.name, value);
                            if ui.radio(chosen, *value).clicked() && !chosen {
                                clicked.push(option_command(option.name, value));
                            }
                        }
                        if let Some(range) = option.number {
                            number_field(ui, settings, option.name, range, &mut clicked);
                        }
                    });
                    ui.end_row();
                }
            });
        });
    ui.separator();
    ui.heading("View");
    ui.horizontal(|ui| {
        ui.label("selection shown");
        for (display, command, label) in DISPLAYS {
            let chosen = view.selection_display == *display;
            if ui.radio(chosen, *label).clicked() && !chosen {
                clicked.push((*command).to_owned());
            }
        }
    });
    ui.horizontal(|ui| {
        for (command, label) in TOGGLES {
            let mut on = toggle_is_on(view, command);
            if ui.checkbox(&mut on, *label).clicked() {
                clicked.push((*command).to_owned());
            }
        }
    });
    clicked
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::apply_option_command;
    use crate::commands::check;
    use crate::window::ui_harness::Harness;

    #[test]
    fn every_command_it_can_return_is_accepted() {
        for option in OPTIONS {
            for value in option.values {
                let command = option_command(option.name, value);
                assert_eq!(check(&command), Ok(()), "{command}");
            }
        }
        for (_, command, _) in DISPLAYS {
            assert_eq!(check(command), Ok(()), "{command}");
        }
        for (command, _) in TOGGLES {
            assert_eq!(check(command), Ok(()), "{command}");
            // A toggle reads back what its command changed.
            let mut view = ViewOptions::default();
            let before = toggle_is_on(&view, command);
            assert!(apply_option_command(
                &mut view,
                &mut Settings::default(),
                command
            ));
            assert_ne!(toggle_is_on(&view, command), before, "{command}");
        }
        assert_eq!(option_command("grouping", "off"), "option.grouping=off");
    }

    /// Draws the window for `settings` and `view` and clicks the `nth` `text` if given.
    fn run(
        h: &mut Harness,
        settings: &Settings,
        view: &ViewOptions,
        click: Option<(&str, usize)>,
    ) -> Vec<String> {
        let mut paint = |ui: &mut egui::Ui| draw(ui, settings, view);
        h.settle(&mut paint);
        match click {
            Some((text, nth)) => h.click(text, nth, &mut paint),
            None => Vec::new(),
        }
    }

    #[test]
    fn clicking_a_value_returns_its_option_command_and_the_app_applies_it() {
        let mut settings = Settings::default();
        let mut view = ViewOptions::default();
        let mut h = Harness::new();
        run(&mut h, &settings, &view, None);
        assert!(h.shows("grouping") && h.shows("select_by") && h.shows("redo"));
        // The first "off" is grouping's (its values are on, off).
        let got = run(&mut h, &settings, &view, Some(("off", 0)));
        assert_eq!(got, ["option.grouping=off"]);
        // The current value returns nothing.
        assert!(run(&mut h, &settings, &view, Some(("faces", 0))).is_empty());
        let got = run(&mut h, &settings, &view, Some(("boxes", 0)));
        assert_eq!(got, ["option.select_by=boxes"]);
        for command in &got {
            assert!(apply_option_command(&mut view, &mut settings, command));
        }
        assert_eq!(settings.text("select_by").as_deref(), Some("boxes"));
        // Now "faces" is the one to click, and "boxes" returns nothing.
        assert!(run(&mut h, &settings, &view, Some(("boxes", 0))).is_empty());
        let got = run(&mut h, &settings, &view, Some(("faces", 0)));
        assert_eq!(got, ["option.select_by=faces"]);
    }

    #[test]
    fn view_choices_and_toggles_return_their_view_commands() {
        let settings = Settings::default();
        let view = ViewOptions {
            minimap: true,
            ..ViewOptions::default()
        };
        let mut h = Harness::new();
        let mut paint = |ui: &mut egui::Ui| draw(ui, &settings, &view);
        h.settle(&mut paint);
        assert_eq!(
            h.click("wireframe", 0, &mut paint),
            ["view.selection_wireframe"]
        );
        assert!(h.click("solid", 0, &mut paint).is_empty(), "already solid");
        assert_eq!(h.click("hint lines", 0, &mut paint), ["view.hint_lines"]);
        assert_eq!(h.click("minimap", 0, &mut paint), ["view.minimap"]);
    }

    #[test]
    fn the_collision_panel_switches_checking_and_simulation_and_settles() {
        let mut settings = Settings::default();
        let mut view = ViewOptions::default();
        let mut h = Harness::new();
        run(&mut h, &settings, &view, None);
        assert!(h.shows("Collision modelling") && h.shows("repulsion k (m³/s²)"));
        let got = run(&mut h, &settings, &view, Some(("collision checking", 0)));
        assert_eq!(got, ["option.collision=on"]);
        let got = run(&mut h, &settings, &view, Some(("simulation", 0)));
        assert_eq!(got, ["option.simulation=on"]);
        for command in &got {
            assert!(apply_option_command(&mut view, &mut settings, command));
        }
        assert!(settings.simulation);
        // Checked now: clicking turns it off.
        let got = run(&mut h, &settings, &view, Some(("simulation", 0)));
        assert_eq!(got, ["option.simulation=off"]);
        let got = run(&mut h, &settings, &view, Some(("settle now", 0)));
        assert_eq!(got, ["simulate"]);
        assert_eq!(check("simulate"), Ok(()));
    }

    #[test]
    fn every_option_has_its_help() {
        for option in crate::commands::OPTIONS {
            assert!(
                OPTION_HELP.iter().any(|(n, _)| *n == option.name),
                "no help for option {}",
                option.name
            );
        }
    }
}
