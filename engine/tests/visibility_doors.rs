//! Door leaves and the portal walk (thesis §5.3): from the corridor, a closed office door hides
//! the office — the visible set leaves out the office's objects and no pixel ray reaches them —
//! and the opened door shows it.

use std::path::Path;

use glam::{Vec3, Vec4};
use walkedit_engine::database::{load_text, Loaded, ProbeTarget};
use walkedit_engine::geom::Ray;
use walkedit_engine::spatial::exclude_none;
use walkedit_engine::view::Camera;
use walkedit_engine::visibility::{Visibility, VisibleSet};

const ASPECT: f32 = 16.0 / 9.0;
const GRID: (u32, u32) = (192, 108);

/// A corridor (west, x 0..5) and an office (east, x 5..10) joined by a door at y 2.5..3.5 with
/// a leaf hinged at its south end, swinging into the office; a crate in the office in line
/// with the door, and one in the corridor.
fn scene(open: f32) -> Loaded {
    let text = format!(
        "storey ground 0 3
wall 0 0 10 0
wall 10 0 10 6
wall 10 6 0 6
wall 0 6 0 0
wall 5 0 5 6
door 5 2.5 5 3.5 leaf=start swing=right open={open}
slab 0 0 10 6
box crate 0.5 0.5 0.5
instance office_crate crate translate 8 3 0
instance corridor_crate crate translate 2 1 0
"
    );
    let db = load_text(Path::new("/v/doors.walk"), &text).expect("the scene loads");
    assert!(db.warnings.is_empty(), "{:?}", db.warnings);
    db
}

fn row(db: &Loaded, name: &str) -> usize {
    db.row(name).unwrap_or_else(|| panic!("no row {name}"))
}

/// The visible set from `camera` and the object rows its pixel rays hit first.
fn look(db: &Loaded, camera: &Camera) -> (VisibleSet, Vec<usize>) {
    let vis = Visibility::new(db, &db.instances);
    let mut set = VisibleSet::new();
    let stats = vis.compute(db, camera, ASPECT, &mut set);
    assert_eq!(stats.fallback, None, "{stats:?}");
    let inverse = camera.view_projection(ASPECT).inverse();
    let mut hits = Vec::new();
    for y in 0..GRID.1 {
        for x in 0..GRID.0 {
            let ndc_x = (x as f32 + 0.5) / GRID.0 as f32 * 2.0 - 1.0;
            let ndc_y = (y as f32 + 0.5) / GRID.1 as f32 * 2.0 - 1.0;
            let far = inverse * Vec4::new(ndc_x, ndc_y, 0.5, 1.0);
            let ray = Ray::new(camera.eye, far.truncate() / far.w - camera.eye);
            if let Some(hit) = db.spatial.first_hit(&ray, f32::MAX, &exclude_none) {
                if let ProbeTarget::Object(o) = ProbeTarget::from_id(hit.id) {
                    hits.push(o);
                }
            }
        }
    }
    hits.sort_unstable();
    hits.dedup();
    (set, hits)
}

fn seen(set: &VisibleSet, row: usize) -> bool {
    set.instances.binary_search(&(row as u32)).is_ok()
}

#[test]
fn a_closed_door_hides_the_office_and_an_open_one_shows_it() {
    // In the corridor looking east at the door, a little down.
    let camera = Camera::new(Vec3::new(2.5, 3.0, 1.4), 0.0, -8.0);
    let closed = scene(0.0);
    let leaf = row(&closed, "ground.door0");
    assert_eq!(closed.door_leaves.len(), 1);
    assert_eq!(closed.door_leaves[0].row, leaf);
    let (set, hits) = look(&closed, &camera);
    assert!(seen(&set, leaf), "the leaf itself is seen");
    assert!(hits.contains(&leaf), "pixel rays meet the leaf");
    assert!(
        !seen(&set, row(&closed, "office_crate")),
        "the closed door hides the office crate"
    );
    assert!(
        !hits.contains(&row(&closed, "office_crate")),
        "and no pixel ray reaches it"
    );
    for o in &hits {
        assert!(seen(&set, *o), "a hit object ({o}) is in the visible set");
    }
    let opened = scene(90.0);
    let (set, hits) = look(&opened, &camera);
    assert!(
        seen(&set, row(&opened, "office_crate")),
        "the open door shows it"
    );
    assert!(
        hits.contains(&row(&opened, "office_crate")),
        "a ray reaches it"
    );
    for o in &hits {
        assert!(seen(&set, *o), "a hit object ({o}) is in the visible set");
    }
    // Fewer triangles are drawn with the door closed.
    let (closed_set, _) = look(&closed, &camera);
    assert!(
        closed_set.triangles(&closed, &closed.instances)
            < set.triangles(&opened, &opened.instances),
        "closed doors cull"
    );
}

#[test]
fn a_leaf_swings_out_of_its_wall_on_its_side_and_stays_in_its_doorway_when_closed() {
    let closed = scene(0.0);
    let leaf = &closed.instances[row(&closed, "ground.door0")];
    // Closed: in the opening, against the wall's east face (x 5.06..5.1), y 2.5..3.5.
    assert!((leaf.bounds.min.x - 5.06).abs() < 1e-4 && (leaf.bounds.max.x - 5.1).abs() < 1e-4);
    assert!((leaf.bounds.min.y - 2.5).abs() < 1e-4 && (leaf.bounds.max.y - 3.5).abs() < 1e-4);
    let open = scene(90.0);
    let leaf = &open.instances[row(&open, "ground.door0")];
    // Open 90° about its south end: standing east into the office, along the wall.
    assert!(
        leaf.bounds.min.x > 5.09 && leaf.bounds.max.x > 6.0,
        "{:?}",
        leaf.bounds
    );
    assert!(leaf.bounds.max.y < 2.6, "{:?}", leaf.bounds);
    assert_eq!(open.door_leaves[0].value_at(leaf.placement).round(), 90.0);
}
