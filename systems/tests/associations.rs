//! The wall associations and anti-gravity under `on-horizontal` drags in a 6 m × 6 m room
//! (thesis §3.2.3, §3.2.4, §3.2.6; figs. 11, 14, 15): `on-wall` alone and stacked with
//! `pseudo-gravity`, the chain order, `stop-at-wall`, `in-corner`, and a ceiling light.
//!
//! The room's walls are 0.2 m thick on the lines x = 0, x = 6, y = 0, y = 6, so their inner
//! faces are the planes x = 0.1, x = 5.9, y = 0.1 and y = 5.9; the ceiling's underside is at
//! 3 − 0.2 = 2.8 m. Statement order names them: `ground.wall0` south, `wall1` east, `wall2`
//! north, `wall3` west.

use std::path::Path;

use glam::{Affine3A, Vec3};
use walkedit_ecs::{Entity, World};
use walkedit_engine::database::{load_text, Loaded, ObjectTable};
use walkedit_engine::geom::Aabb;
use walkedit_systems::association::{
    Behavior, DragMode, Manipulation, PointerDrag, Probe, Registry, TargetKind,
};
use walkedit_systems::frame::world_of;
use walkedit_systems::objects::Objects;

const ROOM: &str = "\
storey ground 0 3
slab 0 0 6 6
wall 0 0 6 0
wall 6 0 6 6
wall 6 6 0 6
wall 0 6 0 0
box bookcase 0.8 0.3 1.8
box cabinet 0.6 0.5 0.9
box lowcabinet 1.0 0.5 1.0
box crate 0.4 0.4 0.4
box desk 1.2 0.6 0.75
box light 0.3 0.3 0.1
";

/// The inner faces of the north and east walls.
const NORTH: f32 = 5.9;
const EAST: f32 = 5.9;
/// The ceiling's underside.
const CEILING: f32 = 2.8;
const EPS: f32 = 1e-4;

fn scene(extra: &str) -> Loaded {
    load_text(Path::new("room.walk"), &format!("{ROOM}{extra}")).expect("scene loads")
}

fn object(db: &Objects<'_>, name: &str) -> usize {
    (0..db.len())
        .find(|&r| db.entity(r).is_some_and(|e| db.name(e) == name))
        .unwrap_or_else(|| panic!("no instance {name}"))
}

fn pointer_at(eye: Vec3, grab: Vec3, target: Vec3) -> PointerDrag {
    PointerDrag::aimed(eye, grab, target)
}

/// The chain of a wall object.
const ON_WALL: [&str; 2] = ["on-wall", "pseudo-gravity"];

/// A translate drag of one object under `on-horizontal` and `chain`.
struct Drag<'a> {
    objects: Objects<'a>,
    registry: Registry,
    manipulation: Manipulation,
    object: usize,
    eye: Vec3,
    grab: Vec3,
}

impl<'a> Drag<'a> {
    fn begin(world: &'a World, name: &str, grab: Vec3, eye: Vec3, chain: &[&str]) -> Self {
        let object = object(&Objects::of_world(world), name);
        let behavior = Behavior {
            relocation: "on-horizontal".into(),
            associations: chain.iter().map(|s| (*s).to_owned()).collect(),
        };
        let registry = Registry::with_builtins();
        behavior.check(&registry).expect("registered procedures");
        let objects = Objects::of_world(world);
        let focal = objects.entity(object).expect("an entity");
        let manipulation =
            Manipulation::alone(&objects, focal, grab, behavior, DragMode::Translate)
                .expect("a manipulation");
        Self {
            objects,
            registry,
            manipulation,
            object,
            eye,
            grab,
        }
    }

    /// Moves the pointer so its ray passes through `target`; the object's pose after the frame.
    fn to(&mut self, target: Vec3) -> Affine3A {
        self.manipulation.step(
            &self.objects,
            &self.registry,
            &pointer_at(self.eye, self.grab, target),
        );
        self.manipulation.poses().next().expect("one object").1
    }

    /// The world bounds of the object at `pose`.
    fn bounds(&self, pose: Affine3A) -> Aabb {
        let class = self.objects.class_of(self.object).expect("an object");
        self.objects.db().classes[class].bounds.transformed(&pose)
    }

    /// The selection point of the latest frame.
    fn point(&self) -> Vec3 {
        self.manipulation.motion().transform_point3(self.grab)
    }

    /// The names the latest frame's links rest on.
    fn links(&self) -> Vec<String> {
        names(&self.objects, &self.manipulation.links().rests_on)
    }
}

fn names(objects: &Objects<'_>, targets: &[Entity]) -> Vec<String> {
    targets
        .iter()
        .map(|t| objects.name(*t).to_owned())
        .collect()
}

fn close(a: f32, b: f32) -> bool {
    (a - b).abs() < EPS
}

/// The unit world direction of a local axis at `pose`.
fn axis(pose: Affine3A, local: Vec3) -> Vec3 {
    pose.transform_vector3(local).normalize()
}

#[test]
fn the_wall_associations_are_registered() {
    let names = Registry::with_builtins().association_names();
    for name in ["on-wall", "stop-at-wall", "in-corner"] {
        assert!(names.contains(&name), "{name} in {names:?}");
    }
}

#[test]
fn fig14_bookcase_stays_on_the_wall_and_the_floor() {
    // Flush against the north wall, its back (local −Y) turned to +Y; grabbed on its front.
    let world = world_of(scene(
        "instance bookcase1 bookcase rotate z 180 translate 3 5.75 0\n",
    ));
    let db = Objects::of_world(&world);
    let grab = Vec3::new(3.0, 5.6, 1.0);
    let eye = Vec3::new(3.0, 1.0, 1.6);
    let mut drag = Drag::begin(&world, "bookcase1", grab, eye, &ON_WALL);
    // Along the wall and half a metre away from it: it slides along, still flush.
    for target in [
        Vec3::new(2.5, 5.6, 1.0),
        Vec3::new(2.0, 5.1, 1.0),
        Vec3::new(1.5, 4.8, 1.0),
    ] {
        let pose = drag.to(target);
        let b = drag.bounds(pose);
        assert!(
            close(b.max.y, NORTH),
            "back at the wall for {target}: {b:?}"
        );
        assert!(close(b.min.z, 0.0), "on the floor for {target}: {b:?}");
        assert!(
            close(b.center().x, target.x),
            "follows along the wall: {b:?}"
        );
        assert!((axis(pose, Vec3::NEG_Y) - Vec3::Y).length() < EPS);
        assert_eq!(drag.links(), ["ground.wall2", "ground.slab0"]);
    }
    // Out of reach of every wall (S more than 2 m from each): it stays where it is dragged.
    let pose = drag.to(Vec3::new(3.0, 3.0, 1.0));
    let b = drag.bounds(pose);
    assert!(close(b.max.y, 3.3), "left in the room: {b:?}");
    assert_eq!(drag.links(), ["ground.slab0"]);
    // Back to the grab: the grab pose.
    let pose = drag.to(grab);
    assert!(pose.abs_diff_eq(db.placement_of(drag.object).expect("placed"), EPS));
}

#[test]
fn fig11_a_turned_bookcase_turns_its_back_flush_to_the_wall() {
    // 10° off square, 0.3 m out from the wall.
    let world = world_of(scene(
        "instance bookcase1 bookcase rotate z 190 translate 3 5.4 0\n",
    ));
    let db = Objects::of_world(&world);
    let placement = db.placement_of(object(&db, "bookcase1")).expect("placed");
    let grab = placement.transform_point3(Vec3::new(0.0, 0.15, 1.0));
    let eye = Vec3::new(3.0, 1.0, 1.6);
    let mut drag = Drag::begin(&world, "bookcase1", grab, eye, &ON_WALL);
    let target = grab + Vec3::new(0.3, 0.1, 0.0);
    let pose = drag.to(target);
    assert!(
        (axis(pose, Vec3::NEG_Y) - Vec3::Y).length() < EPS,
        "back turned to the wall: {}",
        axis(pose, Vec3::NEG_Y)
    );
    assert!(axis(pose, Vec3::Z).abs_diff_eq(Vec3::Z, EPS), "upright");
    let b = drag.bounds(pose);
    assert!(close(b.max.y, NORTH), "flush: {b:?}");
    assert!(
        close(b.size().x, 0.8) && close(b.size().y, 0.3),
        "square: {b:?}"
    );
    assert!(close(b.min.z, 0.0));
    assert_eq!(drag.links(), ["ground.wall2", "ground.slab0"]);
}

#[test]
fn on_wall_with_no_wall_in_reach_leaves_the_object_where_it_is() {
    let world = world_of(scene(
        "instance bookcase1 bookcase rotate z 190 translate 3 3 0\n",
    ));
    let db = Objects::of_world(&world);
    let placement = db.placement_of(object(&db, "bookcase1")).expect("placed");
    let grab = placement.transform_point3(Vec3::new(0.0, 0.15, 1.0));
    let mut drag = Drag::begin(
        &world,
        "bookcase1",
        grab,
        Vec3::new(3.0, 1.0, 1.6),
        &["on-wall"],
    );
    let offset = Vec3::new(0.2, 0.1, 0.0);
    let pose = drag.to(grab + offset);
    let expected = Affine3A::from_translation(offset) * placement;
    assert!(pose.abs_diff_eq(expected, EPS), "{pose:?} vs {expected:?}");
    assert!(drag.links().is_empty(), "{:?}", drag.links());
}

#[test]
fn fig15_the_chain_order_decides_where_the_crate_ends() {
    // A crate held at 1.5 m, back (−Y) to the north wall; below the height of its selection
    // point, a low cabinet (1 m tall, y 5.2..5.7) stands in front of the wall.
    let extra = "\
instance crate1 crate rotate z 180 translate 3 4.5 1.5
instance lowcab1 lowcabinet rotate z 180 translate 3 5.45 0
";
    let world = world_of(scene(extra));
    let grab = Vec3::new(3.0, 4.3, 1.7);
    let eye = Vec3::new(3.0, 1.0, 1.6);
    let target = Vec3::new(3.0, 4.6, 1.7);
    let run = |chain: &[&str]| {
        let mut drag = Drag::begin(&world, "crate1", grab, eye, chain);
        let pose = drag.to(target);
        (drag.bounds(pose), drag.links())
    };
    // On-wall first: at the held height the wall is the closest vertical surface; flush
    // against it the crate is over the cabinet, and falls onto its top.
    let (b, links) = run(&ON_WALL);
    assert!(close(b.max.y, NORTH) && close(b.min.z, 1.0), "{b:?}");
    assert_eq!(links, ["ground.wall2", "lowcab1"]);
    // Gravity first: it falls to the floor, where the cabinet's front is the closest wall.
    let (b, links) = run(&["pseudo-gravity", "on-wall"]);
    assert!(close(b.max.y, 5.2) && close(b.min.z, 0.0), "{b:?}");
    assert_eq!(links, ["ground.slab0", "lowcab1"]);
    // Gravity alone: on the floor where it was dragged.
    let (b, links) = run(&["pseudo-gravity"]);
    assert!(close(b.max.y, 5.0) && close(b.min.z, 0.0), "{b:?}");
    assert_eq!(links, ["ground.slab0"]);
}

#[test]
fn stop_at_wall_furniture_pushed_past_a_wall_stops_against_it() {
    let world = world_of(scene("instance desk1 desk translate 3 4 0\n"));
    let db = Objects::of_world(&world);
    let grab = Vec3::new(3.0, 4.0, 0.75);
    let eye = Vec3::new(3.0, 1.0, 1.6);
    let chain = ["stop-at-wall", "pseudo-gravity"];
    let mut drag = Drag::begin(&world, "desk1", grab, eye, &chain);
    // Straight at the north wall, through it, and wholly past it (y 7.7..8.3).
    for y in [4.5, 5.0, 5.5, 5.6, 5.8, 6.0, 6.5, 7.0, 8.0] {
        let pose = drag.to(Vec3::new(3.0, y, 0.75));
        let b = drag.bounds(pose);
        assert!(b.max.y <= NORTH + EPS, "crossed the wall at y = {y}: {b:?}");
        let free = (y + 0.3).min(NORTH);
        assert!(close(b.max.y, free), "y = {y}: {b:?}");
        assert!(close(b.center().x, 3.0) && close(b.min.z, 0.0), "{b:?}");
        assert_eq!(drag.links(), ["ground.slab0"]);
    }
    // At a slant: it slides along the wall.
    let pose = drag.to(Vec3::new(4.0, 7.0, 0.75));
    let b = drag.bounds(pose);
    assert!(close(b.max.y, NORTH) && close(b.center().x, 4.0), "{b:?}");
    // Anywhere the pointer goes, towards corners too, the desk stays inside the room.
    for x in [-1.0, 0.5, 1.5, 2.5, 3.5, 4.5, 5.5, 7.0] {
        for y in [4.5, 5.5, 6.5, 8.0, 12.0] {
            let pose = drag.to(Vec3::new(x, y, 0.75));
            let b = drag.bounds(pose);
            assert!(
                b.min.x >= 0.1 - EPS && b.max.x <= EAST + EPS && b.max.y <= NORTH + EPS,
                "out of the room for ({x}, {y}): {b:?}"
            );
            assert!(close(b.min.z, 0.0), "{b:?}");
        }
    }
    // Back to the grab: exactly the grab pose.
    assert_eq!(drag.to(grab), db.placement_of(drag.object).expect("placed"));
    // Without stop-at-wall the same drag goes through.
    let mut free = Drag::begin(&world, "desk1", grab, eye, &chain[1..]);
    let pose = free.to(Vec3::new(3.0, 7.0, 0.75));
    assert!(free.bounds(pose).max.y > 7.0);
}

#[test]
fn stop_at_wall_keeps_the_selection_point_in_view() {
    // A free-standing wall (x 2..4 on y = 3) between the eye and a crate beside its end; the
    // crate is dragged west, behind it, along a path that crosses no wall.
    let world = world_of(scene(
        "wall 2 3 4 3\ninstance crate1 crate translate 4.8 4 0\n",
    ));
    let db = Objects::of_world(&world);
    let objects = Objects::of_world(&world);
    let entities = objects.entities();
    let crate1 = object(&db, "crate1");
    let grab = Vec3::new(4.8, 4.0, 0.4);
    let eye = Vec3::new(3.0, 1.0, 1.6);
    let chain = ["stop-at-wall", "pseudo-gravity"];
    let target = Vec3::new(4.0, 4.0, 0.4);
    let mut drag = Drag::begin(&world, "crate1", grab, eye, &chain);
    drag.to(target);
    let s = drag.point();
    // The sight line past the stub's end (x ≥ 4 at y 2.9) needs s.x > 3 + 3/1.9 ≈ 4.58.
    assert!(
        s.x > 4.55 && s.x < 4.8,
        "stopped at the edge of the view: {s}"
    );
    assert!(close(s.y, 4.0) && close(s.z, 0.4), "{s}");
    let crate1 = entities.of(crate1).expect("an entity");
    let probe = Probe::new(&objects, eye, std::slice::from_ref(&crate1));
    let seen = probe.first_hit(eye, s - eye, (s - eye).length() - 1e-3);
    assert!(
        seen.is_none_or(|h| h.kind != TargetKind::Structure),
        "{seen:?}"
    );
    // Without stop-at-wall it goes behind the stub.
    let mut free = Drag::begin(&world, "crate1", grab, eye, &chain[1..]);
    free.to(target);
    assert!(close(free.point().x, 4.0));
}

#[test]
fn in_corner_a_cabinet_pushed_into_a_corner_touches_both_walls() {
    // 15° off square near the north-east corner, back (−Y) roughly north.
    let world = world_of(scene(
        "instance cabinet1 cabinet rotate z 195 translate 5.2 5.2 0\n",
    ));
    let db = Objects::of_world(&world);
    let placement = db.placement_of(object(&db, "cabinet1")).expect("placed");
    let grab = placement.transform_point3(Vec3::new(0.0, 0.25, 0.5));
    let eye = Vec3::new(3.0, 1.0, 1.6);
    let mut drag = Drag::begin(
        &world,
        "cabinet1",
        grab,
        eye,
        &["in-corner", "pseudo-gravity"],
    );
    let pose = drag.to(grab + Vec3::new(0.1, 0.15, 0.0));
    let b = drag.bounds(pose);
    assert!(
        close(b.max.x, EAST) && close(b.max.y, NORTH),
        "in the corner: {b:?}"
    );
    assert!(
        close(b.size().x, 0.6) && close(b.size().y, 0.5),
        "square: {b:?}"
    );
    assert!(close(b.min.z, 0.0));
    let mut links = drag.links();
    links.sort();
    assert_eq!(links, ["ground.slab0", "ground.wall1", "ground.wall2"]);
    // On-wall alone finds only the closest wall.
    let mut one = Drag::begin(&world, "cabinet1", grab, eye, &ON_WALL);
    let pose = one.to(grab + Vec3::new(0.1, 0.15, 0.0));
    let b = one.bounds(pose);
    assert!(!(close(b.max.x, EAST) && close(b.max.y, NORTH)), "{b:?}");
}

#[test]
fn in_corner_with_one_wall_in_reach_is_on_wall() {
    let world = world_of(scene(
        "instance bookcase1 bookcase rotate z 190 translate 3 5.4 0\n",
    ));
    let db = Objects::of_world(&world);
    let placement = db.placement_of(object(&db, "bookcase1")).expect("placed");
    let grab = placement.transform_point3(Vec3::new(0.0, 0.15, 1.0));
    let eye = Vec3::new(3.0, 1.0, 1.6);
    let target = grab + Vec3::new(0.3, 0.1, 0.0);
    let mut corner = Drag::begin(&world, "bookcase1", grab, eye, &["in-corner"]);
    let mut wall = Drag::begin(&world, "bookcase1", grab, eye, &["on-wall"]);
    let (a, b) = (corner.to(target), wall.to(target));
    assert!(a.abs_diff_eq(b, 1e-6), "{a:?} vs {b:?}");
    assert_eq!(corner.links(), ["ground.wall2"]);
    assert_eq!(corner.links(), wall.links());
}

#[test]
fn anti_gravity_keeps_a_ceiling_light_on_the_ceiling() {
    let extra = "\
instance light1 light translate 3 3 2.7
instance light2 light translate 4 2 2.4
";
    let world = world_of(scene(extra));
    let eye = Vec3::new(3.0, 1.0, 1.6);
    // On the ceiling, dragged across it.
    let grab = Vec3::new(3.0, 3.0, 2.7);
    let mut drag = Drag::begin(&world, "light1", grab, eye, &["anti-gravity"]);
    for target in [Vec3::new(3.5, 3.5, 2.7), Vec3::new(2.0, 4.0, 2.7)] {
        let pose = drag.to(target);
        let b = drag.bounds(pose);
        assert!(close(b.max.z, CEILING), "on the ceiling at {target}: {b:?}");
        assert!(close(b.center().x, target.x) && close(b.center().y, target.y));
        assert_eq!(drag.links(), ["ground.ceiling"]);
    }
    // Hanging below the ceiling: dragged, it rises to it.
    let grab = Vec3::new(4.0, 2.0, 2.4);
    let mut drag = Drag::begin(&world, "light2", grab, eye, &["anti-gravity"]);
    let pose = drag.to(Vec3::new(4.5, 2.5, 2.4));
    assert!(close(drag.bounds(pose).max.z, CEILING));
    assert_eq!(drag.links(), ["ground.ceiling"]);
}
