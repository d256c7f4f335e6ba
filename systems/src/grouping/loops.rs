//! Loop breaking (thesis §3.2.4): two on-wall objects back to back each find the other as the
//! closest wall, and a ceiling fixture under a table rests on the table while the table rests
//! on the fixture. Followed as they are, such links lock the two together: whichever is moved
//! drags the other along. The loop is broken where a larger object associates with a smaller
//! one: the link `larger → smaller` is dropped when the smaller already (transitively) rests
//! on the larger. "Larger" is by world-bounds volume, ties going to the higher index, so the
//! choice is the same whichever link was found first; every loop has a link from a larger
//! object to a smaller one, so every loop is broken when met.

use walkedit_ecs::Entity;

use super::LinkCache;
use crate::objects::Objects;

/// The order "larger than" of loop breaking: bounds volume (equal within 0.01 %, as world
/// bounds of equal classes placed apart differ in their last bits), then entity (the later
/// spawned).
#[must_use]
pub fn larger(objects: &Objects<'_>, a: Entity, b: Entity) -> bool {
    let volume = |o: Entity| objects.bounds(o).map_or(0.0, |b| b.volume());
    larger_by_volume((a, volume(a)), (b, volume(b)))
}

/// [`larger`] of `a` and `b` given with their bounds volumes.
#[must_use]
#[inline]
pub fn larger_by_volume((a, va): (Entity, f32), (b, vb): (Entity, f32)) -> bool {
    if (va - vb).abs() <= 1e-4 * va.max(vb) {
        a > b
    } else {
        va > vb
    }
}

/// Whether the link `dependent → reference` closes a loop from a larger object to a smaller
/// one through the cached links, and so is to be dropped.
#[must_use]
pub fn breaks_loop(links: &LinkCache<'_>, dependent: Entity, reference: Entity) -> bool {
    larger(links.objects(), dependent, reference) && links.depends_on(reference, dependent)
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
        let objects = Objects::of_world(&world);
        let [a, b, c] = [0, 1, 2].map(|i| objects.entity(i).expect("an entity"));
        assert!(larger(&objects, a, b));
        assert!(larger(&objects, c, b), "equal volumes: the later entity");
        for first_small in [true, false] {
            let mut links = LinkCache::new(&world);
            let small_on_big = Links::on(a);
            let big_on_small = Links::on(b);
            if first_small {
                links.record(b, small_on_big.clone());
                assert!(links.record(a, big_on_small).is_empty());
            } else {
                links.record(a, big_on_small);
                assert_eq!(links.record(b, small_on_big.clone()), small_on_big);
                assert!(!links.admit(a, b), "dropped when met");
            }
            assert_eq!(links.rests_on(b), links.entities_of(&small_on_big));
            assert!(links.rests_on(a).is_empty());
            assert_eq!(links.closure(&[a], &[]), [a, b]);
            assert_eq!(links.closure(&[b], &[]), [b]);
        }
    }
}
