//! Determinism and size: the same seed gives the same scene, another seed another one, and
//! the hall has Soda Hall's scale (thesis §2.2: 14 thousand objects, 2.2 million polygons).

use std::collections::BTreeSet;

use walkedit_engine::generate::{ceiling, generate, Preset, SLAB_THICKNESS};

#[test]
fn the_same_seed_gives_the_same_scene() {
    for preset in Preset::ALL {
        let a = generate(preset, 42);
        let b = generate(preset, 42);
        assert_eq!(a.files, b.files, "{preset}");
        assert_eq!(a.ast, b.ast, "{preset}");
        assert_eq!(a.meshes, b.meshes, "{preset}");
        let c = generate(preset, 43);
        assert_ne!(
            a.files, c.files,
            "{preset}: seeds 42 and 43 gave the same files"
        );
    }
}

#[test]
fn the_hall_is_soda_hall_sized() {
    let g = generate(Preset::Hall, 1);
    let classes: BTreeSet<&str> = g.ast.classes.iter().map(|c| c.name.as_str()).collect();
    let mut names = BTreeSet::new();
    let mut triangles = 0usize;
    for i in &g.ast.instances {
        assert!(
            classes.contains(i.class.as_str()),
            "{} names unknown class {}",
            i.name,
            i.class
        );
        assert!(names.insert(i.name.as_str()), "{} is not unique", i.name);
        triangles += g
            .mesh(&i.class)
            .expect("hall classes are meshes")
            .triangle_count();
    }
    assert!(
        g.ast.instances.len() >= 14_000,
        "{} instances",
        g.ast.instances.len()
    );
    assert!(triangles >= 2_200_000, "{triangles} triangles");
    // Every class has a behaviour, every mesh class a mesh.
    for c in &g.ast.classes {
        assert!(
            g.ast.behaviors.iter().any(|b| b.class == c.name),
            "{} has no behave line",
            c.name
        );
        assert!(g.mesh(&c.name).is_some());
    }
    for kind in [
        "desk_drawers",
        "chair",
        "monitor",
        "keyboard",
        "cup",
        "bookcase",
        "file_cabinet_drawers",
        "whiteboard",
        "ceiling_light",
        "plant",
        "trash_can",
        "sofa",
        "piano",
    ] {
        assert!(g.ast.instances.iter().any(|i| i.class == kind), "no {kind}");
    }
}

#[test]
fn the_hall_has_storeys_stairs_and_elevators() {
    let g = generate(Preset::Hall, 1);
    let storeys = &g.ast.storeys;
    let floors: Vec<_> = storeys.iter().filter(|s| !s.walls.is_empty()).collect();
    assert!(floors.len() >= 6);
    let stops: Vec<f32> = floors.iter().map(|s| s.z).collect();
    let elevators: Vec<_> = storeys.iter().flat_map(|s| &s.elevators).collect();
    assert_eq!(elevators.len(), 2);
    for e in &elevators {
        assert_eq!(e.stops, stops, "{} stops on every storey", e.name);
    }
    for (k, s) in floors.iter().enumerate() {
        let doors = s
            .openings
            .iter()
            .filter(|o| {
                matches!(
                    o.kind,
                    walkedit_engine::building::plan::OpeningKind::Door { .. }
                )
            })
            .count();
        assert!(doors >= 50, "{}: {doors} doors", s.name);
        assert!(s.openings.len() > doors, "{} has windows", s.name);
        if k + 1 < floors.len() {
            assert_eq!(s.stairs.len(), 2, "{}", s.name);
            let above = storeys[k + 1].clone();
            for st in &s.stairs {
                assert!(
                    above
                        .holes
                        .iter()
                        .any(|h| h.min == st.rect.min && h.max == st.rect.max),
                    "no hole above the stairs of {}",
                    s.name
                );
            }
        }
    }
    let roof = storeys.last().unwrap();
    assert!(
        roof.walls.is_empty() && roof.slabs.len() == 1,
        "a roof slab closes the top"
    );
    assert_eq!(ceiling(3.6, 3.6), 3.6 + 3.6 - SLAB_THICKNESS);
}
