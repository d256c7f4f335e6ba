//! Loop breaking (thesis §3.2.4): two on-wall objects back to back each find the other as the
//! closest wall, and a ceiling fixture under a table rests on the table while the table rests
//! on the fixture. Followed as they are, such links lock the two together: whichever is moved
//! drags the other along. The loop is broken where a larger object associates with a smaller
//! one: the link `larger → smaller` is dropped when the smaller already (transitively) rests
//! on the larger. "Larger" is by world-bounds volume, ties going to the higher index, so the
//! choice is the same whichever link was found first; every loop has a link from a larger
//! object to a smaller one, so every loop is broken when met.

use walkedit_engine::database::WorldDb;

use super::LinkCache;

/// The order "larger than" of loop breaking: bounds volume (equal within 0.01 %, as world
/// bounds of equal classes placed apart differ in their last bits), then index.
#[must_use]
pub fn larger(db: &WorldDb, a: usize, b: usize) -> bool {
    let volume = |o: usize| db.instances.get(o).map_or(0.0, |i| i.bounds.volume());
    let (va, vb) = (volume(a), volume(b));
    if (va - vb).abs() <= 1e-4 * va.max(vb) {
        a > b
    } else {
        va > vb
    }
}

/// Whether the link `dependent → reference` closes a loop from a larger object to a smaller
/// one through the cached links, and so is to be dropped.
#[must_use]
pub fn breaks_loop(
    db: &WorldDb,
    links: &LinkCache<'_>,
    dependent: usize,
    reference: usize,
) -> bool {
    larger(db, dependent, reference) && links.depends_on(reference, dependent)
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use walkedit_engine::database::load_text;

    use super::*;
    use crate::association::Links;

    #[test]
    fn a_loop_breaks_at_the_larger_objects_link_whichever_was_found_first() {
        let db0 = load_text(
            Path::new("loop.walk"),
            "storey ground 0 3\nslab 0 0 10 10\nbox big 1 1 1\nbox small 0.2 0.2 0.2\n\
             instance a big translate 2 2 0\ninstance b small translate 2 2 1\n\
             instance c small translate 6 6 0\n",
        )
        .expect("scene loads");
        let world = crate::frame::world_of(db0);
        let db = world.resource::<WorldDb>();
        assert!(larger(db, 0, 1));
        assert!(larger(db, 2, 1), "equal volumes: the higher index");
        for first_small in [true, false] {
            let mut links = LinkCache::new(&world);
            let entity = |i| links.entity(i).expect("an entity");
            let small_on_big = Links::on(entity(0));
            let big_on_small = Links::on(entity(1));
            if first_small {
                links.record(db, 1, small_on_big.clone());
                assert!(links.record(db, 0, big_on_small).is_empty());
            } else {
                links.record(db, 0, big_on_small);
                assert_eq!(links.record(db, 1, small_on_big.clone()), small_on_big);
                assert!(!links.admit(db, 0, 1), "dropped when met");
            }
            assert_eq!(links.rests_on(1), links.entities_of(&small_on_big));
            assert!(links.rests_on(0).is_empty());
            assert_eq!(links.closure(db, &[0], &[]), [0, 1]);
            assert_eq!(links.closure(db, &[1], &[]), [1]);
        }
    }
}
