//! Every preset, for several seeds, passes the placement invariants (everything rests where it
//! belongs, nothing intersects), and the checker does catch each kind of violation.

use glam::Vec3;
use walkedit_engine::generate::invariants::{check, check_ast, Violation};
use walkedit_engine::generate::{generate, Generated, Preset};
use walkedit_engine::scene::{Axis, InstanceDef, TransformOp};

#[test]
fn small_presets_hold_their_invariants() {
    for preset in Preset::ALL.into_iter().filter(|p| *p != Preset::Hall) {
        for seed in [1, 2, 3, 17, 9001, 123_456_789] {
            let g = generate(preset, seed);
            let report = check(&g).unwrap_or_else(|v| panic!("{preset} seed {seed}: {v}"));
            assert_eq!(report.instances, g.ast.instances.len());
            assert!(report.instances > 0, "{preset} has no instances");
            assert!(
                report.on_objects > 0 || preset == Preset::Corner,
                "{preset}: nothing stacked"
            );
        }
    }
}

#[test]
fn the_hall_holds_its_invariants() {
    for seed in [1, 7] {
        let g = generate(Preset::Hall, seed);
        let report = check(&g).unwrap_or_else(|v| panic!("hall seed {seed}: {v}"));
        assert!(
            report.on_walls > 500 && report.on_ceilings > 500 && report.on_objects > 10_000,
            "{report:?}"
        );
        assert!(report.triangles >= 2_200_000);
    }
}

fn moved(g: &Generated, name_part: &str, by: Vec3) -> (Generated, String) {
    let mut g = g.clone();
    let i = g
        .ast
        .instances
        .iter()
        .position(|i| i.name.contains(name_part))
        .expect("such an instance");
    g.ast.instances[i].ops.push(TransformOp::Translate(by));
    let name = g.ast.instances[i].name.clone();
    (g, name)
}

fn unsupported(r: Result<impl std::fmt::Debug, Violation>) -> String {
    match r {
        Err(Violation::Unsupported { instance, .. }) => instance,
        other => panic!("expected an unsupported instance, got {other:?}"),
    }
}

#[test]
fn the_checker_finds_floating_and_detached_objects() {
    let g = generate(Preset::Room, 4);
    for part in ["_cup1", "_desk1", "_book5", "_light1"] {
        let (bad, name) = moved(&g, part, Vec3::new(0.0, 0.0, 0.01));
        assert_eq!(unsupported(check(&bad)), name, "lifting {part}");
    }
    // A picture may slide up its wall, but not 1 cm off it.
    let (up, _) = moved(&g, "_picture1", Vec3::new(0.0, 0.0, 0.01));
    assert!(check(&up).is_ok());
    let i = g
        .ast
        .instances
        .iter()
        .find(|i| i.name.ends_with("_picture1"))
        .unwrap();
    let back = i.placement().transform_vector3(Vec3::NEG_Y);
    let (bad, name) = moved(&g, "_picture1", -back * 0.01);
    assert_eq!(unsupported(check(&bad)), name);
}

#[test]
fn the_checker_finds_objects_in_walls_and_in_each_other() {
    let g = generate(Preset::Room, 4);
    // Push the bookcase 5 cm into the wall behind it.
    let i = g
        .ast
        .instances
        .iter()
        .find(|i| i.name.ends_with("_bookcase1"))
        .unwrap();
    let back = i.placement().transform_vector3(Vec3::NEG_Y);
    let (bad, name) = moved(&g, "_bookcase1", back * 0.05);
    match check(&bad) {
        Err(Violation::InStructure {
            instance, depth, ..
        }) => {
            assert_eq!(instance, name);
            assert!((depth - 0.03).abs() < 1e-3, "{depth}");
        }
        other => panic!("expected a wall violation, got {other:?}"),
    }
    // A second desk where the first one is.
    let mut bad = g.clone();
    let desk = g
        .ast
        .instances
        .iter()
        .find(|i| i.name.ends_with("_desk1"))
        .unwrap();
    bad.ast.instances.push(InstanceDef {
        name: "intruder".into(),
        ..desk.clone()
    });
    match check(&bad) {
        Err(Violation::Overlap { a, b, .. }) => {
            assert!(a == "intruder" || b == "intruder", "{a} {b}")
        }
        other => panic!("expected an overlap, got {other:?}"),
    }
    // Names and classes.
    let mut bad = g.clone();
    bad.ast.instances.push(InstanceDef { ..desk.clone() });
    assert_eq!(
        check(&bad).unwrap_err(),
        Violation::DuplicateName(desk.name.clone())
    );
    let mut bad = g.clone();
    bad.ast.instances[0].class = "nonesuch".into();
    assert!(matches!(check(&bad), Err(Violation::UnknownClass { .. })));
}

#[test]
fn stacked_objects_may_overlap_their_support_but_nothing_else() {
    // Books stand inside the bookcase's bounds: allowed because they rest on it. The same book
    // moved sideways into its neighbour is not.
    let g = generate(Preset::Room, 4);
    let books: Vec<&InstanceDef> = g
        .ast
        .instances
        .iter()
        .filter(|i| i.class.starts_with("book_"))
        .collect();
    assert!(books.len() > 10);
    let r = check_ast(&g.ast, |c| g.mesh(c));
    assert!(r.is_ok(), "{r:?}");
    let lying = |b: &&&InstanceDef| {
        b.ops
            .iter()
            .any(|o| matches!(o, TransformOp::Rotate(Axis::Y, _)))
    };
    // The last book placed stands rightmost on the top shelf; push it into its left neighbour.
    let shelf_book = books
        .iter()
        .rev()
        .find(|b| !lying(b))
        .expect("a book on a shelf");
    let mut bad = g.clone();
    let k = bad
        .ast
        .instances
        .iter()
        .position(|i| i.name == shelf_book.name)
        .unwrap();
    let along = bad.ast.instances[k].placement().transform_vector3(Vec3::X);
    bad.ast.instances[k]
        .ops
        .push(TransformOp::Translate(-along * 0.012));
    match check(&bad) {
        Err(Violation::Overlap { .. }) => {}
        other => panic!("expected an overlap between books, got {other:?}"),
    }
}
