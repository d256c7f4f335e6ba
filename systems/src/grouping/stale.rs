//! Stale links (thesis §3.2.5: associations "are not permanently maintained constraints"): a
//! cached link `dependent → reference` no longer holds when the reference was deleted or
//! stowed, or moved away without its dependent (with grouping off, say) so their bounds no
//! longer touch. Every built-in association brings an object into contact with what it rests
//! on, so touching bounds are the test; a link found stale is dropped when met.

use walkedit_engine::database::WorldDb;

/// How far apart (metres) the bounds of a dependent and its reference may be and still touch.
pub const CONTACT: f32 = 0.01;

/// Whether the cached link `dependent → reference` (both objects) no longer holds.
#[must_use]
pub fn is_stale(db: &WorldDb, dependent: usize, reference: usize) -> bool {
    let (Some(d), Some(r)) = (db.instances.get(dependent), db.instances.get(reference)) else {
        return true;
    };
    let stowed = r
        .slot
        .is_some_and(|slot| db.spatial.is_enabled(slot) != Some(true));
    stowed || !d.bounds.overlaps(&r.bounds, -CONTACT)
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use glam::{Affine3A, Vec3};
    use walkedit_engine::database::load_text;
    use walkedit_engine::visibility::Visibility;

    use super::*;
    use crate::placement::place_objects;

    #[test]
    fn a_link_is_stale_once_its_reference_moved_away_or_was_stowed() {
        let mut db = load_text(
            Path::new("stale.walk"),
            "storey ground 0 3\nslab 0 0 10 10\nbox table 1.2 0.8 0.75\nbox cup 0.08 0.08 0.1\n\
             instance table1 table translate 5 5 0\ninstance cup1 cup translate 5 5 0.75\n",
        )
        .expect("scene loads");
        let mut visibility = Visibility::new(&db);
        assert!(!is_stale(&db, 1, 0), "the cup stands on the table");
        assert!(is_stale(&db, 1, 7), "no such reference");
        let table = db.instances[0].placement;
        let nudged = Affine3A::from_translation(Vec3::new(0.5, 0.0, 0.0)) * table;
        place_objects(&mut db, &mut visibility, [(0, nudged)]);
        assert!(
            !is_stale(&db, 1, 0),
            "the table moved under the cup: still touching"
        );
        let away = Affine3A::from_translation(Vec3::new(3.0, 0.0, 0.0)) * table;
        place_objects(&mut db, &mut visibility, [(0, away)]);
        assert!(is_stale(&db, 1, 0), "the table moved away without the cup");
        place_objects(&mut db, &mut visibility, [(0, table)]);
        let slot = db.instances[0]
            .slot
            .expect("the table is in the spatial index");
        db.spatial.set_enabled(slot, false).expect("slot exists");
        assert!(is_stale(&db, 1, 0), "the table was stowed");
    }
}
