//! No interpenetration after 10,000 random collision-checked drags on `blockworld` (issue 10).
//!
//! The app runs headless on the preset with `option.collision=on`, so every drag runs the
//! chain the editor runs (the class's relocation and associations, then `solid`) and moves the
//! whole group the gathering finds. Each drag, from a seeded generator: shift-press over the
//! top of a random object seen from above (left button to translate, now and then the middle
//! button to turn), a pointer path of a few frames to random floor points, release. After every
//! drag every pair of objects whose boxes overlap, and every object with every structure piece
//! its box meets, must not interpenetrate: GJK reports them apart, or their penetration depth
//! (the smallest overlap over their separating axes) is at most `blockworld::TOLERANCE`.
//!
//! The same drags with `option.collision=off` do interpenetrate (checked on a shorter run), so
//! the test fails if `solid` leaves the chain.

use walkedit_engine::generate::rng::Rng;
use walkedit_engine::geom::Aabb;
use walkedit_tests::blockworld::{
    all_bounds, app, drags_never_interpenetrate, interpenetrating, moved, random_drag,
};

/// Drags of the main run.
const DRAGS: usize = 10_000;
/// Drags of the run without collision checking.
const UNCHECKED_DRAGS: usize = 300;

#[test]
fn ten_thousand_collision_checked_drags_never_interpenetrate() {
    let mut app = app("option.collision=on");
    let before: Vec<Aabb> = all_bounds(&app);
    drags_never_interpenetrate(&mut app, &mut Rng::new(0x5eed_b10c), DRAGS);
    // The drags did move things: most objects are somewhere else now.
    let n = before.len();
    assert!(moved(&before, &app) * 2 > n, "too few objects moved");
}

#[test]
fn without_collision_checking_the_same_drags_interpenetrate() {
    let mut app = app("option.collision=off");
    let mut rng = Rng::new(0x5eed_b10c);
    let mut bad = 0;
    for _ in 0..UNCHECKED_DRAGS {
        random_drag(&mut app, &mut rng);
        bad += usize::from(!interpenetrating(&app, None).is_empty());
    }
    assert!(bad > 0, "no drag ever interpenetrated without solid");
}
