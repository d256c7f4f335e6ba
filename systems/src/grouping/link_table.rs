//! [`LinkTable`]: the association cache (DESIGN §4 `Links`, §6; thesis §3.2.5 "Caching
//! Associations") — for every object, what it rests on (its references, the thesis's parent
//! pointer) and, kept beside it, who rests on it (its dependents, the thesis's child and sibling
//! pointers), so the cached part of a group closes in time proportional to the group.
//!
//! Links are set whenever an association chain runs for an object: on the release of a drag,
//! on a warp, and for every object a gathering query touches. A link is only trusted when it is
//! met again: [`LinkTable::admit`] drops a link whose reference moved away without its
//! dependent or was stowed or deleted ([`super::is_stale`]), and a link that closes a loop from
//! a larger object to a smaller one ([`super::breaks_loop`], thesis §3.2.4).

use walkedit_ecs::{StateHash, StateHasher};
use walkedit_engine::database::{ProbeTarget, WorldDb};

use super::{breaks_loop, is_stale};
use crate::association::{target_name, Links};

/// Each object's links and dependents (resource), indexed like `WorldDb::instances`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct LinkTable {
    links: Vec<Links>,
    known: Vec<bool>,
    dependents: Vec<Vec<usize>>,
    dropped: Vec<usize>,
}

/// The objects a link list names, without structure and cars.
fn objects(links: &Links) -> impl Iterator<Item = usize> + '_ {
    links.rests_on.iter().filter_map(|t| match t {
        ProbeTarget::Object(o) => Some(*o),
        _ => None,
    })
}

impl LinkTable {
    /// `objects` objects, none with links yet (none computed: see [`Self::is_known`]).
    #[must_use]
    pub fn new(objects: usize) -> Self {
        Self {
            links: vec![Links::none(); objects],
            known: vec![false; objects],
            dependents: vec![Vec::new(); objects],
            dropped: Vec::new(),
        }
    }

    /// The number of objects the table covers.
    #[must_use]
    pub fn len(&self) -> usize {
        self.links.len()
    }

    /// Whether the table covers no object.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.links.is_empty()
    }

    fn grow(&mut self, object: usize) {
        if self.links.len() <= object {
            self.links.resize(object + 1, Links::none());
            self.known.resize(object + 1, false);
            self.dependents.resize(object + 1, Vec::new());
        }
    }

    /// The links of `object` (none for an unknown index).
    #[must_use]
    pub fn of(&self, object: usize) -> &Links {
        static NONE: Links = Links {
            rests_on: Vec::new(),
        };
        self.links.get(object).unwrap_or(&NONE)
    }

    /// Whether the links of `object` were computed (by a chain or a query) since load.
    #[must_use]
    pub fn is_known(&self, object: usize) -> bool {
        self.known.get(object).copied().unwrap_or(false)
    }

    /// The objects whose links name `object`, ascending.
    #[must_use]
    pub fn dependents(&self, object: usize) -> &[usize] {
        self.dependents.get(object).map_or(&[], Vec::as_slice)
    }

    /// Replaces the links of `object` (now known, unless they are the same as before: an undo
    /// chunk puts back the links of every object it moved, computed or not) and keeps the
    /// dependents in step.
    pub fn set(&mut self, object: usize, links: Links) {
        self.grow(object);
        if self.links[object] == links {
            return;
        }
        let old = std::mem::take(&mut self.links[object]);
        for r in objects(&old) {
            if let Some(d) = self.dependents.get_mut(r) {
                if let Ok(at) = d.binary_search(&object) {
                    d.remove(at);
                }
            }
        }
        for r in objects(&links) {
            self.grow(r);
            if let Err(at) = self.dependents[r].binary_search(&object) {
                self.dependents[r].insert(at, object);
            }
        }
        self.links[object] = links;
        self.known[object] = true;
    }

    /// Takes `target` out of the links of `object`; an object left with no reference becomes
    /// unknown again, and the object is noted for the next gathering to ask its chain.
    pub fn drop_reference(&mut self, object: usize, target: ProbeTarget) {
        let mut links = self.of(object).clone();
        links.rests_on.retain(|t| *t != target);
        let empty = links.is_empty();
        self.set(object, links);
        if empty {
            self.known[object] = false;
        }
        if !self.dropped.contains(&object) {
            self.dropped.push(object);
        }
    }

    /// The objects that lost a reference by [`Self::drop_reference`] since the last call, in
    /// the order they lost it: a gathering asks them again.
    pub fn take_dropped(&mut self) -> Vec<usize> {
        std::mem::take(&mut self.dropped)
    }

    /// Whether `dependent` (transitively) rests on `reference` through cached links.
    #[must_use]
    pub fn depends_on(&self, dependent: usize, reference: usize) -> bool {
        let mut seen = vec![dependent];
        let mut stack = vec![dependent];
        while let Some(x) = stack.pop() {
            for r in objects(self.of(x)) {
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
    pub fn admit(&mut self, db: &WorldDb, dependent: usize, reference: usize) -> bool {
        if is_stale(db, dependent, reference) || breaks_loop(db, self, dependent, reference) {
            self.drop_reference(dependent, ProbeTarget::Object(reference));
            return false;
        }
        true
    }

    /// Records links a chain just computed for `object`, first dropping the references that
    /// would close a loop from a larger object to a smaller one; returns what was kept.
    pub fn record(&mut self, db: &WorldDb, object: usize, mut links: Links) -> Links {
        links.rests_on.retain(|t| match t {
            ProbeTarget::Object(r) => *r != object && !breaks_loop(db, self, object, *r),
            _ => true,
        });
        self.set(object, links.clone());
        self.known[object] = true;
        links
    }

    /// The cached closure of `seeds` (thesis §3.2.5): the seeds and every object resting on
    /// one of the closure through admitted cached links, skipping `excluded` objects and what
    /// rests only on them; ascending. Stale and loop-closing links met on the way are dropped.
    pub fn closure(&mut self, db: &WorldDb, seeds: &[usize], excluded: &[usize]) -> Vec<usize> {
        let mut group: Vec<usize> = seeds.to_vec();
        group.sort_unstable();
        group.dedup();
        let mut stack = group.clone();
        while let Some(m) = stack.pop() {
            for d in self.dependents(m).to_vec() {
                if group.binary_search(&d).is_ok() || excluded.contains(&d) {
                    continue;
                }
                if self.admit(db, d, m) {
                    let at = group.binary_search(&d).unwrap_err();
                    group.insert(at, d);
                    stack.push(d);
                }
            }
        }
        group
    }

    /// The moving group of `selection` from the cache alone, no checks: the selected objects
    /// and, when `grouping` is on, every object resting on one of them (transitively); ascending.
    #[must_use]
    pub fn group_of(&self, selection: &[usize], grouping: bool) -> Vec<usize> {
        let mut group: Vec<usize> = selection.to_vec();
        group.sort_unstable();
        group.dedup();
        if !grouping {
            return group;
        }
        let mut stack = group.clone();
        while let Some(m) = stack.pop() {
            for &d in self.dependents(m) {
                if let Err(at) = group.binary_search(&d) {
                    group.insert(at, d);
                    stack.push(d);
                }
            }
        }
        group
    }

    /// The names `object` rests on, as the state writes them.
    #[must_use]
    pub fn names<'a>(&'a self, db: &'a WorldDb, object: usize) -> Vec<&'a str> {
        self.of(object)
            .rests_on
            .iter()
            .map(|t| target_name(db, *t))
            .collect()
    }
}

impl StateHash for LinkTable {
    fn state_hash(&self, hasher: &mut StateHasher) {
        hasher.add(&self.links.len());
        for (links, known) in self.links.iter().zip(&self.known) {
            let ids: Vec<u32> = links.rests_on.iter().map(|t| t.id()).collect();
            hasher.add(&ids);
            hasher.add(known);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dependents_follow_the_links_and_the_group_is_their_closure() {
        let mut links = LinkTable::new(5);
        links.set(1, Links::on(ProbeTarget::Object(0)));
        links.set(2, Links::on(ProbeTarget::Object(1)));
        links.set(3, Links::on(ProbeTarget::Structure(0)));
        assert_eq!(links.dependents(0), [1]);
        assert_eq!(links.group_of(&[0], true), vec![0, 1, 2]);
        assert_eq!(links.group_of(&[0], false), vec![0]);
        assert_eq!(links.group_of(&[3, 1], true), vec![1, 2, 3]);
        assert!(links.depends_on(2, 0));
        assert!(!links.depends_on(0, 2));
        links.set(2, Links::on(ProbeTarget::Object(3)));
        assert_eq!(links.dependents(1), [] as [usize; 0]);
        assert_eq!(links.dependents(3), [2]);
        links.drop_reference(2, ProbeTarget::Object(3));
        assert!(!links.is_known(2));
        assert!(links.is_known(1));
        assert!(links.dependents(3).is_empty());
    }
}
