//! `SpatialIndex::overlapping`: the box query that collision-checked dragging asks for the
//! objects in its way agrees with a scan of every instance, and skips disabled (stowed) ones.

use glam::Vec3;
use walkedit_engine::database::{load_generated, ProbeTarget};
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::geom::Aabb;
use walkedit_engine::progress::Silent;

#[test]
fn the_box_query_agrees_with_a_scan() {
    let (mut db, _) = load_generated(&generate(Preset::Room, 1), &mut Silent).expect("room");
    let all = db.structure.bounds().union(
        db.instances
            .iter()
            .fold(Aabb::EMPTY, |b, i| b.union(i.bounds)),
    );
    let mut queries = 0;
    let mut found_any = 0;
    for k in 0..64 {
        let f = |s: u32| ((k * 7 + s * 13) % 17) as f32 / 17.0;
        let c = all.min + (all.max - all.min) * Vec3::new(f(1), f(2), f(3));
        let half = Vec3::new(0.2 + f(4), 0.2 + f(5), 0.1 + f(6));
        let q = Aabb::from_corners(c - half, c + half);
        let objects: Vec<usize> = db
            .spatial
            .overlapping(&q)
            .into_iter()
            .filter_map(|id| match ProbeTarget::from_id(id) {
                ProbeTarget::Object(o) => Some(o),
                _ => None,
            })
            .collect();
        let scan: Vec<usize> = (0..db.instances.len())
            .filter(|&i| db.instances[i].bounds.overlaps(&q, 0.0))
            .collect();
        assert_eq!(objects, scan, "query {q:?}");
        queries += 1;
        found_any += usize::from(!scan.is_empty());
    }
    assert!(
        queries == 64 && found_any > 5,
        "{found_any} queries found objects"
    );
    // A disabled instance is not found.
    let first = db.instances[0].bounds;
    let slot = db.instances[0].slot.expect("indexed");
    db.spatial.set_enabled(slot, false).expect("disable");
    db.spatial.update();
    let ids = db.spatial.overlapping(&first);
    assert!(!ids.contains(&ProbeTarget::Object(0).id()));
}
