//! The `visibility` system (DESIGN §3 step 11): the avatar's visible set, by walking the
//! portals from the eye's cell ([`Visibility::compute`]), into the [`VisibleSet`] resource,
//! which keeps its storage from frame to frame; its figures go to [`VisibilityStats`].

use walkedit_ecs::World;
use walkedit_engine::database::WorldDb;
use walkedit_engine::visibility::{Visibility, VisibilityStats, VisibleSet};

use super::avatar::{Avatar, Viewport};

/// The `visibility` system.
pub fn visibility_system(world: &mut World) {
    let camera = world.resource::<Avatar>().camera();
    let aspect = world.resource::<Viewport>().aspect();
    let stats = world.resource_scope::<VisibleSet, _>(|world, set| {
        let db = world.resource::<WorldDb>();
        world
            .resource::<Visibility>()
            .compute(db, &camera, aspect, set)
    });
    *world.resource_mut::<VisibilityStats>() = stats;
}
