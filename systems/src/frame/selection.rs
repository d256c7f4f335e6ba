//! [`Selection`] and [`Hover`]: what is selected, which object is focal, where the selection
//! point is, and what lies under the pointer (thesis §2.3.1).

use glam::Vec3;
use walkedit_ecs::{Entity, StateHash, StateHasher};

/// The selected objects (resource). Shift-click selects one object alone; alt-click toggles
/// one in or out; the last object clicked is the focal object, and the selection point (the
/// octahedron) is where the focal object was grasped.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Selection {
    /// Selected objects, in the order they were clicked.
    pub objects: Vec<Entity>,
    /// The focal object: the last one clicked that is still selected.
    pub focal: Option<Entity>,
    /// The selection point: where the focal object was grasped.
    pub point: Option<Vec3>,
    /// Where each object of [`Self::objects`] was grasped, in the same order (the focal one's
    /// is [`Self::point`]); the point of an object that becomes focal again.
    pub grasps: Vec<Vec3>,
}

impl Selection {
    /// Whether `object` is selected.
    #[must_use]
    pub fn contains(&self, object: Entity) -> bool {
        self.objects.contains(&object)
    }

    /// Nothing selected.
    pub fn clear(&mut self) {
        *self = Self::default();
    }

    /// Selects `object` alone, grasped at `point` (shift-click).
    pub fn select_only(&mut self, object: Entity, point: Vec3) {
        self.objects = vec![object];
        self.grasps = vec![point];
        self.focal = Some(object);
        self.point = Some(point);
    }

    /// Toggles `object` (alt-click at `point`): added, it becomes focal, grasped at `point`;
    /// removed, the focal object is the last one still selected if it was the one removed.
    pub fn toggle(&mut self, object: Entity, point: Vec3) {
        if let Some(at) = self.objects.iter().position(|&o| o == object) {
            self.objects.remove(at);
            if at < self.grasps.len() {
                self.grasps.remove(at);
            }
            if self.focal == Some(object) {
                self.focal = self.objects.last().copied();
                self.point = self.focal.and(self.grasps.last().copied());
            }
        } else {
            self.objects.push(object);
            self.grasps.push(point);
            self.focal = Some(object);
            self.point = Some(point);
        }
    }

    /// Makes `object` (already selected) the focal object, grasped at `point`.
    pub fn focus(&mut self, object: Entity, point: Vec3) {
        if self.contains(object) {
            self.focal = Some(object);
            self.regrasp(point);
        }
    }

    /// Moves the selection point of the focal object to `point` (it moved with the object).
    pub fn regrasp(&mut self, point: Vec3) {
        let Some(focal) = self.focal else {
            return;
        };
        self.point = Some(point);
        if let Some(at) = self.objects.iter().position(|&o| o == focal) {
            if let Some(g) = self.grasps.get_mut(at) {
                *g = point;
            }
        }
    }

    /// Replaces each selected object by what `holder` gives (a part by what it hangs on, for
    /// `selection.whole`), keeping the grasps; an object named twice is kept once, where first
    /// met. True when anything changed.
    pub fn step_up(&mut self, holder: impl Fn(Entity) -> Entity) -> bool {
        let before = self.clone();
        let mut objects: Vec<Entity> = Vec::with_capacity(self.objects.len());
        let mut grasps = Vec::with_capacity(self.grasps.len());
        for (k, &o) in self.objects.iter().enumerate() {
            let up = holder(o);
            if !objects.contains(&up) {
                objects.push(up);
                grasps.extend(self.grasps.get(k).copied());
            }
        }
        self.objects = objects;
        self.grasps = grasps;
        self.focal = self.focal.map(&holder);
        *self != before
    }

    /// Drops every object for which `exists` is false (despawned, or no object).
    pub fn retain_existing(&mut self, exists: impl Fn(Entity) -> bool) {
        if self.objects.iter().all(|&o| exists(o)) && self.focal.is_none_or(&exists) {
            return;
        }
        let keep: Vec<bool> = self.objects.iter().map(|&o| exists(o)).collect();
        let mut i = 0;
        self.grasps.retain(|_| {
            i += 1;
            keep.get(i - 1).copied().unwrap_or(false)
        });
        self.objects.retain(|&o| exists(o));
        if self
            .focal
            .is_some_and(|f| !exists(f) || !self.objects.contains(&f))
        {
            self.focal = self.objects.last().copied();
            self.point = self.focal.and(self.grasps.last().copied());
        }
    }
}

impl StateHash for Selection {
    fn state_hash(&self, hasher: &mut StateHasher) {
        hasher.add(&self.objects);
        hasher.add(&self.focal);
        hasher.add(&self.point.map(|p| p.to_array()));
        let grasps: Vec<[f32; 3]> = self.grasps.iter().map(|p| p.to_array()).collect();
        hasher.add(&grasps);
    }
}

/// The object under the pointer, as a shift-click would pick it now (resource). The frame
/// shows its box only while shift or alt is held; the status line names it always.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Hover(pub Option<Entity>);

impl StateHash for Hover {
    fn state_hash(&self, hasher: &mut StateHasher) {
        hasher.add(&self.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A stand-in object entity `n`.
    fn e(n: u32) -> Entity {
        Entity::from_bits((1 << 32) | u64::from(n)).expect("a valid handle")
    }

    #[test]
    fn toggling_keeps_the_focal_object_and_point_with_the_last_clicked() {
        let mut s = Selection::default();
        s.select_only(e(3), Vec3::X);
        s.toggle(e(5), Vec3::Y);
        assert_eq!(
            (s.objects.clone(), s.focal, s.point),
            (vec![e(3), e(5)], Some(e(5)), Some(Vec3::Y))
        );
        s.toggle(e(5), Vec3::Z);
        assert_eq!(
            (s.objects.clone(), s.focal, s.point),
            (vec![e(3)], Some(e(3)), Some(Vec3::X))
        );
        s.toggle(e(3), Vec3::Z);
        assert_eq!(s, Selection::default());
        s.select_only(e(9), Vec3::ONE);
        s.toggle(e(2), Vec3::Z);
        s.retain_existing(|o| o.index() < 5);
        assert_eq!(
            (s.objects.clone(), s.focal, s.grasps.clone()),
            (vec![e(2)], Some(e(2)), vec![Vec3::Z])
        );
    }
}
