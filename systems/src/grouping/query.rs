//! Grouping queries (thesis §2.3.2 fig. 6, §3.2.5; DESIGN §5): what does an object rest on
//! where it stands? Its own association chain answers, run in *query mode*: an [`Adp`] at the
//! object's pose with the selection point at its bounds centre, a [`Probe`] blind to that
//! object alone, and the eye at the selection point itself, so pseudo-gravity's visibility
//! rule always drops the ray onto the face below (cup A's ray meets the floor, box C's the
//! table top, cup B's box C). The motion the chain computes is thrown away; only its links
//! count.
//!
//! During a drag the moving group has left its grab pose while the objects still to be asked
//! have not; a query then places the object where it would be had it travelled with the group
//! (`frame × pose`), so its relation to the group is the one it had at grab time.

use glam::Affine3A;
use walkedit_ecs::Entity;

use crate::association::{run_chain, Adp, BehaviorOf, Links, Probe, Registry};
use crate::objects::Objects;

/// The links `object`'s chain finds with the object placed at `frame × its pose` (identity:
/// where it stands), its probe blind to the object and to the objects of `also_blind` (any
/// order); none for an entity that is no object of `db`.
#[must_use]
pub fn query_links(
    objects: &Objects<'_>,
    registry: &Registry,
    behaviors: &dyn BehaviorOf,
    object: Entity,
    frame: Affine3A,
    also_blind: &[Entity],
) -> Links {
    let (Some(placement), Some(class)) = (objects.placement(object), objects.class(object)) else {
        return Links::none();
    };
    let placement = frame * placement;
    let point = class.bounds.transformed(&placement).center();
    let mut adp = Adp::new(
        object,
        placement,
        class.bounds,
        point,
        objects.cells(object).to_vec(),
    );
    let alone = [object];
    let mut blind = Vec::new();
    if !also_blind.is_empty() {
        blind.extend_from_slice(also_blind);
        blind.push(object);
        blind.sort_unstable();
        blind.dedup();
    }
    let moving: &[Entity] = if blind.is_empty() { &alone } else { &blind };
    let probe = Probe::new(objects, point, moving);
    let behavior = behaviors.behavior_of(objects, object);
    run_chain(
        registry,
        &behavior.associations,
        &mut adp,
        &probe,
        &mut Vec::new(),
    )
}
