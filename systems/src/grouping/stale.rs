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
