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
use walkedit_engine::database::{load_generated, ObjectTable, WorldDb};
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
    let objects = app.objects();
    let object = rng.index(objects.len());
    let b = objects.bounds_of(object).expect("placed");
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

/// Every object as the harness reads it: name, class, placement, world bounds, by row.
fn table(app: &App) -> Vec<(String, usize, Affine3A, Aabb)> {
    let objects = app.objects();
    objects
        .iter()
        .filter_map(|o| {
            let name = objects.name(o).to_owned();
            Some((
                name,
                objects.class_index(o)?,
                objects.placement(o)?,
                objects.bounds(o)?,
            ))
        })
        .collect()
}

/// The placed pieces of every object of `table`.
fn placed(db: &WorldDb, table: &[(String, usize, Affine3A, Aabb)]) -> Vec<Vec<PlacedPiece>> {
    table
        .iter()
        .map(|(_, class, placement, _)| {
            db.classes[*class]
                .physics
                .pieces
                .iter()
                .map(|p| PlacedPiece::new(p, placement))
                .collect()
        })
        .collect()
}

/// The pairs with an object of `changed` (all when `None`) that interpenetrate deeper than
/// [`TOLERANCE`], named, with their depth.
#[must_use]
pub fn interpenetrating(app: &App, changed: Option<&[bool]>) -> Vec<(String, String, f32)> {
    let db = app.db();
    let objects = table(app);
    let pieces = placed(db, &objects);
    let changed = |i: usize| changed.is_none_or(|c| c[i]);
    let mut found = Vec::new();
    let deepest = |a: &[PlacedPiece], b: &[PlacedPiece]| {
        a.iter()
            .flat_map(|pa| b.iter().map(move |pb| depth(pa, pb)))
            .fold(f32::NEG_INFINITY, f32::max)
    };
    for i in 0..objects.len() {
        let (a, pa) = (&objects[i], &pieces[i]);
        for (j, (b, pb)) in objects.iter().zip(&pieces).enumerate().skip(i + 1) {
            if !(changed(i) || changed(j)) || !a.3.overlaps(&b.3, 0.0) {
                continue;
            }
            let mut cache = PairCache::default();
            let apart = object_distance(
                &db.classes[a.1].physics.pieces,
                &a.2,
                &db.classes[b.1].physics.pieces,
                &b.2,
                &mut cache,
            )
            .is_some_and(|c| !c.closest.intersecting);
            if apart {
                continue;
            }
            let d = deepest(pa, pb);
            if d > TOLERANCE {
                found.push((a.0.clone(), b.0.clone(), d));
            }
        }
        if !changed(i) {
            continue;
        }
        for s in db.convex_structure.meeting(&a.3, 0.0) {
            let solid = &db.convex_structure.solids[s];
            let sp = PlacedPiece::new(&solid.piece, &Affine3A::IDENTITY);
            let d = deepest(pa, std::slice::from_ref(&sp));
            if d > TOLERANCE {
                let owner = &db.structure.pieces[solid.owner].name;
                found.push((a.0.clone(), owner.clone(), d));
            }
        }
    }
    found
}

/// The placements of every object.
#[must_use]
pub fn poses(app: &App) -> Vec<Affine3A> {
    table(app).into_iter().map(|o| o.2).collect()
}

/// Which objects stand elsewhere than in `before`.
#[must_use]
pub fn changed(before: &[Affine3A], app: &App) -> Vec<bool> {
    before
        .iter()
        .zip(table(app))
        .map(|(b, o)| *b != o.2)
        .collect()
}

/// The world bounds of every object.
#[must_use]
pub fn all_bounds(app: &App) -> Vec<Aabb> {
    table(app).into_iter().map(|o| o.3).collect()
}

/// How many objects moved from their start, in total over the run.
#[must_use]
pub fn moved(before: &[Aabb], app: &App) -> usize {
    before
        .iter()
        .zip(table(app))
        .filter(|(b, o)| (b.center() - o.3.center()).length() > 1e-3)
        .count()
}

/// Runs `drags` random drags on `app` from `rng`, asserting after each that nothing that moved
/// interpenetrates anything (pairs that did not move were checked after an earlier drag), and
/// at the end that more than half of the drags moved something and that nothing at all
/// interpenetrates.
pub fn drags_never_interpenetrate(app: &mut App, rng: &mut Rng, drags: usize) {
    let start = interpenetrating(app, None);
    assert!(
        start.is_empty(),
        "blockworld starts interpenetrating: {start:?}"
    );
    let mut moving_drags = 0;
    for drag in 0..drags {
        let before = poses(app);
        random_drag(app, rng);
        let changed = changed(&before, app);
        moving_drags += usize::from(changed.contains(&true));
        let bad = interpenetrating(app, Some(&changed));
        assert!(bad.is_empty(), "after drag {drag}: {bad:?}");
    }
    assert!(
        moving_drags * 2 > drags,
        "only {moving_drags} drags moved anything"
    );
    assert!(interpenetrating(app, None).is_empty());
}
