//! [`LinkCache`]: the association cache (DESIGN §4 `Links`, §6; thesis §3.2.5 "Caching
//! Associations") — for every object, what it rests on (its references, the thesis's parent
//! pointer) and, kept beside it, who rests on it (its dependents, the thesis's child and sibling
//! pointers), so the cached part of a group closes in time proportional to the group.
//!
//! # Design
//! The links live in each object entity's [`CachedLinks`] component and name their targets by
//! [`Entity`] — objects, structure pieces and elevator cars alike — so a link to an object
//! despawned at the end of a session never resolves to what is spawned into its slot later,
//! and `World::stale_refs` finds it. A [`LinkCache`] is one system's view of them. It reads the
//! components of a world it borrows shared, beside the database, the registry and the
//! behaviours a gathering reads from the same world, and it keeps what the system changes in
//! an overlay that it reads first. [`LinkWrites::apply`] writes the overlay into the components
//! when the system is done; [`with_links`] does all three for a system that holds the world
//! mutably. Objects are named by [`Entity`] here too; the stale and loop checks read the
//! objects' bounds and presence through [`Objects`], and the look-ups go through `World::view`s,
//! so a cached closure costs about what it did over plain vectors (`docs/benchmarks.md`).
//!
//! Links are set whenever an association chain runs for an object: on the release of a drag,
//! on a warp, and for every object a gathering query touches. A link is only trusted when it is
//! met again: [`LinkCache::admit`] drops a link whose reference moved away without its
//! dependent or was stowed or deleted ([`super::is_stale`]), and a link that closes a loop from
//! a larger object to a smaller one ([`super::breaks_loop`], thesis §3.2.4).

use std::collections::BTreeMap;

use walkedit_ecs::{Entity, View, World};
use walkedit_engine::database::ProbeTarget;

use super::{breaks_loop, is_stale, is_stale_at, larger_by_volume, Reference};
use crate::association::Links;
use crate::components::CachedLinks;
use crate::objects::Objects;

/// The objects that lost a reference since a gathering last asked them (resource): the next
/// gathering asks them again, in the order they lost it.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct DroppedLinks(pub Vec<Entity>);

/// The links of an entity without any.
static NONE: CachedLinks = CachedLinks {
    rests_on: Vec::new(),
    dependents: Vec::new(),
    known: false,
};

/// A system's view of the association cache (see the module docs).
pub struct LinkCache<'w> {
    world: &'w World,
    objects: Objects<'w>,
    links: View<'w, CachedLinks>,
    written: BTreeMap<Entity, CachedLinks>,
    dropped: Vec<Entity>,
}

/// What a [`LinkCache`] changed, to be written into the world.
#[derive(Debug, Default)]
#[must_use = "the changes take effect only when applied"]
pub struct LinkWrites {
    written: BTreeMap<Entity, CachedLinks>,
    dropped: Vec<Entity>,
}

impl LinkWrites {
    /// Writes the changed links into their entities' components and keeps the objects that
    /// lost a reference for the next gathering.
    pub fn apply(self, world: &mut World) {
        for (entity, links) in self.written {
            if let Some(c) = world.get_mut::<CachedLinks>(entity) {
                *c = links;
            }
        }
        match world.get_resource_mut::<DroppedLinks>() {
            Some(d) => d.0 = self.dropped,
            None => {
                world.insert_resource(DroppedLinks(self.dropped));
            }
        }
    }
}

/// Runs `f` on a view of `world`'s association cache and writes what it changed.
pub fn with_links<T>(world: &mut World, f: impl FnOnce(&mut LinkCache<'_>) -> T) -> T {
    let mut cache = LinkCache::new(world);
    let out = f(&mut cache);
    cache.finish().apply(world);
    out
}

impl<'w> LinkCache<'w> {
    /// A view of the links of `world`'s object entities; nothing changed yet.
    #[must_use]
    pub fn new(world: &'w World) -> Self {
        Self {
            world,
            objects: Objects::of_world(world),
            links: world.view(),
            written: BTreeMap::new(),
            dropped: world
                .get_resource::<DroppedLinks>()
                .map_or_else(Vec::new, |d| d.0.clone()),
        }
    }

    /// What this view changed, for [`LinkWrites::apply`].
    pub fn finish(self) -> LinkWrites {
        LinkWrites {
            written: self.written,
            dropped: self.dropped,
        }
    }

    /// The objects the links name, read from the same world.
    #[must_use]
    pub fn objects(&self) -> &Objects<'w> {
        &self.objects
    }

    /// The entity of the object at instance row `row`.
    #[must_use]
    pub fn entity(&self, row: usize) -> Option<Entity> {
        self.objects.entity(row)
    }

    /// The entity of what a probe hit.
    #[must_use]
    pub fn target(&self, target: ProbeTarget) -> Option<Entity> {
        self.objects.entities().of_target(target)
    }

    /// The instance row of the object an entity is (none for structure, cars and despawned
    /// objects).
    #[must_use]
    #[inline]
    pub fn object(&self, entity: Entity) -> Option<usize> {
        let row = self.objects.row(entity)?;
        self.world.contains(entity).then_some(row)
    }

    /// Whether `entity` is an object alive in the world.
    #[inline]
    fn is_object(&self, entity: Entity) -> bool {
        self.object(entity).is_some()
    }

    /// What an entity is as a probe names it: an object, a structure piece or a car.
    #[must_use]
    pub fn target_of(&self, entity: Entity) -> Option<ProbeTarget> {
        let target = self.objects.entities().target_of(entity)?;
        self.world.contains(entity).then_some(target)
    }

    fn entry(&self, entity: Entity) -> &CachedLinks {
        self.written
            .get(&entity)
            .or_else(|| self.links.get(entity))
            .unwrap_or(&NONE)
    }

    fn entry_mut(&mut self, entity: Entity) -> &mut CachedLinks {
        let world = self.world;
        self.written.entry(entity).or_insert_with(|| {
            world
                .get::<CachedLinks>(entity)
                .cloned()
                .unwrap_or_default()
        })
    }

    /// The links of `object` (none for an entity without any).
    #[must_use]
    pub fn of(&self, object: Entity) -> &CachedLinks {
        self.entry(object)
    }

    /// What `object` rests on.
    #[must_use]
    pub fn rests_on(&self, object: Entity) -> &[Entity] {
        &self.of(object).rests_on
    }

    /// What `object` rests on in the form the chains and the undo log keep: a despawned
    /// reference is left out.
    #[must_use]
    pub fn links(&self, object: Entity) -> Links {
        Links {
            rests_on: self
                .rests_on(object)
                .iter()
                .copied()
                .filter(|&e| self.target_of(e).is_some())
                .collect(),
        }
    }

    /// Replaces the references of `object` by what `links` name ([`Self::set`]).
    pub fn set_links(&mut self, object: Entity, links: &Links) {
        let rests_on = self.entities_of(links);
        self.set(object, rests_on);
    }

    /// Whether the links of `object` were computed (by a chain or a query) since load.
    #[must_use]
    pub fn is_known(&self, object: Entity) -> bool {
        self.of(object).known
    }

    /// The objects whose links name `object`, in handle order (despawned ones left out).
    pub fn dependents(&self, object: Entity) -> impl Iterator<Item = Entity> + use<'_, 'w> {
        self.of(object)
            .dependents
            .iter()
            .copied()
            .filter(|&e| self.is_object(e))
    }

    /// The entities a chain's links name, in order, without repeats (one that is no object
    /// with a row, structure piece or car — despawned, or a copy not made yet — is left out).
    #[must_use]
    pub fn entities_of(&self, links: &Links) -> Vec<Entity> {
        let mut out = Vec::with_capacity(links.rests_on.len());
        for &e in links
            .rests_on
            .iter()
            .filter(|&&e| self.target_of(e).is_some())
        {
            if !out.contains(&e) {
                out.push(e);
            }
        }
        out
    }

    /// Replaces the references of `object` (now known, unless they are the same as before: an
    /// undo chunk puts back the links of every object it moved, computed or not) and keeps the
    /// dependents in step. Nothing happens for an entity that is no object.
    pub fn set(&mut self, object: Entity, rests_on: Vec<Entity>) {
        if !self.is_object(object) {
            return;
        }
        let me = object;
        if self.entry(me).rests_on == rests_on {
            return;
        }
        let old = std::mem::take(&mut self.entry_mut(me).rests_on);
        for r in old {
            if self.links.get(r).is_some() {
                let d = &mut self.entry_mut(r).dependents;
                if let Ok(at) = d.binary_search(&me) {
                    d.remove(at);
                }
            }
        }
        for &r in &rests_on {
            if self.links.get(r).is_some() {
                let d = &mut self.entry_mut(r).dependents;
                if let Err(at) = d.binary_search(&me) {
                    d.insert(at, me);
                }
            }
        }
        let links = self.entry_mut(me);
        links.rests_on = rests_on;
        links.known = true;
    }

    /// Takes `target` out of the references of `object`; an object left with no reference
    /// becomes unknown again, and the object is noted for the next gathering to ask its chain.
    pub fn drop_reference(&mut self, object: Entity, target: Entity) {
        let mut rests_on = self.rests_on(object).to_vec();
        rests_on.retain(|&t| t != target);
        let empty = rests_on.is_empty();
        self.set(object, rests_on);
        if empty && self.is_object(object) {
            self.entry_mut(object).known = false;
        }
        if !self.dropped.contains(&object) {
            self.dropped.push(object);
        }
    }

    /// Forgets everything `object` rests on and everything resting on it (an object leaving
    /// for good): its dependents lose the reference and are noted for the next gathering.
    pub fn unlink(&mut self, object: Entity) {
        if !self.is_object(object) {
            return;
        }
        for dependent in self.dependents(object).collect::<Vec<_>>() {
            self.drop_reference(dependent, object);
        }
        self.set(object, Vec::new());
    }

    /// The objects that lost a reference by [`Self::drop_reference`] since the last call, in
    /// the order they lost it: a gathering asks them again.
    pub fn take_dropped(&mut self) -> Vec<Entity> {
        std::mem::take(&mut self.dropped)
    }

    /// The objects `object` rests on (its references that are objects).
    fn object_references(&self, object: Entity) -> impl Iterator<Item = Entity> + use<'_, 'w> {
        self.rests_on(object)
            .iter()
            .copied()
            .filter(|&e| self.is_object(e))
    }

    /// Whether `dependent` (transitively) rests on `reference` through cached links.
    #[must_use]
    pub fn depends_on(&self, dependent: Entity, reference: Entity) -> bool {
        let mut seen = vec![dependent];
        let mut stack = vec![dependent];
        while let Some(x) = stack.pop() {
            for r in self.object_references(x) {
                if r == reference {
                    return true;
                }
                if !seen.contains(&r) {
                    seen.push(r);
                    stack.push(r);
                }
            }
        }
        false
    }

    /// Whether the cached link `dependent → reference` holds when met: it is dropped (and
    /// false returned) when it is stale or closes a loop from a larger object to a smaller.
    pub fn admit(&mut self, dependent: Entity, reference: Entity) -> bool {
        if is_stale(&self.objects, dependent, reference) || breaks_loop(self, dependent, reference)
        {
            self.drop_reference(dependent, reference);
            return false;
        }
        true
    }

    /// Records links a chain just computed for `object`, first dropping the references that
    /// would close a loop from a larger object to a smaller one; returns what was kept.
    pub fn record(&mut self, object: Entity, mut links: Links) -> Links {
        links
            .rests_on
            .retain(|&t| !self.is_object(t) || (t != object && !breaks_loop(self, object, t)));
        let rests_on = self.entities_of(&links);
        self.set(object, rests_on);
        if self.is_object(object) {
            self.entry_mut(object).known = true;
        }
        links
    }

    /// The cached closure of `seeds` (thesis §3.2.5): the seeds and every object resting on
    /// one of the closure through admitted cached links, skipping `excluded` objects and what
    /// rests only on them; ascending. Stale and loop-closing links met on the way are dropped.
    pub fn closure(&mut self, seeds: &[Entity], excluded: &[Entity]) -> Vec<Entity> {
        let mut group: Vec<Entity> = seeds.to_vec();
        group.sort_unstable();
        group.dedup();
        let mut stack = group.clone();
        let mut dependents = Vec::new();
        while let Some(m) = stack.pop() {
            dependents.clear();
            let of_m = &self.of(m).dependents;
            dependents.reserve(of_m.len());
            for &e in of_m {
                if self.is_object(e) {
                    dependents.push(e);
                }
            }
            if dependents.is_empty() {
                continue;
            }
            // What the checks read of `m`, once for all its dependents.
            let reference = Reference::of(&self.objects, m);
            let m_volume = reference.bounds.map_or(0.0, |b| b.volume());
            for &d in &dependents {
                let Err(at) = group.binary_search(&d) else {
                    continue;
                };
                if excluded.contains(&d) {
                    continue;
                }
                let bounds = self.objects.bounds(d);
                let volume = bounds.map_or(0.0, |b| b.volume());
                if is_stale_at(bounds, &reference)
                    || (larger_by_volume((d, volume), (m, m_volume)) && self.depends_on(m, d))
                {
                    self.drop_reference(d, m);
                    continue;
                }
                group.insert(at, d);
                stack.push(d);
            }
        }
        group
    }

    /// The moving group of `selection` from the cache alone, no checks: the selected objects
    /// and, when `grouping` is on, every object resting on one of them (transitively); ascending.
    #[must_use]
    pub fn group_of(&self, selection: &[Entity], grouping: bool) -> Vec<Entity> {
        let mut group: Vec<Entity> = selection.to_vec();
        group.sort_unstable();
        group.dedup();
        if !grouping {
            return group;
        }
        let mut stack = group.clone();
        while let Some(m) = stack.pop() {
            for d in self.dependents(m) {
                if let Err(at) = group.binary_search(&d) {
                    group.insert(at, d);
                    stack.push(d);
                }
            }
        }
        group
    }

    /// The names `object` rests on, as the state writes them (a despawned reference has none).
    #[must_use]
    pub fn names(&self, object: Entity) -> Vec<&'w str> {
        self.rests_on(object)
            .iter()
            .filter(|&&e| self.world.contains(e))
            .map(|&e| self.objects.name(e))
            .filter(|n| !n.is_empty())
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use walkedit_engine::database::load_text;

    use super::*;
    use crate::frame::world_of;

    #[test]
    fn dependents_follow_the_links_and_the_group_is_their_closure() {
        let db = load_text(
            Path::new("links.walk"),
            "storey ground 0 3\nslab 0 0 10 10\nbox b 1 1 1\n\
             instance o0 b translate 1 1 0\ninstance o1 b translate 3 1 0\n\
             instance o2 b translate 5 1 0\ninstance o3 b translate 7 1 0\n\
             instance o4 b translate 9 1 0\n",
        )
        .expect("scene loads");
        let mut world = world_of(db);
        let o = {
            let links = LinkCache::new(&world);
            [0, 1, 2, 3].map(|i| links.entity(i).expect("an entity"))
        };
        let writes = {
            let mut links = LinkCache::new(&world);
            let slab = links
                .target(ProbeTarget::Structure(0))
                .expect("the slab's entity");
            links.set(o[1], vec![o[0]]);
            links.set(o[2], vec![o[1]]);
            links.set(o[3], vec![slab]);
            assert_eq!(links.dependents(o[0]).collect::<Vec<_>>(), [o[1]]);
            assert_eq!(links.group_of(&[o[0]], true), [o[0], o[1], o[2]]);
            assert_eq!(links.group_of(&[o[0]], false), [o[0]]);
            assert_eq!(links.group_of(&[o[3], o[1]], true), [o[1], o[2], o[3]]);
            assert!(links.depends_on(o[2], o[0]));
            assert!(!links.depends_on(o[0], o[2]));
            links.set(o[2], vec![o[3]]);
            assert_eq!(links.dependents(o[1]).count(), 0);
            assert_eq!(links.dependents(o[3]).collect::<Vec<_>>(), [o[2]]);
            links.drop_reference(o[2], o[3]);
            assert!(!links.is_known(o[2]));
            assert!(links.is_known(o[1]));
            assert_eq!(links.dependents(o[3]).count(), 0);
            assert_eq!(links.take_dropped(), [o[2]]);
            links.finish()
        };
        writes.apply(&mut world);
        let links = LinkCache::new(&world);
        assert_eq!(
            links.group_of(&[o[0]], true),
            [o[0], o[1]],
            "written into the components"
        );
        assert_eq!(links.names(o[3]), ["ground.slab0"]);
        assert!(world.stale_refs::<CachedLinks>().is_empty());
    }

    #[test]
    fn a_link_to_a_despawned_object_is_stale_and_never_resolves() {
        let db = load_text(
            Path::new("links.walk"),
            "storey ground 0 3\nslab 0 0 10 10\nbox b 1 1 1\n\
             instance table b translate 1 1 0\ninstance cup b translate 1 1 1\n",
        )
        .expect("scene loads");
        let mut world = world_of(db);
        let (table, cup) = with_links(&mut world, |links| {
            let table = links.entity(0).expect("an entity");
            let cup = links.entity(1).expect("an entity");
            links.set(cup, vec![table]);
            (table, cup)
        });
        world.despawn(table).expect("the table is alive");
        assert_eq!(world.stale_refs::<CachedLinks>(), [(cup, table)]);
        let links = LinkCache::new(&world);
        assert!(
            links.names(cup).is_empty(),
            "a despawned reference has no name"
        );
        assert_eq!(links.object_references(cup).count(), 0);
    }
}
