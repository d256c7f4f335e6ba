//! Warp (thesis §3.2.6: select, warp, fine-tune): the focal object jumps to the surface under
//! the cursor — its bounds set against the surface, centred on the point hit and out along the
//! face's normal — and its association chain runs from there with the bounds centre as the
//! selection point. Ctrl-click and the knapsack's paste both warp.

use glam::Affine3A;
use walkedit_ecs::Entity;
use walkedit_engine::geom::Ray;

use super::{run_chain, Adp, Links, Probe, Registry};

/// How far off the surface (metres) the bounds are set before the chain runs.
const CLEARANCE: f32 = 1e-3;

/// The motion that warps `focal` to the surface `ray` meets (the `probe` blind to its group)
/// and the links its `chain` then finds; `None` when the ray meets nothing.
#[must_use]
pub fn warp(
    registry: &Registry,
    chain: &[String],
    focal: Entity,
    probe: &Probe,
    ray: &Ray,
) -> Option<(Affine3A, Links)> {
    let hit = probe.under_cursor(ray)?;
    let objects = probe.objects();
    let bounds = objects.bounds(focal)?;
    let size = bounds.size();
    let n = hit.normal;
    let out = 0.5 * (n.x.abs() * size.x + n.y.abs() * size.y + n.z.abs() * size.z);
    let target = hit.point + n * (out + CLEARANCE);
    let mut adp = Adp::new(
        focal,
        objects.placement(focal)?,
        objects.class(focal)?.bounds,
        bounds.center(),
        objects.cells(focal).to_vec(),
    );
    adp.translate(target - bounds.center());
    let links = run_chain(registry, chain, &mut adp, probe, &mut Vec::new());
    Some((adp.motion(), links))
}
