//! Copies (thesis §3.4.1–3.4.2): a copy is a new instance appended to `WorldDb::instances` —
//! same class, a given placement — filed in the spatial index and the visibility index and
//! given its entity, with the links and the behaviour of its own the copy carries.
//!
//! Its name is the source's name, `_`, and a random suffix: the thesis's answer to the naming
//! problem (no counters to rebuild when a script from another session is loaded; a large
//! random number is unlikely to collide, and a collision is drawn again here). The suffix comes
//! from [`CopyNames`], the world's seeded generator: seeded from the scene's object names, so
//! the same scene and the same session give the same names on every replay.

use crate::association::Links;
use glam::Affine3A;
use walkedit_ecs::{Entity, StateHash, StateHasher, World};
use walkedit_engine::database::{ProbeTarget, WorldDb};
use walkedit_engine::visibility::Visibility;

use super::behaviors::{set_behavior, ObjectBehaviors};
use super::entities::{give_entity, spawn_new_objects};
use super::links::with_links;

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
    pub fn for_scene(db: &WorldDb) -> Self {
        let mut h = StateHasher::default();
        for instance in &db.instances {
            h.add(&instance.name);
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

    /// A name for a copy of `source`: `<source>_<suffix>`, taken by no object of `db`.
    pub fn name_for(&mut self, db: &WorldDb, source: &str) -> String {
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
            if !name_taken(db, &name) {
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

/// Whether an object of `db` (in the world, stowed or an undone copy) is called `name`.
#[must_use]
pub fn name_taken(db: &WorldDb, name: &str) -> bool {
    db.instances.iter().any(|i| i.name == name)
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
    let object = world.resource_scope(|world, visibility: &mut Visibility| {
        let db = world.resource_mut::<WorldDb>();
        let mut instance = db.instances.get(source)?.clone();
        let object = db.instances.len();
        let class = db.spatial.class_of(instance.slot?)?;
        let slot = db
            .spatial
            .add_instance(ProbeTarget::Object(object).id(), class, placement)
            .ok()?;
        db.spatial.update();
        instance.name = name.to_owned();
        instance.placement = placement;
        instance.bounds = db.classes[instance.class].bounds.transformed(&placement);
        instance.cells = db.cells.cells_touching(&instance.bounds);
        instance.slot = Some(slot);
        visibility.add_instance(object, &instance);
        db.instances.push(instance);
        Some(object)
    })?;
    if !give_entity(world, object, entity) {
        spawn_new_objects(world);
    }
    with_links(world, |c| c.set_links(entity, &links));
    if let Some(own) = ObjectBehaviors::of_world(world).own(source).cloned() {
        set_behavior(world, object, own);
    }
    Some(object)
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
