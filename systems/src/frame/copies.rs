//! Copies (thesis §3.4.1–3.4.2): a copy is a new object at the next row — same class, a given
//! placement — filed in the spatial index and the visibility index and given its entity
//! ([`add_object`]), with the links and the behaviour of its own the copy carries.
//!
//! Its name is the source's name, `_`, and a random suffix: the thesis's answer to the naming
//! problem (no counters to rebuild when a script from another session is loaded; a large
//! random number is unlikely to collide, and a collision is drawn again here). The suffix comes
//! from [`CopyNames`], the world's seeded generator: seeded from the scene's object names, so
//! the same scene and the same session give the same names on every replay.

use crate::association::Links;
use glam::Affine3A;
use walkedit_ecs::{Entity, StateHash, StateHasher, World};

use super::behaviors::{set_behavior, ObjectBehaviors};
use super::entities::{add_object, attach_part, NewObject};
use super::links::with_links;
use crate::components::{SpatialSlot, Statement};
use crate::objects::Objects;
use walkedit_engine::database::joint::part_name;

/// Letters of a copy's suffix.
const SUFFIX_LETTERS: &[u8] = b"abcdefghijklmnopqrstuvwxyz0123456789";

/// Length of a copy's suffix.
const SUFFIX_LEN: usize = 6;

/// The seeded generator of copy names (resource): SplitMix64.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CopyNames {
    state: u64,
}

impl CopyNames {
    /// A generator seeded with `seed`.
    #[must_use]
    pub fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    /// A generator seeded from the scene: FNV-1a over its object names in order.
    #[must_use]
    pub fn for_scene<'a>(names: impl IntoIterator<Item = &'a str>) -> Self {
        let mut h = StateHasher::default();
        for name in names {
            h.add(&name);
        }
        Self::new(h.finish())
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// A name for a copy of `source`: `<source>_<suffix>`, for which `taken` is false.
    pub fn name_for(&mut self, taken: &dyn Fn(&str) -> bool, source: &str) -> String {
        loop {
            let mut bits = self.next_u64();
            let suffix: String = (0..SUFFIX_LEN)
                .map(|_| {
                    let letter = SUFFIX_LETTERS[(bits % SUFFIX_LETTERS.len() as u64) as usize];
                    bits /= SUFFIX_LETTERS.len() as u64;
                    char::from(letter)
                })
                .collect();
            let name = format!("{source}_{suffix}");
            if !taken(&name) {
                return name;
            }
        }
    }
}

impl StateHash for CopyNames {
    fn state_hash(&self, hasher: &mut StateHasher) {
        hasher.add(&self.state);
    }
}

/// Whether an object of `world` (in the world, stowed or an undone copy) is called `name`.
#[must_use]
pub fn name_taken(world: &World, name: &str) -> bool {
    Objects::of_world(world).named(name).is_some()
}

/// Appends a copy of `source` called `name` at `placement` resting on `links`, placed in the
/// world, its entity `entity` (spawned bare when the copy's log node was made), and returns its
/// index (`None` for an unknown source or a placement the spatial index refuses).
pub fn append_copy(
    world: &mut World,
    source: usize,
    entity: Entity,
    name: &str,
    placement: Affine3A,
    links: Links,
) -> Option<usize> {
    let objects = Objects::of_world(world);
    let from = objects.entity(source)?;
    let spatial_class = world
        .get::<SpatialSlot>(from)
        .and_then(|slot| objects.db().spatial.class_of(slot.0))?;
    let new = NewObject {
        name: name.to_owned(),
        class: objects.class_index(from)?,
        spatial_class,
        placement,
        statement: world.get::<Statement>(from)?.0,
        placed: true,
    };
    let (object, entity) = add_object(world, new, Some(entity))?;
    if let Some((owner, parent, index)) = copied_part_of(world, from, name) {
        attach_part(world, entity, owner, parent, index);
    }
    with_links(world, |c| c.set_links(entity, &links));
    if let Some(own) = ObjectBehaviors::of_world(world).own(from).cloned() {
        set_behavior(world, entity, own);
    }
    Some(object)
}

/// The name of the copy of `source` when the copy of its owner is called `owner_copy`: the
/// owner's copy's name with the part's (`<owner copy>:<part>`), so the copy hangs on the copy.
#[must_use]
pub fn part_copy_name(objects: &Objects<'_>, source: Entity, owner_copy: &str) -> Option<String> {
    Some(part_name(owner_copy, objects.part_name(source)?))
}

/// What the copy called `name` of part `source` hangs on: the copy of the source's owner (the
/// object called `name` without its `:<part>`) and of its parent; none when the source is no
/// part or was copied without its owner (the copy is then an object of its own).
fn copied_part_of(world: &World, source: Entity, name: &str) -> Option<(Entity, Entity, usize)> {
    let objects = Objects::of_world(world);
    let part = objects.part(source)?;
    let owner_copy = name
        .strip_suffix(objects.part_name(source)?)?
        .strip_suffix(':')?;
    let owner = objects.named(owner_copy)?;
    let parent = if part.parent == part.owner {
        owner
    } else {
        objects.named(&part_copy_name(&objects, part.parent, owner_copy)?)?
    };
    Some((owner, parent, part.index))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_generator_is_seeded_and_repeatable() {
        let mut a = CopyNames::new(7);
        let mut b = CopyNames::new(7);
        let mut c = CopyNames::new(8);
        let (x, y, z) = (a.next_u64(), b.next_u64(), c.next_u64());
        assert_eq!(x, y);
        assert_ne!(x, z);
    }
}
