//! Entity-valued components: components that name other entities (association links).
//!
//! A link is a plain [`Entity`] handle stored in a component. Because a handle carries the
//! generation of its slot, a link whose target was despawned never resolves to whatever is
//! spawned into that slot later: [`World::contains`] is false for it and
//! [`World::stale_refs`] reports it.

use crate::component::Component;
use crate::entity::Entity;
use crate::world::World;

/// A component holding handles to other entities.
pub trait EntityRefs: Component {
    /// Calls `f` with every entity this component names.
    fn for_each_ref(&self, f: &mut dyn FnMut(Entity));
}

impl World {
    /// Every `(holder, target)` pair where a `T` on `holder` names a dead `target`, in slot
    /// order of the holders.
    #[must_use]
    pub fn stale_refs<T: EntityRefs>(&self) -> Vec<(Entity, Entity)> {
        let mut stale = Vec::new();
        let mut holders: Vec<(Entity, &T)> = self.query_ref::<(Entity, &T)>().collect();
        holders.sort_unstable_by_key(|(e, _)| e.index());
        for (holder, refs) in holders {
            refs.for_each_ref(&mut |target| {
                if !self.contains(target) {
                    stale.push((holder, target));
                }
            });
        }
        stale
    }
}
