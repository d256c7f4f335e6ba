//! Moving objects (DESIGN §3 step 10, `sync_spatial`): a new placement updates an object's
//! world bounds, its cells, its entry in the spatial index and its filing in the visibility
//! index, so the next frame's probes and visible set see it where it is.

use glam::Affine3A;
use walkedit_engine::database::WorldDb;
use walkedit_engine::visibility::Visibility;

/// Places each `(object, placement)` and updates the spatial index once at the end. A
/// placement the index refuses (not finite or not invertible) leaves that object where it
/// was. Returns how many objects moved.
pub fn place_objects(
    db: &mut WorldDb,
    visibility: &mut Visibility,
    poses: impl IntoIterator<Item = (usize, Affine3A)>,
) -> usize {
    let mut moved = 0;
    let mut cells = Vec::new();
    for (object, placement) in poses {
        let Some(instance) = db.instances.get(object) else {
            continue;
        };
        if instance.placement == placement {
            continue;
        }
        if let Some(slot) = instance.slot {
            if db.spatial.set_placement(slot, placement).is_err() {
                continue;
            }
        }
        let bounds = db.classes[instance.class].bounds.transformed(&placement);
        db.cells.cells_touching_into(&bounds, &mut cells);
        let instance = &mut db.instances[object];
        instance.placement = placement;
        instance.bounds = bounds;
        if instance.cells != cells {
            std::mem::swap(&mut instance.cells, &mut cells);
            visibility.update_instance(object, instance);
        }
        moved += 1;
    }
    db.spatial.update();
    moved
}
