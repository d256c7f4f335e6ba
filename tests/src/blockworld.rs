//! Random drags on the `blockworld` preset and the interpenetration check after them, shared
//! by the collision and simulation tests (issue 10).
//!
//! The app runs headless on the preset with one option set; a drag, from a seeded generator,
//! shift-presses over the top of a random object seen from above (left button to translate,
//! now and then the middle button to turn), moves the pointer through a few random floor
//! points and releases. [`interpenetrating`] lists the pairs of objects whose boxes overlap, and
//! the objects and structure pieces their boxes meet, that interpenetrate: GJK reports them
//! touching and their penetration depth (the smallest overlap over their separating axes) is
//! more than [`TOLERANCE`].

use glam::{Affine3A, Vec3};
use walkedit::app::App;
use walkedit::input::{Button, CameraMode, CameraPose, Event, Mods};
use walkedit_engine::database::{load_generated, WorldDb};
use walkedit_engine::generate::rng::Rng;
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::geom::Aabb;
use walkedit_engine::physics::gjk::{object_distance, PairCache};
use walkedit_engine::physics::sweep::{depth, PlacedPiece};
use walkedit_engine::progress::Silent;

/// The deepest interpenetration accepted (metres).
pub const TOLERANCE: f32 = 1e-5;

/// The app on `blockworld` (seed 1) seen from above, with `option` (`option.<name>=<value>`) set.
#[must_use]
pub fn app(option: &str) -> App {
    let (db, _) =
        load_generated(&generate(Preset::Blockworld, 1), &mut Silent).expect("blockworld loads");
    let camera = CameraPose {
        eye: Vec3::new(5.0, 5.0, 14.0),
        yaw_deg: 90.0,
        pitch_deg: -89.5,
        fov_y_deg: 60.0,
        mode: CameraMode::Fly,
    };
    let mut app = App::builder(db, (960, 540), camera)
        .bundled_plugins()
        .build()
        .expect("the app builds");
    app.step(&[Event::Command(option.to_owned())]);
    app
}

/// Shift held.
fn shift() -> Mods {
    Mods {
        shift: true,
        ..Mods::default()
    }
}

/// One random drag (see the module docs).
pub fn random_drag(app: &mut App, rng: &mut Rng) {
    let db = app.db();
    let object = rng.index(db.instances.len());
    let b = db.instances[object].bounds;
    let grab = Vec3::new(b.center().x, b.center().y, b.max.z);
    let button = if rng.unit() < 0.2 {
        Button::Middle
    } else {
        Button::Left
    };
    app.step(&[Event::PointerWorld(grab), Event::Down(button, shift())]);
    let frames = 1 + rng.index(4);
    let mut at = grab;
    for _ in 0..frames {
        at.x = (at.x + (rng.unit() - 0.5) * 3.0).clamp(0.3, 9.7);
        at.y = (at.y + (rng.unit() - 0.5) * 3.0).clamp(0.3, 9.7);
        app.step(&[Event::PointerWorld(at)]);
    }
    app.step(&[Event::Up(button, Mods::default())]);
}

/// The placed pieces of every object.
fn placed(db: &WorldDb) -> Vec<Vec<PlacedPiece>> {
    db.instances
        .iter()
        .map(|o| {
            db.classes[o.class]
                .physics
                .pieces
                .iter()
                .map(|p| PlacedPiece::new(p, &o.placement))
                .collect()
        })
        .collect()
}

/// The pairs with an object of `changed` (all when `None`) that interpenetrate deeper than
/// [`TOLERANCE`], named, with their depth.
#[must_use]
pub fn interpenetrating(db: &WorldDb, changed: Option<&[bool]>) -> Vec<(String, String, f32)> {
    let pieces = placed(db);
    let changed = |i: usize| changed.is_none_or(|c| c[i]);
    let mut found = Vec::new();
    let deepest = |a: &[PlacedPiece], b: &[PlacedPiece]| {
        a.iter()
            .flat_map(|pa| b.iter().map(move |pb| depth(pa, pb)))
            .fold(f32::NEG_INFINITY, f32::max)
    };
    for i in 0..db.instances.len() {
        let (a, pa) = (&db.instances[i], &pieces[i]);
        for (j, (b, pb)) in db.instances.iter().zip(&pieces).enumerate().skip(i + 1) {
            if !(changed(i) || changed(j)) || !a.bounds.overlaps(&b.bounds, 0.0) {
                continue;
            }
            let mut cache = PairCache::default();
            let apart = object_distance(
                &db.classes[a.class].physics.pieces,
                &a.placement,
                &db.classes[b.class].physics.pieces,
                &b.placement,
                &mut cache,
            )
            .is_some_and(|c| !c.closest.intersecting);
            if apart {
                continue;
            }
            let d = deepest(pa, pb);
            if d > TOLERANCE {
                found.push((a.name.clone(), b.name.clone(), d));
            }
        }
        if !changed(i) {
            continue;
        }
        for s in db.convex_structure.meeting(&a.bounds, 0.0) {
            let solid = &db.convex_structure.solids[s];
            let sp = PlacedPiece::new(&solid.piece, &Affine3A::IDENTITY);
            let d = deepest(pa, std::slice::from_ref(&sp));
            if d > TOLERANCE {
                let owner = &db.structure.pieces[solid.owner].name;
                found.push((a.name.clone(), owner.clone(), d));
            }
        }
    }
    found
}

/// The placements of every object.
#[must_use]
pub fn poses(db: &WorldDb) -> Vec<Affine3A> {
    db.instances.iter().map(|o| o.placement).collect()
}

/// Which objects stand elsewhere than in `before`.
#[must_use]
pub fn changed(before: &[Affine3A], db: &WorldDb) -> Vec<bool> {
    before
        .iter()
        .zip(&db.instances)
        .map(|(b, o)| *b != o.placement)
        .collect()
}

/// How many objects moved from their start, in total over the run.
#[must_use]
pub fn moved(before: &[Aabb], db: &WorldDb) -> usize {
    before
        .iter()
        .zip(&db.instances)
        .filter(|(b, o)| (b.center() - o.bounds.center()).length() > 1e-3)
        .count()
}

/// Runs `drags` random drags on `app` from `rng`, asserting after each that nothing that moved
/// interpenetrates anything (pairs that did not move were checked after an earlier drag), and
/// at the end that more than half of the drags moved something and that nothing at all
/// interpenetrates.
pub fn drags_never_interpenetrate(app: &mut App, rng: &mut Rng, drags: usize) {
    let start = interpenetrating(app.db(), None);
    assert!(
        start.is_empty(),
        "blockworld starts interpenetrating: {start:?}"
    );
    let mut moving_drags = 0;
    for drag in 0..drags {
        let before = poses(app.db());
        random_drag(app, rng);
        let changed = changed(&before, app.db());
        moving_drags += usize::from(changed.contains(&true));
        let bad = interpenetrating(app.db(), Some(&changed));
        assert!(bad.is_empty(), "after drag {drag}: {bad:?}");
    }
    assert!(
        moving_drags * 2 > drags,
        "only {moving_drags} drags moved anything"
    );
    assert!(interpenetrating(app.db(), None).is_empty());
}
