//! [`LinkTable`]: every object's association links (DESIGN §4 `Links`; thesis §3.2.3, §3.2.5) —
//! what it rests on, as the last manipulation's chain found it. Dependents are the reverse
//! lookup; the moving group of a manipulation is the selection and, with grouping on, every
//! object that rests on it, directly or through others.

use walkedit_ecs::{StateHash, StateHasher};
use walkedit_engine::database::{ProbeTarget, WorldDb};
use walkedit_systems::association::{target_name, Links};

/// Each object's links (resource), indexed like `WorldDb::instances`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct LinkTable(pub Vec<Links>);

impl LinkTable {
    /// No object rests on anything yet.
    #[must_use]
    pub fn new(objects: usize) -> Self {
        Self(vec![Links::none(); objects])
    }

    /// The links of `object` (none for an unknown index).
    #[must_use]
    pub fn of(&self, object: usize) -> &Links {
        static NONE: Links = Links {
            rests_on: Vec::new(),
        };
        self.0.get(object).unwrap_or(&NONE)
    }

    /// Replaces the links of `object`.
    pub fn set(&mut self, object: usize, links: Links) {
        if self.0.len() <= object {
            self.0.resize(object + 1, Links::none());
        }
        self.0[object] = links;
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

    /// The moving group of `selection`: the selected objects and, when `grouping` is on, every
    /// object resting on one of the group (transitively); ascending.
    #[must_use]
    pub fn group_of(&self, selection: &[usize], grouping: bool) -> Vec<usize> {
        let mut group: Vec<usize> = selection.to_vec();
        group.sort_unstable();
        group.dedup();
        if !grouping {
            return group;
        }
        loop {
            let before = group.len();
            for (object, links) in self.0.iter().enumerate() {
                if group.binary_search(&object).is_ok() {
                    continue;
                }
                let rests_on_group = links
                    .rests_on
                    .iter()
                    .any(|t| matches!(t, ProbeTarget::Object(o) if group.binary_search(o).is_ok()));
                if rests_on_group {
                    let at = group.binary_search(&object).unwrap_err();
                    group.insert(at, object);
                }
            }
            if group.len() == before {
                return group;
            }
        }
    }
}

impl StateHash for LinkTable {
    fn state_hash(&self, hasher: &mut StateHasher) {
        hasher.add(&self.0.len());
        for links in &self.0 {
            let ids: Vec<u32> = links.rests_on.iter().map(|t| t.id()).collect();
            hasher.add(&ids);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_group_gathers_what_rests_on_the_selection_transitively() {
        let mut links = LinkTable::new(5);
        links.set(1, Links::on(ProbeTarget::Object(0)));
        links.set(2, Links::on(ProbeTarget::Object(1)));
        links.set(3, Links::on(ProbeTarget::Structure(0)));
        assert_eq!(links.group_of(&[0], true), vec![0, 1, 2]);
        assert_eq!(links.group_of(&[0], false), vec![0]);
        assert_eq!(links.group_of(&[3, 1], true), vec![1, 2, 3]);
    }
}
