//! The two kinds of procedure of object associations (thesis §3.2.1, DESIGN §5).

use super::{Adp, Links, PointerDrag, Probe, Scratch};

/// Maps 2D pointer motion to a motion of the focal object on an auxiliary manifold.
pub trait Relocation: Send + Sync + 'static {
    /// The stable name (scene `behave` lines, sessions, the behaviour panel).
    fn name(&self) -> &'static str;
    /// Moves `adp` (at the grab pose) to where `pointer` puts it on this relocation's manifold.
    fn relocate(&self, pointer: &PointerDrag, adp: &mut Adp, probe: &Probe, scratch: &mut Scratch);
}

/// Adjusts the motion so the object obeys a behaviour; returns the objects it now rests on.
pub trait Association: Send + Sync + 'static {
    /// The stable name (scene `behave` lines, sessions, the behaviour panel).
    fn name(&self) -> &'static str;
    /// Adds this behaviour's fix-up motion to `adp` and returns the references it aligned to.
    fn associate(&self, adp: &mut Adp, probe: &Probe, scratch: &mut Scratch) -> Links;
}
