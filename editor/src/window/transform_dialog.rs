//! The numeric offset/rotation dialog (Edit → "move or turn the selection by numbers",
//! `edit.transform`): the traditional editor operation for what direct manipulation does
//! not do well — thesis §3.2.6: "If one needs an exact rotation by 45 degrees, one opens the
//! rotation operator menu".
//!
//! # Design
//! Three drag-values give an offset in metres and "Apply offset" returns
//! `selection.offset=<dx>,<dy>,<dz>`; an axis choice and an angle in degrees with "Apply
//! rotation" return `selection.rotate=<x|y|z>,<degrees>`. The app moves the selection and its
//! group exactly by that (about the focal object's bounds centre for a turn), without
//! associations, as one undo chunk. What is typed ([`TransformInput`]) stays between frames
//! and between applications, so "Apply offset" twice moves twice; what the dialog shows of
//! the selection ([`TransformView`]) is taken from the app every frame. With nothing
//! selected the fields are disabled and a note says why.

use glam::Vec3;

use crate::app::App;

/// An axis to turn about.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Axis {
    /// World X.
    X,
    /// World Y.
    Y,
    /// World Z (up; the default: turning on the floor).
    #[default]
    Z,
}

impl Axis {
    /// Every axis, in order.
    pub const ALL: [Self; 3] = [Self::X, Self::Y, Self::Z];

    /// Its name in `selection.rotate=<x|y|z>,<degrees>`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::X => "x",
            Self::Y => "y",
            Self::Z => "z",
        }
    }
}

/// What is typed into the dialog (kept between frames).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransformInput {
    /// The offset in metres.
    pub offset: [f32; 3],
    /// The axis to turn about.
    pub axis: Axis,
    /// The angle in degrees (counter-clockwise looking down the axis).
    pub degrees: f32,
}

impl Default for TransformInput {
    fn default() -> Self {
        Self {
            offset: [0.0; 3],
            axis: Axis::Z,
            degrees: 90.0,
        }
    }
}

/// What the dialog shows of the selection this frame.
#[derive(Clone, Debug, PartialEq)]
pub struct TransformView {
    /// How many objects are selected.
    pub selected: usize,
    /// The focal object's name.
    pub focal: String,
    /// The focal object's position (its placement's translation), metres.
    pub position: Vec3,
}

impl TransformView {
    /// The selection of `app`'s last frame; `None` when nothing is selected.
    #[must_use]
    pub fn of(app: &App) -> Option<Self> {
        let selection = app.selection();
        let focal = selection.focal.or(selection.objects.last().copied())?;
        let objects = app.objects();
        let object = focal;
        Some(Self {
            selected: selection.objects.len(),
            focal: objects.name(object).to_owned(),
            position: Vec3::from(objects.placement(object)?.translation),
        })
    }
}

/// `x` as a command writes it: its shortest form, `-0` as `0`, anything not finite as `0`.
fn number(x: f32) -> f32 {
    if x.is_finite() {
        x + 0.0
    } else {
        0.0
    }
}

/// The command moving the selection by `offset` metres.
#[must_use]
pub fn offset_command(offset: [f32; 3]) -> String {
    let [x, y, z] = offset.map(number);
    format!("selection.offset={x},{y},{z}")
}

/// The command turning the selection by `degrees` about `axis`.
#[must_use]
pub fn rotate_command(axis: Axis, degrees: f32) -> String {
    format!("selection.rotate={},{}", axis.name(), number(degrees))
}

/// Draws the dialog into `ui` for `view` (`None`: nothing selected), editing `input`; returns
/// the commands applied.
pub fn draw(
    ui: &mut egui::Ui,
    view: Option<&TransformView>,
    input: &mut TransformInput,
) -> Vec<String> {
    let mut clicked = Vec::new();
    match view {
        Some(v) => {
            let p = v.position;
            ui.label(format!(
                "focal object {} at ({:.3}, {:.3}, {:.3}) m; {} selected",
                v.focal, p.x, p.y, p.z, v.selected
            ));
        }
        None => {
            ui.label("Nothing is selected: shift-click an object to move or turn it by numbers.");
        }
    }
    ui.add_enabled_ui(view.is_some(), |ui| {
        ui.horizontal(|ui| {
            ui.label("offset");
            for (value, axis) in input.offset.iter_mut().zip(["x ", "y ", "z "]) {
                ui.add(
                    egui::DragValue::new(value)
                        .speed(0.01)
                        .range(-1000.0..=1000.0)
                        .prefix(axis)
                        .suffix(" m"),
                );
            }
            if ui.button("Apply offset").clicked() {
                clicked.push(offset_command(input.offset));
            }
        });
        ui.horizontal(|ui| {
            ui.label("turn about");
            for axis in Axis::ALL {
                ui.radio_value(&mut input.axis, axis, axis.name());
            }
            ui.add(
                egui::DragValue::new(&mut input.degrees)
                    .speed(1.0)
                    .range(-360.0..=360.0)
                    .suffix("°"),
            );
            if ui.button("Apply rotation").clicked() {
                clicked.push(rotate_command(input.axis, input.degrees));
            }
        });
        ui.label("Turns are about the focal object's centre; the group moves along.");
    });
    clicked
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::commands::check;
    use crate::input::{CameraMode, CameraPose};
    use crate::window::ui_harness::Harness;
    use walkedit_engine::database::load_text;

    #[test]
    fn commands_are_written_as_the_app_reads_them() {
        assert_eq!(
            offset_command([1.0, 0.0, -0.5]),
            "selection.offset=1,0,-0.5"
        );
        assert_eq!(
            offset_command([0.1, -0.0, 2.25]),
            "selection.offset=0.1,0,2.25"
        );
        assert_eq!(rotate_command(Axis::Z, 45.0), "selection.rotate=z,45");
        assert_eq!(rotate_command(Axis::X, -12.5), "selection.rotate=x,-12.5");
        assert_eq!(
            offset_command([f32::NAN, f32::INFINITY, 1e-7]),
            "selection.offset=0,0,0.0000001"
        );
        for command in [
            offset_command([1.0, 0.0, -0.5]),
            offset_command([1e-7, 1000.0, -999.99]),
            rotate_command(Axis::Y, 360.0),
            rotate_command(Axis::Z, f32::NAN),
        ] {
            assert_eq!(check(&command), Ok(()), "{command}");
        }
    }

    #[test]
    fn it_applies_the_typed_offset_and_rotation() {
        let view = TransformView {
            selected: 2,
            focal: "chair1".to_owned(),
            position: Vec3::new(1.0, 2.0, 0.0),
        };
        let mut input = TransformInput {
            offset: [1.0, 0.0, -0.5],
            ..TransformInput::default()
        };
        let mut h = Harness::new();
        let mut paint = |ui: &mut egui::Ui| draw(ui, Some(&view), &mut input);
        h.settle(&mut paint);
        assert!(h.shows("focal object chair1 at (1.000, 2.000, 0.000) m; 2 selected"));
        assert_eq!(
            h.click("Apply offset", 0, &mut paint),
            ["selection.offset=1,0,-0.5"]
        );
        assert!(h.click("x", 0, &mut paint).is_empty(), "choosing an axis");
        assert_eq!(
            h.click("Apply rotation", 0, &mut paint),
            ["selection.rotate=x,90"]
        );
        assert_eq!(input.axis, Axis::X);
    }

    #[test]
    fn with_nothing_selected_it_says_so_and_applies_nothing() {
        let mut input = TransformInput::default();
        let mut h = Harness::new();
        let mut paint = |ui: &mut egui::Ui| draw(ui, None, &mut input);
        h.settle(&mut paint);
        assert!(h
            .texts
            .iter()
            .any(|(t, _)| t.starts_with("Nothing is selected")));
        assert!(h.click("Apply offset", 0, &mut paint).is_empty());
        assert!(h.click("Apply rotation", 0, &mut paint).is_empty());
    }

    #[test]
    fn the_view_names_the_focal_object_and_its_position() {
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
        assert_eq!(TransformView::of(&app), None);
        let table = app.object_row("table1").unwrap();
        let selected = app.objects().entity(table).expect("an object");
        app.world_mut()
            .resource_mut::<crate::app::Selection>()
            .select_only(selected, Vec3::new(5.0, 4.0, 0.75));
        let view = TransformView::of(&app).expect("a selection");
        assert_eq!(view.focal, "table1");
        assert_eq!(view.selected, 1);
        assert!((view.position - Vec3::new(5.0, 4.0, 0.0)).length() < 1e-6);
    }
}
