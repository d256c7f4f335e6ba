//! No interpenetration after random simulated drags on `blockworld` (issue 10): with
//! `option.simulation=on` every drag holds the object in the pseudo-static loop (`settle` ends
//! the chain), pulled towards where the chain puts it; it falls, tips and slides among the
//! other blocks, and after every drag nothing interpenetrates (`blockworld::interpenetrating`,
//! as for the collision-checked drags), and most drags moved something.

use walkedit_tests::blockworld::{app, changed, interpenetrating, poses, random_drag, Rng};

/// Drags of the run.
const DRAGS: usize = 1_000;

#[test]
fn simulated_drags_never_interpenetrate() {
    let mut app = app("option.simulation=on");
    assert!(interpenetrating(app.db(), None).is_empty());
    let mut rng = Rng(0x005e_771e);
    let mut moving_drags = 0;
    for drag in 0..DRAGS {
        let before = poses(app.db());
        random_drag(&mut app, &mut rng);
        let changed = changed(&before, app.db());
        moving_drags += usize::from(changed.contains(&true));
        let bad = interpenetrating(app.db(), Some(&changed));
        assert!(bad.is_empty(), "after drag {drag}: {bad:?}");
    }
    assert!(
        moving_drags * 2 > DRAGS,
        "only {moving_drags} drags moved anything"
    );
    assert!(interpenetrating(app.db(), None).is_empty());
}
