//! Loop breaking (thesis §3.2.4): two on-wall objects back to back each find the other as the
//! closest wall, and a ceiling fixture under a table rests on the table while the table rests
//! on the fixture. Followed as they are, such links lock the two together: whichever is moved
//! drags the other along. The loop is broken where a larger object associates with a smaller
//! one: the link `larger → smaller` is dropped when the smaller already (transitively) rests
//! on the larger. "Larger" is by world-bounds volume, ties going to the higher index, so the
//! choice is the same whichever link was found first.

use walkedit_engine::database::WorldDb;

use super::LinkTable;

/// The order "larger than" of loop breaking: bounds volume, then index.
#[must_use]
pub fn larger(db: &WorldDb, a: usize, b: usize) -> bool {
    let volume = |o: usize| db.instances.get(o).map_or(0.0, |i| i.bounds.volume());
    let (va, vb) = (volume(a), volume(b));
    va > vb || (va == vb && a > b)
}

/// Whether the link `dependent → reference` closes a loop from a larger object to a smaller
/// one through the cached links, and so is to be dropped.
#[must_use]
pub fn breaks_loop(db: &WorldDb, links: &LinkTable, dependent: usize, reference: usize) -> bool {
    larger(db, dependent, reference) && links.depends_on(reference, dependent)
}
