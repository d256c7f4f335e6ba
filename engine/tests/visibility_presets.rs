//! The portal walk on generated buildings: conservative (every object and structure piece a
//! pixel ray hits is in the visible set), a subset of frustum culling, deterministic, and on
//! `hall` a small fraction of frustum culling's triangles along the scripted walk.

use std::sync::OnceLock;
use walkedit_engine::generate::rng::Rng;

use glam::{Vec2, Vec4};
use walkedit_engine::database::{load_generated, Loaded, ProbeTarget};
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::geom::Ray;
use walkedit_engine::progress::Silent;
use walkedit_engine::spatial::exclude_none;
use walkedit_engine::view::Camera;
use walkedit_engine::visibility::{walk_path, Fallback, Visibility, VisibleSet};

const ASPECT: f32 = 16.0 / 9.0;
/// Pixel rays per camera: a grid of this many columns and rows.
const GRID: (u32, u32) = (40, 24);

fn load(preset: Preset) -> Loaded {
    load_generated(&generate(preset, 1), &mut Silent)
        .unwrap_or_else(|e| panic!("{preset} does not load: {e}"))
        .0
}

fn hall() -> &'static Loaded {
    static HALL: OnceLock<Loaded> = OnceLock::new();
    HALL.get_or_init(|| load(Preset::Hall))
}

/// `n` random cameras in random room cells of `db`: a random point of a random plan triangle,
/// 0.3–2.6 m above the floor, random yaw, pitch within ±45°.
fn random_cameras(db: &Loaded, n: usize, seed: u64) -> Vec<Camera> {
    let rooms: Vec<usize> = (0..db.cells.cells.len())
        .filter(|&c| !db.cells.cells[c].outdoors && !db.cells.cells[c].triangles.is_empty())
        .collect();
    let mut rng = Rng::new(seed);
    (0..n)
        .map(|_| {
            let cell = &db.cells.cells[rooms[rng.index(rooms.len())]];
            let t = cell.triangles[rng.index(cell.triangles.len())];
            let (mut u, mut v) = (rng.unit(), rng.unit());
            if u + v > 1.0 {
                (u, v) = (1.0 - u, 1.0 - v);
            }
            let p: Vec2 = t[0] + (t[1] - t[0]) * u + (t[2] - t[0]) * v;
            let z = cell.bounds.min.z + 0.3 + 2.3 * rng.unit();
            Camera::new(p.extend(z), 360.0 * rng.unit(), -45.0 + 90.0 * rng.unit())
        })
        .collect()
}

/// What the pixel rays of `camera` hit first.
fn ray_hits(db: &Loaded, camera: &Camera) -> Vec<ProbeTarget> {
    let inverse = camera.view_projection(ASPECT).inverse();
    let mut hits = Vec::new();
    for y in 0..GRID.1 {
        for x in 0..GRID.0 {
            let ndc_x = (x as f32 + 0.5) / GRID.0 as f32 * 2.0 - 1.0;
            let ndc_y = (y as f32 + 0.5) / GRID.1 as f32 * 2.0 - 1.0;
            let far = inverse * Vec4::new(ndc_x, ndc_y, 0.5, 1.0);
            let ray = Ray::new(camera.eye, far.truncate() / far.w - camera.eye);
            if let Some(hit) = db.spatial.first_hit(&ray, f32::MAX, &exclude_none) {
                hits.push(ProbeTarget::from_id(hit.id));
            }
        }
    }
    hits
}

/// Checks every camera: all ray hits are in the portal set, the portal set is in the
/// frustum set, and a second computation gives the same set. Returns (cameras that walked
/// portals, hits checked).
fn check_conservative(db: &Loaded, cameras: &[Camera], what: &str) -> (usize, usize) {
    let vis = Visibility::new(db, &db.instances);
    let (mut set, mut again, mut frustum) =
        (VisibleSet::new(), VisibleSet::new(), VisibleSet::new());
    let (mut walked, mut checked) = (0, 0);
    for (k, camera) in cameras.iter().enumerate() {
        let stats = vis.compute(db, camera, ASPECT, &mut set);
        if stats.fallback.is_none() {
            walked += 1;
        }
        assert_ne!(stats.fallback, Some(Fallback::TraversalBound), "{what} {k}");
        for target in ray_hits(db, camera) {
            match target {
                ProbeTarget::Object(i) => assert!(
                    set.instances.binary_search(&(i as u32)).is_ok(),
                    "{what} camera {k} {camera:?}: object {} ({i}) is hit by a pixel ray but \
                     not in the visible set ({stats:?})",
                    db.instances[i].name
                ),
                ProbeTarget::Structure(p) => assert!(
                    set.pieces.binary_search(&(p as u32)).is_ok(),
                    "{what} camera {k} {camera:?}: piece {} is hit but not visible ({stats:?})",
                    db.structure.pieces[p].name
                ),
                ProbeTarget::Platform(_) => continue,
            }
            checked += 1;
        }
        vis.compute(db, camera, ASPECT, &mut again);
        assert_eq!(set.instances, again.instances, "{what} {k}: deterministic");
        assert_eq!(set.pieces, again.pieces);
        assert_eq!(set.portals, again.portals);
        vis.compute_frustum_only(db, camera, ASPECT, &mut frustum);
        assert!(
            set.instances
                .iter()
                .all(|i| frustum.instances.binary_search(i).is_ok()),
            "{what} {k}: portal set not within the frustum set"
        );
        assert!(set
            .pieces
            .iter()
            .all(|p| frustum.pieces.binary_search(p).is_ok()));
    }
    (walked, checked)
}

#[test]
fn storeys_portal_culling_hides_nothing_a_ray_hits() {
    let db = load(Preset::Storeys);
    let mut cameras = walk_path(&db, 0, 120);
    cameras.extend(walk_path(&db, 1, 60));
    cameras.extend(random_cameras(&db, 150, 7));
    let (walked, checked) = check_conservative(&db, &cameras, "storeys");
    println!(
        "storeys: {} cameras ({walked} walked portals), {checked} hits checked",
        cameras.len()
    );
    assert!(
        walked * 4 >= cameras.len() * 3,
        "most cameras walk portals: {walked}"
    );
    assert!(checked > 10_000);
}

#[test]
fn small_presets_portal_culling_hides_nothing_a_ray_hits() {
    for preset in [
        Preset::Room,
        Preset::Corner,
        Preset::Stack,
        Preset::Ramp,
        Preset::Blockworld,
    ] {
        let db = load(preset);
        let mut cameras = walk_path(&db, 0, 60);
        assert_eq!(cameras.len(), 60, "{preset}: a walk (or a turn in place)");
        cameras.extend(random_cameras(&db, 60, 3));
        let (walked, checked) = check_conservative(&db, &cameras, preset.name());
        println!(
            "{preset}: {} cameras ({walked} walked portals), {checked} hits checked",
            cameras.len()
        );
        assert!(
            walked * 2 >= cameras.len(),
            "{preset}: most cameras walk portals: {walked}"
        );
    }
}

#[test]
fn hall_portal_culling_hides_nothing_a_ray_hits() {
    let db = hall();
    let mut cameras: Vec<Camera> = walk_path(db, 1, 600).into_iter().step_by(6).collect();
    cameras.extend(walk_path(db, 4, 300).into_iter().step_by(10));
    cameras.extend(random_cameras(db, 60, 11));
    let (walked, checked) = check_conservative(db, &cameras, "hall");
    println!(
        "hall: {} cameras ({walked} walked portals), {checked} hits checked",
        cameras.len()
    );
    assert!(
        walked * 4 >= cameras.len() * 3,
        "most cameras walk portals: {walked}"
    );
}

#[test]
fn walk_path_eyes_are_in_rooms_and_step_through_doors() {
    let storeys = load(Preset::Storeys);
    for (db, storey, rooms) in [(&storeys, 0usize, 2usize), (hall(), 1, 12), (hall(), 0, 12)] {
        let path = walk_path(db, storey, 800);
        assert_eq!(path.len(), 800);
        let floor = db.scene.ast.storeys[storey].z;
        let mut cells = Vec::new();
        for (k, camera) in path.iter().enumerate() {
            let cell = db
                .cells
                .cell_at(camera.eye)
                .unwrap_or_else(|| panic!("{k}: in no cell"));
            let c = &db.cells.cells[cell.index()];
            assert!(!c.outdoors, "{k} {:?}: outdoors", camera.eye);
            assert_eq!(c.storey, storey);
            assert!((camera.eye.z - floor - 1.6).abs() < 1e-4);
            if k > 0 {
                let step = camera.eye.distance(path[k - 1].eye);
                assert!(step <= 0.25 + 1e-3, "{k}: step {step}");
            }
            cells.push(cell);
        }
        cells.sort_unstable();
        cells.dedup();
        println!("storey {storey}: the walk passes {} rooms", cells.len());
        assert!(cells.len() >= rooms, "the walk visits rooms: {cells:?}");
        // Deterministic.
        assert_eq!(walk_path(db, storey, 800), path);
    }
    assert!(walk_path(hall(), 99, 10).is_empty());
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

#[test]
fn hall_walk_draws_a_fraction_of_the_frustum_triangles() {
    let db = hall();
    let vis = Visibility::new(db, &db.instances);
    let (mut portal, mut frustum) = (VisibleSet::new(), VisibleSet::new());
    let path = walk_path(db, 1, 1200);
    let mut ratios = Vec::new();
    let (mut portal_tris, mut frustum_tris) = (Vec::new(), Vec::new());
    let mut cells = Vec::new();
    for camera in &path {
        let stats = vis.compute(db, camera, ASPECT, &mut portal);
        assert_eq!(stats.fallback, None, "{camera:?}");
        vis.compute_frustum_only(db, camera, ASPECT, &mut frustum);
        let (p, f) = (
            portal.triangles(db, &db.instances),
            frustum.triangles(db, &db.instances),
        );
        assert!(p <= f);
        ratios.push(p as f64 / f.max(1) as f64);
        portal_tris.push(p as f64);
        frustum_tris.push(f as f64);
        cells.push(stats.cells_visited as f64);
    }
    let ratio = median(ratios.clone());
    println!(
        "hall walk (storey 1, {} cameras): median triangles portal {:.0}, frustum-only {:.0}; \
         median ratio {ratio:.4} (1/{:.1}); worst ratio {:.3}; median cells seen {:.0}",
        path.len(),
        median(portal_tris),
        median(frustum_tris),
        1.0 / ratio,
        ratios.iter().copied().fold(0.0, f64::max),
        median(cells),
    );
    assert!(ratio <= 0.1, "median ratio {ratio}");
}
