//! Live structure editing in the world database (thesis §5.1): a storey's plan is replaced
//! and everything built from it follows — the storey's structure and cells
//! ([`crate::building::rebuild_storey`]), the spatial index entries of its walls, the convex
//! pieces, the door leaves' portals — so that probes, collision, visibility and the renderer
//! see the edited building at once.
//!
//! # Design
//! Only what changed is redone. A wall whose mesh came out the same keeps its BVH and its
//! convex pieces and is only renumbered; the other storeys' pieces are renumbered where the
//! storey's wall count changed. The objects are not the database's: the caller re-files them
//! in the cells ([`StoreyRebuild::cells`]) and rebuilds the visibility index. Every edit bumps
//! [`WorldDb::structure_epoch`], which the renderer compares to decide when to take the new
//! structure meshes.

use std::time::Instant;

use glam::Affine3A;

use super::{door_leaf, ProbeTarget, WorldDb};
use crate::building::plan::Storey;
use crate::building::{rebuild_storey, PlanError, StoreyRebuild};
use crate::physics::structure::ConvexStructure;

impl WorldDb {
    /// Replaces storey `storey`'s plan by `plan` and rebuilds what depends on it. On error (a
    /// plan that would not load, with the loader's message) nothing changes.
    ///
    /// # Errors
    /// The first statement of the edited plan that cannot be built.
    pub fn restructure(&mut self, storey: usize, plan: Storey) -> Result<StoreyRebuild, PlanError> {
        let Some(slot) = self.scene.ast.storeys.get_mut(storey) else {
            return Err(PlanError::no_storey(storey));
        };
        let old_plan = std::mem::replace(slot, plan);
        let rebuilt = rebuild_storey(
            &self.scene.ast.storeys,
            storey,
            &mut self.structure,
            &mut self.cells,
            &mut self.platforms,
        );
        let rebuild = match rebuilt {
            Ok(r) => r,
            Err(e) => {
                self.scene.ast.storeys[storey] = old_plan;
                return Err(e);
            }
        };
        let mut stages = Vec::new();
        let mut clock = Instant::now();
        let mut lap = |stages: &mut Vec<(&'static str, f64)>, name| {
            stages.push((name, clock.elapsed().as_secs_f64()));
            clock = Instant::now();
        };
        // An old wall is kept (renumbered) when a new wall of its name has the same mesh.
        let kept: Vec<Option<usize>> = rebuild
            .old_walls
            .clone()
            .map(|i| {
                let old = &rebuild.replaced[i - rebuild.old_walls.start];
                rebuild.new_walls.clone().find(|&j| {
                    let new = &self.structure.pieces[j];
                    new.name == old.name && new.mesh == old.mesh
                })
            })
            .collect();
        let now = |i: usize| -> Option<usize> {
            rebuild
                .piece(i)
                .or_else(|| kept[i - rebuild.old_walls.start])
        };
        let mut fresh: Vec<bool> = vec![true; rebuild.new_walls.len()];
        for j in kept.iter().flatten() {
            fresh[j - rebuild.new_walls.start] = false;
        }
        let structure_slots: Vec<_> = self
            .spatial
            .slots()
            .filter_map(|slot| match ProbeTarget::from_id(self.spatial.id(slot)?) {
                ProbeTarget::Structure(i) => Some((slot, i)),
                _ => None,
            })
            .collect();
        // Old walls that were not kept hand their slots to the new walls of their names (a
        // refit); the rest are removed, or added.
        let mut spare: Vec<(crate::spatial::InstanceSlot, String)> = Vec::new();
        for (slot, i) in structure_slots {
            let result = match now(i) {
                Some(j) if j == i => Ok(()),
                Some(j) => self.spatial.set_id(slot, ProbeTarget::Structure(j).id()),
                None => {
                    spare.push((
                        slot,
                        rebuild.replaced[i - rebuild.old_walls.start].name.clone(),
                    ));
                    Ok(())
                }
            };
            debug_assert!(result.is_ok(), "a live structure slot: {result:?}");
        }
        for (k, j) in rebuild.new_walls.clone().enumerate() {
            if !fresh[k] {
                continue;
            }
            let piece = &self.structure.pieces[j];
            let id = ProbeTarget::Structure(j).id();
            // A wall mesh is finite and whole triangles (the plan's checks bound every
            // coordinate), so the index takes it.
            match spare.iter().position(|(_, name)| *name == piece.name) {
                Some(at) => {
                    let (slot, _) = spare.swap_remove(at);
                    let _ = self.spatial.reshape(slot, &piece.mesh);
                    let _ = self.spatial.set_id(slot, id);
                }
                None => {
                    if let Ok(class) = self.spatial.add_live_class(&piece.mesh) {
                        let _ = self.spatial.add_instance(id, class, Affine3A::IDENTITY);
                    }
                }
            }
        }
        for (slot, _) in spare {
            let _ = self.spatial.remove_instance(slot);
        }
        self.spatial.update();
        lap(&mut stages, "spatial index");
        let mut added = Vec::new();
        for (k, j) in rebuild.new_walls.clone().enumerate() {
            if fresh[k] {
                added.extend(ConvexStructure::piece_solids(
                    j,
                    &self.structure.pieces[j].mesh,
                ));
            }
        }
        self.convex_structure.replace_pieces(now, added);
        lap(&mut stages, "convex prisms");
        for leaf in &mut self.door_leaves {
            leaf.portals = door_leaf::portals_of(&self.cells, leaf.at);
            if let Some(k) = self.scene.ast.storeys[leaf.storey]
                .openings
                .iter()
                .position(|o| o.at == leaf.at)
            {
                leaf.opening = k;
            }
        }
        self.structure_epoch += 1;
        let mut rebuild = rebuild;
        rebuild.stages.extend(stages);
        Ok(rebuild)
    }
}
