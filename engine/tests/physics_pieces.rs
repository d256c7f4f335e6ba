//! The physical database built at load (thesis §4.2): every class of every generated preset
//! has convex pieces holding its mesh and valid mass properties; the concave piano is split
//! into several pieces; an open OBJ mesh is warned about and taken as its hull, the box.

use std::path::Path;

use walkedit_engine::database::{load_generated, load_text, Class, Loaded};
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::physics::decompose::MAX_PIECES;
use walkedit_engine::physics::mass::piece_mass;
use walkedit_engine::progress::Silent;

/// How far a mesh vertex may lie outside its class's pieces, relative to the class's size.
const TOLERANCE: f32 = 1e-5;

fn check_class(preset: Preset, c: &Class) {
    let o = &c.physics;
    assert!(
        !o.pieces.is_empty() && o.pieces.len() <= MAX_PIECES,
        "{preset} {}: {} pieces",
        c.name,
        o.pieces.len()
    );
    let size = c.bounds.size().max_element().max(1.0);
    for p in &c.mesh.positions {
        let d = o.outside_distance(*p);
        assert!(
            d <= TOLERANCE * size,
            "{preset} {}: vertex {p} is {d} outside its pieces",
            c.name
        );
    }
    assert!(o.mass.is_valid(), "{preset} {}: {:?}", c.name, o.mass);
    let b = o.bounds();
    assert!(
        b.contains(o.mass.centre),
        "{preset} {}: centre of mass {} outside {b:?}",
        c.name,
        o.mass.centre
    );
    for piece in &o.pieces {
        assert_eq!(
            piece.vertices.len() as i64 - piece.edges.len() as i64 + piece.faces.len() as i64,
            2,
            "{preset} {}: a piece is not a polyhedron",
            c.name
        );
    }
}

/// The piano, concave and of many parts, is split into several pieces far tighter than its box.
fn check_piano(db: &Loaded) {
    let piano = db
        .classes
        .iter()
        .find(|c| c.name == "piano")
        .expect("the hall has a piano");
    let pieces = &piano.physics.pieces;
    assert!(pieces.len() >= 4, "{} pieces", pieces.len());
    let hulls: f32 = pieces.iter().map(|p| piece_mass(p).volume).sum();
    let boxed = piano.bounds.volume();
    assert!(hulls < 0.6 * boxed, "pieces {hulls} vs box {boxed}");
}

#[test]
fn every_generated_class_has_pieces_holding_its_mesh_and_a_mass() {
    for preset in Preset::ALL {
        let (db, _) = load_generated(&generate(preset, 1), &mut Silent)
            .unwrap_or_else(|e| panic!("{preset}: {e}"));
        assert!(db.warnings.is_empty(), "{preset}: {:?}", db.warnings);
        for c in &db.classes {
            check_class(preset, c);
        }
        if preset == Preset::Hall {
            check_piano(&db);
        }
    }
}

#[test]
fn primitives_are_one_piece_with_closed_form_mass() {
    let db = load_text(
        Path::new("prims.walk"),
        "box b 2 1 0.5\ncylinder c 0.5 2 sides=32\nwedge w 1 2 1\n",
    )
    .expect("scene loads");
    assert!(db.warnings.is_empty(), "{:?}", db.warnings);
    for c in &db.classes {
        assert_eq!(c.physics.pieces.len(), 1, "{}", c.name);
        assert!(c.physics.mass.is_valid(), "{}", c.name);
    }
    let b = &db.classes[0].physics;
    assert!((b.mass.volume - 1.0).abs() < 1e-5);
    assert!(b
        .mass
        .centre
        .abs_diff_eq(glam::Vec3::new(0.0, 0.0, 0.25), 1e-6));
    assert_eq!(b.pieces[0].faces.len(), 6);
    // The 32-gon prism's area is 32/2·r²·sin(2π/32).
    let c = &db.classes[1].physics;
    let expected = 16.0 * 0.25 * (std::f32::consts::TAU / 32.0).sin() * 2.0;
    assert!((c.mass.volume - expected).abs() < 1e-4, "{}", c.mass.volume);
    assert_eq!(c.pieces[0].faces.len(), 34);
    let w = &db.classes[2].physics;
    assert!((w.mass.volume - 1.0).abs() < 1e-5, "{}", w.mass.volume);
    assert_eq!(w.pieces[0].faces.len(), 5);
}

#[test]
fn an_open_obj_mesh_warns_and_is_taken_as_its_box() {
    let dir = std::env::temp_dir().join(format!("walkedit-physics-open-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    // A unit cube without its top face.
    let obj = "\
v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1
f 1 4 3 2\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8
";
    std::fs::write(dir.join("open.obj"), obj).unwrap();
    let scene = "box ok 1 1 1\nmesh lidless \"open.obj\"\n";
    let db = load_text(&dir.join("open.walk"), scene).expect("scene loads");
    assert_eq!(db.warnings.len(), 1, "{:?}", db.warnings);
    let w = &db.warnings[0];
    assert!(w.contains("open.walk:2:1:"), "{w}");
    assert!(w.contains("open.obj") && w.contains("not closed"), "{w}");
    let c = &db.classes[1];
    assert_eq!(c.physics.pieces.len(), 1);
    let piece = &c.physics.pieces[0];
    assert_eq!((piece.vertices.len(), piece.faces.len()), (8, 6));
    assert_eq!(piece.bounds(), c.bounds);
    assert!((c.physics.mass.volume - 1.0).abs() < 1e-5);
    assert!(c
        .physics
        .mass
        .centre
        .abs_diff_eq(glam::Vec3::splat(0.5), 1e-5));
    let _ = std::fs::remove_dir_all(&dir);
}
