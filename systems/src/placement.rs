//! Moving objects (DESIGN §3 step 10, `sync_spatial`): a new placement updates an object's
//! [`Transform`], its [`WorldBounds`] and [`CellSpan`], its entry in the spatial index and its
//! filing in the visibility index, so the next frame's probes and visible set see it where it
//! is; a door leaf also opens or closes its portals for the visibility walk.

use glam::Affine3A;
use walkedit_ecs::{Entity, World};
use walkedit_engine::building::CellId;
use walkedit_engine::database::WorldDb;
use walkedit_engine::visibility::Visibility;

use crate::components::{CellSpan, ClassRef, ObjectIndex, SpatialSlot, Transform, WorldBounds};

/// Places each `(object, placement)` of `poses` and updates the spatial index once at the end.
/// An object already there is left alone; a placement the index refuses (not finite or not
/// invertible) leaves that object where it was; an entity that is no object is skipped.
/// `handles` and `cells` are buffers the caller keeps. Returns how many objects moved.
pub fn place_objects(
    world: &mut World,
    poses: &[(Entity, Affine3A)],
    handles: &mut Vec<Entity>,
    cells: &mut Vec<CellId>,
) -> usize {
    handles.clear();
    handles.extend(poses.iter().map(|(e, _)| *e));
    world.resource_scope(|world, visibility: &mut Visibility| {
        world.resource_scope(|world, db: &mut WorldDb| {
            let mut moved = 0;
            world.query_each::<(
                &ObjectIndex,
                &ClassRef,
                &SpatialSlot,
                &mut Transform,
                &mut WorldBounds,
                &mut CellSpan,
            )>(
                handles,
                |at, (row, class, slot, transform, bounds, span)| {
                    let placement = poses[at].1;
                    let Some(class) = db.classes.get(class.0) else {
                        return;
                    };
                    if transform.0 == placement
                        || db.spatial.set_placement(slot.0, placement).is_err()
                    {
                        return;
                    }
                    let world_bounds = class.bounds.transformed(&placement);
                    db.cells.cells_touching_into(&world_bounds, cells);
                    let leaf = db.door_leaf_of_row(row.0);
                    if let Some(leaf) = leaf {
                        db.add_leaf_cells(leaf, cells);
                    }
                    transform.0 = placement;
                    bounds.0 = world_bounds;
                    if span.0 != *cells {
                        std::mem::swap(&mut span.0, cells);
                    }
                    visibility.update_instance(row.0, &span.0, world_bounds);
                    if let Some(leaf) = leaf {
                        visibility.set_leaf(db, leaf, placement);
                    }
                    moved += 1;
                },
            );
            db.spatial.update();
            moved
        })
    })
}
