//! The `commit` system (DESIGN §3, after `group`): folds what the frame found into the
//! manipulation in progress and, on a release, closes it as one undo chunk.
//!
//! # Design
//! Data flows one way through a drag frame: `drag` marks the release, `relocate` and
//! `associate` step the manipulation, `group` publishes the late members its gathering found
//! ([`Joiners`]), and this system — the only one after `drag` that changes the manipulation's
//! membership — joins them: each takes `motion × the pose it stands at` at once (queued), and
//! that pose is its before in the chunk. On a release it then commits every member's grab
//! and final pose, and the focal object's links before the grab and from the last chain, and
//! the selection point follows the motion. Like every placement, the poses go through the
//! [`PendingPlacements`] queue that `sync_spatial` drains.

use glam::Affine3A;
use walkedit_ecs::{Entity, World};

use super::edit_log::{Chunk, EditLog, ObjectEdit};
use super::group::Joiners;
use super::links::{with_links, LinkCache};
use super::manipulation::{Active, Drag};
use super::selection::Selection;
use super::sync_spatial::PendingPlacements;

/// The chunk of a released manipulation: each member from its grab pose to its final pose;
/// only the focal object's links change. With it, each member's final pose.
fn release_chunk(
    active: Active,
    links: &LinkCache<'_>,
) -> (Chunk, Vec<(Entity, Affine3A)>, Affine3A, glam::Vec3) {
    let focal = active.manipulation.focal();
    let motion = active.manipulation.motion();
    let grab_point = active.manipulation.point();
    let grab: Vec<(Entity, Affine3A)> = active.manipulation.grab_poses().collect();
    let (poses, focal_links) = active.manipulation.release();
    let edits = grab
        .iter()
        .zip(&poses)
        .filter_map(|(&(object, before), &(_, after))| {
            links.object(object)?;
            let links_before = if object == focal {
                active.links_before.clone()
            } else {
                links.links(object)
            };
            Some(ObjectEdit::member(
                object,
                (before, after),
                links_before,
                Some((focal, &focal_links)),
            ))
        })
        .collect();
    (Chunk::transforms("drag", edits), poses, motion, grab_point)
}

/// The `commit` system (see the module docs).
pub fn commit_system(world: &mut World) {
    let joiners = std::mem::take(&mut world.resource_mut::<Joiners>().0);
    let drag = world.resource_mut::<Drag>();
    let releasing = std::mem::take(&mut drag.releasing);
    let Some(active) = drag.active.as_mut() else {
        return;
    };
    let mut joined = Vec::new();
    for (object, pose) in joiners {
        if active.manipulation.join(object, pose) {
            joined.push((object, active.manipulation.motion() * pose));
        }
    }
    let mut pending = joined;
    if releasing {
        let Some(active) = world.resource_mut::<Drag>().active.take() else {
            return;
        };
        let (chunk, poses, motion, grab_point) = release_chunk(active, &LinkCache::new(world));
        with_links(world, |links| {
            for e in chunk.transform_edits() {
                links.set_links(e.object, &e.links_after);
            }
        });
        pending.extend(poses);
        world.resource_mut::<EditLog>().push(chunk);
        world
            .resource_mut::<Selection>()
            .regrasp(motion.transform_point3(grab_point));
    }
    world.resource_mut::<PendingPlacements>().extend(pending);
}
