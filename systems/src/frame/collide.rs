//! The `collide` system (DESIGN §3 step 8; thesis §4.2.2): keeps the links between the moving
//! group and the objects around it, and their closest features, up to date each frame.
//!
//! # Design
//! The state is [`Collide`] (resource, `crate::collide`): the links and how far
//! they follow the gathering of [`GroupJob`]. The step runs after `group` — so the cells the
//! gathering met this frame, and the members that joined a drag this frame, are linked at
//! once — and before `sync_spatial`: a drag's poses of this frame are still pending in
//! [`Drag`], and the links of the group are queried at them, warm-started. Cells are those
//! `sync_spatial` filed after the last move, so a pair moved apart is unlinked one frame
//! after the move.
//!
//! Collision is an option (`option.collision=on` or `option.simulation=on`, both off by
//! default, as for the `solid` and `settle` associations a drag then appends): with both off
//! the step forgets every link and does nothing else (turned on, it follows the running
//! gathering from its start), and with one on but nothing selected there are no links either,
//! so an idle frame costs nothing.

use crate::collide::{collide_step, Collide, CollideStats, CollideWorld};
use walkedit_ecs::World;
use walkedit_engine::database::WorldDb;
use walkedit_engine::visibility::Visibility;

use super::group::GroupJob;
use super::settings::Settings;
use super::sync_spatial::PendingPlacements;

/// The `collide` system (see the module docs).
pub fn collide_system(world: &mut World) {
    let settings = world.resource::<Settings>();
    let on = settings.collision || settings.simulation;
    world.resource_scope::<Collide, _>(|world, collide| {
        if !on {
            if !collide.links().is_empty() || collide.last() != CollideStats::default() {
                *collide = Collide::new();
            }
            return;
        }
        let cw = CollideWorld {
            db: world.resource::<WorldDb>(),
            visibility: world.resource::<Visibility>(),
        };
        let gathering = world.resource::<GroupJob>().gathering();
        collide_step(
            collide,
            cw,
            gathering,
            world.resource::<PendingPlacements>().as_slice(),
        );
    });
}
