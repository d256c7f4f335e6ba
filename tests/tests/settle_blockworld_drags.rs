//! No interpenetration after random simulated drags on `blockworld` (issue 10): with
//! `option.simulation=on` every drag holds the object in the pseudo-static loop (`settle` ends
//! the chain), pulled towards where the chain puts it; it falls, tips and slides among the
//! other blocks, and after every drag nothing interpenetrates (`blockworld::interpenetrating`,
//! as for the collision-checked drags), and most drags moved something.

use walkedit_engine::generate::rng::Rng;
use walkedit_tests::blockworld::{app, drags_never_interpenetrate};

/// Drags of the run.
const DRAGS: usize = 1_000;

#[test]
fn simulated_drags_never_interpenetrate() {
    let mut app = app("option.simulation=on");
    drags_never_interpenetrate(&mut app, &mut Rng::new(0x005e_771e), DRAGS);
}
