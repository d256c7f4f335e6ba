//! Every generated preset loads through the whole pipeline (parse, classes, structure, cells)
//! and keeps its invariants: objects inside cells, every room reachable through portals.

use walkedit_engine::database::{load_generated, Loaded};
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::progress::Silent;

fn load(preset: Preset, seed: u64) -> Loaded {
    let generated = generate(preset, seed);
    let (db, _) = load_generated(&generated, &mut Silent)
        .unwrap_or_else(|e| panic!("{preset} does not load: {e}"));
    // A row per instance statement, then one per part of each articulated instance and one per
    // door leaf; a class per class statement, then one per part and one per leaf.
    let parts = db.instances.iter().filter(|i| i.part.is_some()).count();
    let leaves = db.door_leaves.len();
    assert_eq!(
        db.instances.len(),
        generated.ast.instances.len() + parts + leaves
    );
    let part_classes: usize = db.classes.iter().map(|c| c.parts.len()).sum();
    assert_eq!(
        db.classes.len(),
        generated.ast.classes.len() + part_classes + leaves
    );
    db
}

fn check_rooms_and_cells(preset: Preset, db: &Loaded) {
    let cells = &db.cells;
    // Rooms: indoor cells of storeys with walls (a roof slab on its own is not a room).
    let storeys = &db.scene.ast.storeys;
    let rooms: Vec<usize> = (0..cells.cells.len())
        .filter(|&i| !cells.cells[i].outdoors && !storeys[cells.cells[i].storey].walls.is_empty())
        .collect();
    if rooms.is_empty() {
        // A plan without walls (blockworld): one open floor.
        assert!(
            storeys.iter().all(|s| s.walls.is_empty()),
            "{preset}: no room cells"
        );
        return check_objects(preset, db);
    }
    let reach = cells.reachable_from(walkedit_engine::building::CellId(rooms[0] as u32));
    for &r in &rooms {
        assert!(
            reach[r],
            "{preset}: room {} is not reachable from {}",
            cells.cells[r].name, cells.cells[rooms[0]].name
        );
    }
    check_objects(preset, db);
}

fn check_objects(preset: Preset, db: &Loaded) {
    let cells = &db.cells;
    for instance in &db.instances {
        assert!(
            !instance.cells.is_empty(),
            "{preset}: {} touches no cell",
            instance.name
        );
        assert!(
            instance
                .cells
                .iter()
                .any(|c| !cells.cells[c.0 as usize].outdoors),
            "{preset}: {} is only outdoors",
            instance.name
        );
    }
}

#[test]
fn small_presets_load_with_reachable_rooms_and_objects_in_cells() {
    for preset in [
        Preset::Room,
        Preset::Corner,
        Preset::Stack,
        Preset::Storeys,
        Preset::Ramp,
        Preset::Blockworld,
    ] {
        let db = load(preset, 1);
        assert!(db.warnings.is_empty(), "{preset}: {:?}", db.warnings);
        assert!(
            db.counts().structure_triangles > 0,
            "{preset}: no structure"
        );
        check_rooms_and_cells(preset, &db);
    }
}

#[test]
fn the_storeys_preset_has_an_elevator_platform_and_stairs() {
    let db = load(Preset::Storeys, 1);
    assert_eq!(db.platforms.len(), 1);
    assert!(db.platforms[0].stops.len() >= 2);
    assert!(db
        .structure
        .pieces
        .iter()
        .any(|p| p.name.contains(".stairs")));
}

#[test]
fn the_hall_loads_at_full_size() {
    let db = load(Preset::Hall, 1);
    let counts = db.counts();
    assert!(counts.objects >= 14_000, "{counts:?}");
    assert!(counts.object_triangles >= 2_200_000, "{counts:?}");
    assert!(
        counts.storeys >= 6 && counts.cells >= 300 && counts.portals >= 300,
        "{counts:?}"
    );
    assert_eq!(db.platforms.len(), 2, "two elevators");
    // Its office doors have leaves, three in four open; its desks and file cabinets drawers.
    let leaves = db.door_leaves.len();
    let open = db
        .door_leaves
        .iter()
        .filter(|l| l.value_at(db.instances[l.row].placement) > 45.0)
        .count();
    assert!(leaves >= 300, "{leaves} door leaves");
    assert!(
        open * 5 > leaves * 3 && open < leaves,
        "{open} of {leaves} open"
    );
    for (class, drawers) in [("desk_drawers", 3), ("file_cabinet_drawers", 4)] {
        let c = db.classes.iter().find(|c| c.name == class).expect(class);
        assert_eq!(c.parts.len(), drawers, "{class}");
    }
    let drawer_rows: Vec<_> = db.instances.iter().filter_map(|i| i.part).collect();
    assert!(drawer_rows.len() >= 1000, "{} drawers", drawer_rows.len());
    for p in &drawer_rows {
        let owner = &db.classes[db.instances[p.owner].class];
        assert!(owner.name.ends_with("_drawers"), "{}", owner.name);
    }
    check_rooms_and_cells(Preset::Hall, &db);
}

#[test]
fn a_preset_written_to_disk_loads_like_the_one_in_memory() {
    use walkedit_engine::database::load_path;
    let generated = generate(Preset::Room, 5);
    let dir = std::env::temp_dir().join(format!("walkedit-db-disk-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let root = generated.write_to(&dir).unwrap();
    let (disk, _) = load_path(&root, &mut Silent).unwrap_or_else(|e| panic!("{e}"));
    let (memory, _) = load_generated(&generated, &mut Silent).unwrap();
    assert_eq!(disk.counts(), memory.counts());
    for (a, b) in disk.classes.iter().zip(&memory.classes) {
        assert_eq!(a.name, b.name);
        assert_eq!(
            a.mesh.triangle_count(),
            b.mesh.triangle_count(),
            "{}",
            a.name
        );
        // OBJ text round-trips floats to within print precision; Y-up models are turned back.
        assert!(
            (a.bounds.min - b.bounds.min).abs().max_element() < 1e-5,
            "{}",
            a.name
        );
        assert!(
            (a.bounds.max - b.bounds.max).abs().max_element() < 1e-5,
            "{}",
            a.name
        );
    }
    for (a, b) in disk.instances.iter().zip(&memory.instances) {
        assert_eq!(
            (&a.name, a.class, a.placement),
            (&b.name, b.class, b.placement)
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn probes_find_objects_structure_and_what_objects_rest_on() {
    use walkedit_engine::database::ProbeTarget;
    use walkedit_engine::geom::Ray;
    let db = load(Preset::Room, 1);
    let none = |_: u32| false;
    // Gravity objects rest on their support: a ray down from 1 cm above the centre of their
    // bottom, ignoring the object itself, meets the support after 1 cm.
    let mut checked = 0;
    for (n, instance) in db.instances.iter().enumerate() {
        let class = &db.classes[instance.class];
        let rests = class
            .behavior
            .as_ref()
            .is_some_and(|b| b.associations.iter().any(|a| a == "pseudo-gravity"));
        if !rests {
            continue;
        }
        let from = instance
            .bounds
            .center()
            .with_z(instance.bounds.min.z + 0.01);
        let me = ProbeTarget::Object(n).id();
        let hit = db
            .spatial
            .first_hit(&Ray::new(from, -glam::Vec3::Z), 10.0, &|id| id == me);
        let hit = hit.unwrap_or_else(|| panic!("nothing below {}", instance.name));
        assert!(
            (hit.t - 0.01).abs() < 2e-3,
            "{} floats {} m above its support",
            instance.name,
            hit.t - 0.01
        );
        checked += 1;
    }
    assert!(checked > 10, "only {checked} gravity objects");
    // Down from the middle of the ceiling height onto a floor point with nothing on it hits the
    // slab, a structure piece named after its storey.
    let room = db.cells.cells.iter().find(|c| !c.outdoors).unwrap();
    let floor = room.bounds.min.z;
    let mut found_slab = false;
    for [a, b, c] in &room.triangles {
        let p = ((*a + *b + *c) / 3.0).extend(floor + 1.0);
        let hit = db
            .spatial
            .first_hit(&Ray::new(p, -glam::Vec3::Z), 5.0, &none)
            .expect("a floor");
        if let ProbeTarget::Structure(piece) = ProbeTarget::from_id(hit.id) {
            let name = &db.structure.pieces[piece].name;
            assert!(name.contains(".slab"), "{name} inside the room at {p}");
            assert!((hit.point.z - floor).abs() < 1e-3);
            found_slab = true;
        }
    }
    assert!(found_slab, "no floor point reached the slab");
}

#[test]
fn a_storey_without_walls_is_open_to_the_sky() {
    let db = load(Preset::Room, 1);
    let storeys = &db.scene.ast.storeys;
    for piece in &db.structure.pieces {
        if piece.name.ends_with(".ceiling") {
            let storey = piece.name.trim_end_matches(".ceiling");
            let s = storeys
                .iter()
                .find(|s| s.name == storey)
                .expect("a ceiling names its storey");
            assert!(
                !s.walls.is_empty(),
                "{} floats over an open storey",
                piece.name
            );
        }
    }
    assert!(
        storeys.iter().any(|s| s.walls.is_empty()),
        "the room preset has a roof deck"
    );
}
