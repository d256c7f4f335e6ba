//! Selection as thesis §2.3.1 describes it, on the `room` preset: shift-click, alt-click
//! toggling, the focal object and selection point, the hover box while shift is held, clearing,
//! selection by boxes, and unknown object indices.

mod app_support;

use app_support::{app_in_room, centre, click_at, object, pose, ALT, SHIFT, VIEWPORT};
use glam::Vec3;
use walkedit::app::{App, Selection};
use walkedit::input::{Button, CameraMode, Event, Mods};
use walkedit_engine::view::{HOVER_COLOR, SELECTION_COLOR};

#[test]
fn shift_click_selects_the_object_under_the_pointer_with_focal_and_point() {
    let mut app = app_in_room();
    let chair = object(&app, "chair1");
    let at = centre(&app, chair);
    app.step(&click_at(at, SHIFT));
    assert_eq!(app.selected_rows(), vec![chair]);
    assert_eq!(app.focal_row(), Some(chair));
    let point = app.selection().point.expect("a selection point");
    let bounds = app.object_record(chair).expect("an object").bounds;
    let grown = walkedit_engine::geom::Aabb::from_corners(
        bounds.min - Vec3::splat(1e-3),
        bounds.max + Vec3::splat(1e-3),
    );
    assert!(grown.contains(point), "{point} on the chair {bounds:?}");
    // The packet: the chair selected and focal, its black box and the octahedron.
    let input = app.frame_input();
    assert_eq!(input.selected, &[chair as u32]);
    assert_eq!(input.focal, Some(chair as u32));
    let overlays = input.overlays.expect("overlay lines");
    assert_eq!(
        overlays.see_through.vertices.len(),
        24 + 24,
        "box and octahedron"
    );
    assert!(overlays
        .see_through
        .vertices
        .iter()
        .all(|v| v.color == SELECTION_COLOR));
    // Re-grasping the same object elsewhere moves the selection point.
    let seat = Vec3::new(at.x, at.y, bounds.min.z + 0.45);
    app.step(&click_at(seat, SHIFT));
    assert_eq!(app.selected_rows(), vec![chair]);
    assert_ne!(app.selection().point, Some(point));
}

#[test]
fn alt_click_toggles_a_second_object_and_the_focal_object_follows() {
    let mut app = app_in_room();
    let chair = object(&app, "chair1");
    let desk = object(&app, "desk1");
    app.step(&click_at(centre(&app, chair), SHIFT));
    let chair_point = app.selection().point;
    // The desk top, right of the chair as seen from the eye.
    let desk_top = Vec3::new(1.5, 4.1, 0.75);
    app.step(&click_at(desk_top, ALT));
    assert_eq!(app.selected_rows(), vec![chair, desk]);
    assert_eq!(app.focal_row(), Some(desk));
    let desk_point = app.selection().point.expect("a point on the desk");
    assert!(desk_point.distance(desk_top) < 0.05, "{desk_point}");
    assert_eq!(app.frame_input().selected.len(), 2);
    // Alt-click the focal desk again: out, and the chair is focal with its own point.
    app.step(&click_at(desk_top, ALT));
    assert_eq!(app.selected_rows(), vec![chair]);
    assert_eq!(app.focal_row(), Some(chair));
    assert_eq!(app.selection().point, chair_point);
    // In again, then the chair out: the desk stays focal.
    app.step(&click_at(desk_top, ALT));
    app.step(&click_at(centre(&app, chair), ALT));
    assert_eq!(app.selected_rows(), vec![desk]);
    assert_eq!(app.focal_row(), Some(desk));
    // Shift-click selects alone.
    app.step(&click_at(centre(&app, chair), SHIFT));
    assert_eq!(app.selected_rows(), vec![chair]);
}

#[test]
fn shift_click_on_the_floor_or_a_wall_clears_and_alt_click_on_nothing_keeps() {
    let mut app = app_in_room();
    let chair = object(&app, "chair1");
    app.step(&click_at(centre(&app, chair), SHIFT));
    assert_eq!(app.selection().objects.len(), 1);
    // Alt-click on the floor changes nothing.
    let floor = Vec3::new(2.2, 2.5, 0.0);
    app.step(&click_at(floor, ALT));
    assert_eq!(app.selected_rows(), vec![chair]);
    app.step(&click_at(floor, SHIFT));
    assert_eq!(*app.selection(), Selection::default());
    assert!(app.frame_input().selected.is_empty());
    assert!(app.frame_input().overlays.unwrap().see_through.is_empty());
    // The command clears too.
    app.step(&click_at(centre(&app, chair), SHIFT));
    app.step(&[Event::Command("selection.clear".into())]);
    assert!(app.selection().objects.is_empty());
}

#[test]
fn the_hover_box_shows_only_while_shift_is_held() {
    let mut app = app_in_room();
    let chair = object(&app, "chair1");
    app.step(&[Event::PointerWorld(centre(&app, chair))]);
    // Under the pointer (for the status line), but no box without shift.
    assert_eq!(app.hover(), Some(chair));
    assert_eq!(app.frame_input().hovered, None);
    assert!(app.frame_input().overlays.unwrap().is_empty());
    app.step(&[Event::Key("Shift".into(), SHIFT)]);
    assert_eq!(app.frame_input().hovered, Some(chair as u32));
    let overlays = app.frame_input().overlays.unwrap();
    assert_eq!(overlays.world.vertices.len(), 24, "the white box");
    assert!(overlays
        .world
        .vertices
        .iter()
        .all(|v| v.color == HOVER_COLOR));
    // The pointer moves off the chair onto the floor: no hover.
    app.step(&[Event::PointerWorld(Vec3::new(2.2, 2.5, 0.0))]);
    assert_eq!(app.hover(), None);
    assert_eq!(app.frame_input().hovered, None);
    // Back on the chair, then shift released.
    app.step(&[Event::PointerWorld(centre(&app, chair))]);
    assert_eq!(app.frame_input().hovered, Some(chair as u32));
    app.step(&[Event::Key("Shift".into(), Mods::NONE)]);
    assert_eq!(app.frame_input().hovered, None);
    // A shift-click shows it on its frame; the release without shift hides it.
    app.step(&[Event::Down(Button::Left, SHIFT)]);
    assert_eq!(app.frame_input().hovered, Some(chair as u32));
    app.step(&[Event::Up(Button::Left, Mods::NONE)]);
    assert_eq!(app.frame_input().hovered, None);
}

#[test]
fn selection_by_boxes_picks_an_object_whose_box_the_ray_enters_between_its_faces() {
    // Just above the floor, south of the desk, looking north under it: the ray passes below
    // the desk's front panel, between its sides, and meets the north wall.
    let eye = Vec3::new(0.5, 3.0, 0.15);
    let mut app = App::new(
        app_support::room(),
        VIEWPORT,
        pose(eye, 90.0, 0.0, CameraMode::Walk),
    );
    let desk = object(&app, "desk1");
    let under = Vec3::new(0.5, 4.2, 0.15);
    app.step(&click_at(under, SHIFT));
    assert!(
        app.selection().objects.is_empty(),
        "by faces the ray meets only the wall: {:?}",
        app.selection()
    );
    app.step(&[Event::Command("option.select_by=boxes".into())]);
    app.step(&click_at(under, SHIFT));
    assert_eq!(app.selected_rows(), vec![desk]);
    let point = app.selection().point.unwrap();
    let bounds = app.object_record(desk).expect("an object").bounds;
    assert!(
        (point.y - bounds.min.y).abs() < 1e-3,
        "enters the box's south face: {point}"
    );
}

#[test]
fn display_commands_reach_the_packet() {
    let mut app = app_in_room();
    let chair = object(&app, "chair1");
    app.step(&click_at(centre(&app, chair), SHIFT));
    let plain = app.frame_input().overlays.unwrap().world.vertices.len();
    app.step(&[
        Event::Command("view.hint_lines".into()),
        Event::Command("view.selection_transparent".into()),
    ]);
    assert!(app.options().hint_lines);
    let input = app.frame_input();
    assert_eq!(input.overlays.unwrap().world.vertices.len(), plain + 6);
    assert_eq!(
        input.selection_display,
        walkedit_engine::view::SelectionDisplay::Transparent
    );
    app.step(&[Event::Command("view.portals".into())]);
    let with_portals = app.frame_input().overlays.unwrap().world.vertices.len();
    assert!(with_portals > plain + 6, "the eye cell's outline is drawn");
}

#[test]
fn unknown_object_indices_never_panic() {
    let mut app = app_in_room();
    // An entity that is no object, and a handle whose entity is gone.
    let bare = app.world_mut().spawn(());
    let dead = app.world_mut().spawn(());
    app.world_mut().despawn(dead).expect("alive");
    *app.world_mut().resource_mut::<Selection>() = Selection {
        objects: vec![bare, dead],
        focal: Some(dead),
        point: Some(Vec3::ONE),
        grasps: vec![Vec3::ONE],
    };
    app.step(&[Event::Command("option.select_by=boxes".into())]);
    assert!(app.selection().objects.is_empty());
    assert!(app.frame_input().selected.is_empty());
    assert_eq!(app.frame_input().focal, None);
    // Alt-toggling and clicks with nothing under the pointer, non-finite input.
    app.step(&[
        Event::Pointer([f32::NAN, 3.0]),
        Event::PointerWorld(Vec3::splat(f32::INFINITY)),
        Event::Down(Button::Left, ALT),
        Event::Walk {
            forward: f32::NAN,
            strafe: 1.0,
            turn_deg: f32::INFINITY,
            pitch_deg: 1e30,
        },
    ]);
    assert!(app.pose().eye.is_finite());
    assert!(app.frame_input().selected.is_empty());
}
