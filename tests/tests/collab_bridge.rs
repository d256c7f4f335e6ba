//! The world side of collaboration (issue 20), without a server: a peer's changes put into the
//! `SharedSync` inbox as the client does, and the gestures `shared_publish` writes for it.

use glam::{Affine3A, Vec3};
use walkedit::app::App;
use walkedit::input::{Button, CameraMode, CameraPose, Event, Mods};
use walkedit_systems::frame::{
    find_all_links, shared_objects, SharedChange, SharedObject, SharedSync,
};
use walkedit_tests::scenario::scene;

/// The app on `grouping-desk` joined as the collaboration joins: every reference found, the
/// records as the document's, one frame run.
fn joined() -> App {
    let camera = CameraPose {
        eye: Vec3::new(3.0, 0.5, 2.0),
        yaw_deg: 90.0,
        pitch_deg: -35.0,
        fov_y_deg: 60.0,
        mode: CameraMode::Fly,
    };
    let mut app = App::new(scene("grouping-desk.walk"), (960, 540), camera);
    find_all_links(app.world_mut());
    let records = shared_objects(app.world())
        .into_iter()
        .map(|(_, name, record)| SharedChange::set(&name, record))
        .collect();
    app.world_mut().insert_resource(SharedSync {
        inbox: records,
        ..SharedSync::default()
    });
    app.step(&[]);
    app
}

fn shift() -> Mods {
    Mods {
        shift: true,
        ..Mods::default()
    }
}

/// Where `name` stands.
fn at(app: &App, name: &str) -> Vec3 {
    let objects = app.objects();
    let e = objects.named(name).expect("the object");
    Vec3::from(objects.placement(e).expect("placed").translation)
}

/// The document's record of `name`, moved by `offset` in its frame: a peer's change.
fn moved(app: &App, name: &str, offset: Vec3) -> SharedChange {
    let sync = app.world().resource::<SharedSync>();
    let mut record: SharedObject = sync.baseline[name].clone();
    record.pose = (Affine3A::from_translation(offset) * record.affine()).to_cols_array();
    SharedChange::set(name, record)
}

/// Queues a peer's changes for the next frame.
fn receive(app: &mut App, changes: Vec<SharedChange>) {
    app.world_mut()
        .resource_mut::<SharedSync>()
        .inbox
        .extend(changes);
}

/// The names in each gesture the client would send, taken.
fn sent(app: &mut App) -> Vec<Vec<String>> {
    std::mem::take(&mut app.world_mut().resource_mut::<SharedSync>().outbox)
        .into_iter()
        .map(|g| g.into_iter().map(|c| c.name).collect())
        .collect()
}

/// Selects what is under the world point `p`.
fn click(app: &mut App, p: Vec3) {
    app.step(&[
        Event::PointerWorld(p),
        Event::Down(Button::Left, shift()),
        Event::Up(Button::Left, Mods::default()),
    ]);
}

#[test]
fn a_peers_change_to_a_dragged_object_waits_for_the_release_and_the_local_gesture_wins() {
    let mut app = joined();
    let grab = Vec3::new(3.7, 3.0, 0.75);
    click(&mut app, grab);
    app.step(&[
        Event::PointerWorld(grab),
        Event::Down(Button::Left, shift()),
    ]);
    for k in 1..=6 {
        app.step(&[Event::PointerWorld(
            grab + Vec3::new(0.0, 0.05 * k as f32, 0.0),
        )]);
    }
    let dragged = at(&app, "desk1");
    assert!(dragged.y > 3.05, "the drag moves the desk: {dragged}");
    // A peer moves the desk 2 m along x, and bin2, mid-drag.
    let desk = moved(&app, "desk1", Vec3::new(2.0, 0.0, 0.0));
    let bin = moved(&app, "bin2", Vec3::new(-1.0, 0.0, 0.0));
    receive(&mut app, vec![desk, bin]);
    app.step(&[Event::PointerWorld(grab + Vec3::new(0.0, 0.35, 0.0))]);
    assert!(
        at(&app, "desk1").x < 3.5,
        "the dragged desk does not jump: {}",
        at(&app, "desk1")
    );
    assert_eq!(
        at(&app, "bin2"),
        Vec3::new(5.0, 5.0, 0.0),
        "bin2 is not dragged: in at once"
    );
    assert_eq!(app.world().resource::<SharedSync>().deferred.len(), 1);
    assert!(sent(&mut app).is_empty(), "nothing is sent mid-drag");
    app.step(&[Event::Up(Button::Left, Mods::default())]);
    app.step(&[]);
    let released = at(&app, "desk1");
    assert!(
        released.x < 3.5 && released.y > 3.2,
        "the local drag wins: {released}"
    );
    assert!(app.world().resource::<SharedSync>().deferred.is_empty());
    let gestures = sent(&mut app);
    assert_eq!(
        gestures.len(),
        1,
        "one transaction for the drag: {gestures:?}"
    );
    assert!(gestures[0].contains(&"desk1".to_owned()));
    assert!(
        !gestures[0].contains(&"bin2".to_owned()),
        "only what the drag changed"
    );
}

#[test]
fn a_peer_moving_the_table_carries_the_cup_and_takes_it_out_of_the_users_undo() {
    let mut app = joined();
    click(&mut app, Vec3::new(2.4, 2.8, 0.85));
    app.step(&[Event::Command("selection.offset=0.1,0,0".into())]);
    app.step(&[]);
    assert_eq!(
        sent(&mut app),
        vec![vec!["cup1".to_owned()]],
        "the gesture writes cup1 alone"
    );
    assert!((at(&app, "cup1") - Vec3::new(2.5, 2.8, 0.75)).length() < 1e-5);
    // A peer moves the desk: the desk's record alone changes; the cups ride along.
    let desk = moved(&app, "desk1", Vec3::new(0.0, 1.0, 0.0));
    receive(&mut app, vec![desk]);
    app.step(&[]);
    assert_eq!(at(&app, "desk1"), Vec3::new(3.0, 4.0, 0.0));
    assert!(
        (at(&app, "cup1") - Vec3::new(2.5, 3.8, 0.75)).length() < 1e-5,
        "{}",
        at(&app, "cup1")
    );
    assert!(
        (at(&app, "cup2") - Vec3::new(2.6, 3.8, 0.75)).length() < 1e-5,
        "{}",
        at(&app, "cup2")
    );
    assert!(
        sent(&mut app).is_empty(),
        "a peer's change is not sent back"
    );
    // Undo has nothing of the user's left to undo on cup1: the peer moved it since.
    app.step(&[Event::Command("undo".into())]);
    app.step(&[]);
    assert!(
        (at(&app, "cup1") - Vec3::new(2.5, 3.8, 0.75)).length() < 1e-5,
        "{}",
        at(&app, "cup1")
    );
    assert!(app.edit_log().done.is_empty());
}

#[test]
fn a_peers_copy_and_rename_are_made_here() {
    let mut app = joined();
    let mut record = app.world().resource::<SharedSync>().baseline["bin1"].clone();
    record.pose = Affine3A::from_translation(Vec3::new(2.0, 5.0, 0.0)).to_cols_array();
    let copy = SharedChange {
        name: "bin1_copy".into(),
        record: Some(record),
        renamed_from: None,
        copy_of: Some("bin1".into()),
    };
    let mut renamed = app.world().resource::<SharedSync>().baseline["bin3"].clone();
    renamed.on.clear();
    let rename = SharedChange {
        name: "bin-by-the-door".into(),
        record: Some(renamed),
        renamed_from: Some("bin3".into()),
        copy_of: None,
    };
    let gone = SharedChange {
        name: "bin3".into(),
        record: None,
        renamed_from: None,
        copy_of: None,
    };
    receive(&mut app, vec![copy, gone, rename]);
    app.step(&[]);
    assert_eq!(at(&app, "bin1_copy"), Vec3::new(2.0, 5.0, 0.0));
    assert_eq!(at(&app, "bin-by-the-door"), Vec3::new(5.0, 1.0, 0.0));
    assert!(app.objects().named("bin3").is_none());
    // A record of a class this scene lacks is left out with a warning, never a crash.
    let mut alien = app.world().resource::<SharedSync>().baseline["bin1"].clone();
    alien.class = "sofa".into();
    receive(&mut app, vec![SharedChange::set("sofa1", alien)]);
    app.step(&[]);
    assert!(app.objects().named("sofa1").is_none());
    let warnings = &app.world().resource::<SharedSync>().warnings;
    assert!(warnings.iter().any(|w| w.contains("sofa1")), "{warnings:?}");
}

#[test]
fn the_other_users_are_drawn_at_their_eyes_with_their_selections_in_their_colour() {
    use walkedit_systems::frame::{PeerView, Peers};
    let mut app = joined();
    app.step(&[]);
    let before = app.packet().overlays.clone();
    let peer = PeerView {
        user: "bob".into(),
        colour: [255, 0, 0],
        eye: Vec3::new(6.0, 3.0, 1.7),
        yaw_deg: 90.0,
        selection: vec!["desk1".into()],
    };
    app.world_mut().insert_resource(Peers(vec![peer]));
    app.step(&[]);
    let after = &app.packet().overlays;
    // The figure (a turned box, the line it looks along) in the world layer, its head and
    // the desk's box see-through.
    assert_eq!(after.world.line_count(), before.world.line_count() + 12 + 1);
    assert_eq!(
        after.see_through.line_count(),
        before.see_through.line_count() + 12 + 12
    );
    let red = after
        .see_through
        .vertices
        .iter()
        .filter(|v| v.color == [1.0, 0.0, 0.0, 1.0])
        .count();
    assert_eq!(
        red,
        2 * (12 + 12),
        "the head and the desk's box in bob's colour"
    );
}
