//! Two frames in flight, deletion queues, highlight flags and the selection display modes,
//! on the `room` preset on the machine's Vulkan device (lavapipe on CI).
//!
//! Never skips: without a Vulkan driver the tests fail with a message saying how to install
//! one. Validation (on in debug builds where installed, with synchronization validation)
//! must report no error, also while the renderer and the context are destroyed, and every
//! device-memory allocation must be freed.

mod render_support;

use glam::Vec3;
use render_support::{check_validation, context, room, save, whiteboard};
use walkedit_engine::database::Loaded;
use walkedit_engine::render::{render_offscreen, GpuContext, Image, OffscreenRenderer};
use walkedit_engine::view::{Camera, FrameInput, SelectionDisplay, TRANSPARENT_ALPHA};

/// Frame size of the tests: small, so debug builds stay quick.
const W: u32 = 160;
const H: u32 = 90;

/// Looking east at the middle of the whiteboard, which fills the centre of the frame.
fn facing_the_whiteboard() -> Camera {
    Camera::new(Vec3::new(1.0, 2.5, 1.5), 0.0, 0.0)
}

/// The pixels in a `size`×`size` square around the centre of the frame.
fn centre_square(image: &Image, size: u32) -> Vec<[u8; 4]> {
    let (x0, y0) = (image.width / 2 - size / 2, image.height / 2 - size / 2);
    (y0..y0 + size)
        .flat_map(|y| (x0..x0 + size).map(move |x| (x, y)))
        .map(|(x, y)| image.pixel(x, y))
        .collect()
}

#[test]
fn frames_in_flight_survive_deletions_and_new_classes() {
    let mut db = room();
    let ctx = context();
    let camera = facing_the_whiteboard();
    let mut renderer = OffscreenRenderer::new(&ctx, &db).unwrap();
    assert!(
        ctx.live_allocations() > 0,
        "the renderer's buffers are allocated"
    );
    let input = FrameInput::default();
    // Frames in flight, each deleting an object the frames before it still draw.
    for _ in 0..4 {
        renderer
            .submit_frame(&db, &db.instances, &camera, W, H, &input)
            .unwrap();
        db.instances.remove(0);
    }
    // A new class while two frames are in flight: the shared buffers are rebuilt and the
    // old ones wait in a deletion queue.
    let board = whiteboard(&db);
    let mut class = db.classes[db.instances[board].class].clone();
    class.name = "red-board".to_owned();
    for colour in &mut class.mesh.colors {
        *colour = [0.9, 0.05, 0.05];
    }
    let before = renderer.pending_deletions();
    let new_class = renderer.add_class(&class.mesh).unwrap();
    assert_eq!(new_class, db.classes.len());
    db.classes.push(class);
    assert!(
        renderer.pending_deletions() > before,
        "the replaced buffers wait for the frames in flight"
    );
    // Replace the whiteboard by a red copy of it, of the new class.
    let mut red = db.instances.remove(board);
    red.name = "red-board1".to_owned();
    red.class = new_class;
    db.instances.push(red);
    for _ in 0..2 {
        renderer
            .submit_frame(&db, &db.instances, &camera, W, H, &input)
            .unwrap();
    }
    assert_eq!(
        renderer.pending_deletions(),
        0,
        "two frames later the deletion queues are empty"
    );
    assert_eq!(renderer.frames_submitted(), 6);
    let last = renderer.render(&db, &db.instances, &camera, W, H).unwrap();
    let centre = last.pixel(W / 2, H / 2);
    assert!(
        centre[0] > 2 * centre[1] && centre[0] > 2 * centre[2],
        "the red board is not in front: {centre:?}"
    );
    let fresh = render_offscreen(&ctx, &db, &db.instances, &camera, W, H).unwrap();
    assert!(
        last == fresh,
        "the grown buffers draw another frame than a fresh renderer"
    );
    drop(renderer);
    check_validation(ctx);
}

#[test]
fn replacing_all_geometry_in_flight_is_safe() {
    let db = room();
    let ctx = context();
    let camera = facing_the_whiteboard();
    let mut renderer = OffscreenRenderer::new(&ctx, &db).unwrap();
    let first = renderer.render(&db, &db.instances, &camera, W, H).unwrap();
    renderer
        .submit_frame(&db, &db.instances, &camera, W, H, &FrameInput::default())
        .unwrap();
    renderer.replace_geometry(&db).unwrap();
    assert_eq!(renderer.pending_deletions(), 1);
    // A new size in flight retires the old targets too.
    renderer
        .submit_frame(&db, &db.instances, &camera, 64, 48, &FrameInput::default())
        .unwrap();
    assert_eq!(renderer.pending_deletions(), 2);
    renderer.wait_idle().unwrap();
    assert_eq!(renderer.pending_deletions(), 0);
    let again = renderer.render(&db, &db.instances, &camera, W, H).unwrap();
    assert!(first == again, "new geometry draws another frame");
    drop(renderer);
    check_validation(ctx);
}

#[test]
fn the_same_frame_twice_is_byte_identical_and_a_deleted_object_is_gone() {
    let mut db = room();
    let ctx = context();
    let camera = facing_the_whiteboard();
    let mut renderer = OffscreenRenderer::new(&ctx, &db).unwrap();
    let once = renderer.render(&db, &db.instances, &camera, W, H).unwrap();
    for _ in 0..3 {
        renderer
            .submit_frame(&db, &db.instances, &camera, W, H, &FrameInput::default())
            .unwrap();
    }
    let twice = renderer.render(&db, &db.instances, &camera, W, H).unwrap();
    assert!(once == twice, "the same frame differs");
    let stats = renderer.last_frame_stats();
    assert!(stats.cpu_ms > 0.0, "CPU time measured");
    if renderer.gpu_timed() {
        assert!(
            stats.gpu_ms.is_some_and(|ms| ms > 0.0),
            "GPU time of a read-back frame: {:?}",
            stats.gpu_ms
        );
    }
    let board = whiteboard(&db);
    // Only the visible set is drawn: leaving the board out of it hides the board.
    let visible: Vec<u32> = (0..db.instances.len() as u32)
        .filter(|&i| i as usize != board)
        .collect();
    let pieces: Vec<u32> = (0..db.structure.pieces.len() as u32).collect();
    let without = renderer
        .render_frame(
            &db,
            &db.instances,
            &camera,
            W,
            H,
            &FrameInput {
                visible_instances: Some(&visible),
                visible_pieces: Some(&pieces),
                ..FrameInput::default()
            },
        )
        .unwrap();
    assert_eq!(renderer.last_frame_stats().culled, 0);
    db.instances.remove(board);
    renderer
        .submit_frame(&db, &db.instances, &camera, W, H, &FrameInput::default())
        .unwrap();
    let deleted = renderer.render(&db, &db.instances, &camera, W, H).unwrap();
    assert_ne!(
        once.pixel(W / 2, H / 2),
        deleted.pixel(W / 2, H / 2),
        "the deleted board is still drawn"
    );
    assert!(deleted == without, "deleting and leaving out differ");
    drop(renderer);
    check_validation(ctx);
}

#[test]
fn the_selection_is_shown_solid_transparent_wireframe_or_as_its_box() {
    let db = room();
    let ctx = context();
    let camera = facing_the_whiteboard();
    let board = whiteboard(&db);
    let selected = [board as u32];
    let mut renderer = OffscreenRenderer::new(&ctx, &db).unwrap();
    let mut frame = |display| {
        let input = FrameInput {
            selected: &selected,
            focal: Some(board as u32),
            selection_display: display,
            ..FrameInput::default()
        };
        renderer
            .render_frame(&db, &db.instances, &camera, W, H, &input)
            .unwrap()
    };
    let solid = frame(SelectionDisplay::Solid);
    let boxed = frame(SelectionDisplay::Box);
    let transparent = frame(SelectionDisplay::Transparent);
    let wireframe = frame(SelectionDisplay::Wireframe);
    let plain = renderer.render(&db, &db.instances, &camera, W, H).unwrap();
    for (name, image) in [
        ("solid", &solid),
        ("box", &boxed),
        ("transparent", &transparent),
        ("wireframe", &wireframe),
    ] {
        save(name, image);
    }
    assert!(solid == plain, "a solid selection looks like no selection");

    // As its box: the board is not drawn, the wall behind it shows.
    let mut gone = room();
    gone.instances.remove(board);
    let behind = render_offscreen(&ctx, &gone, &gone.instances, &camera, W, H).unwrap();
    assert!(
        boxed == behind,
        "the boxed selection is still drawn as a mesh"
    );
    assert_ne!(solid.pixel(W / 2, H / 2), behind.pixel(W / 2, H / 2));

    // Transparent: the board blended over what lies behind it.
    for (x, y) in [(W / 2, H / 2), (W / 2 + 10, H / 2 - 5)] {
        let (s, b, t) = (
            solid.pixel(x, y),
            behind.pixel(x, y),
            transparent.pixel(x, y),
        );
        for c in 0..3 {
            let expected =
                TRANSPARENT_ALPHA * f32::from(s[c]) + (1.0 - TRANSPARENT_ALPHA) * f32::from(b[c]);
            assert!(
                (f32::from(t[c]) - expected).abs() <= 2.0,
                "pixel ({x}, {y}) channel {c}: {t:?}, expected a blend of {s:?} over {b:?}"
            );
        }
        assert_eq!(t[3], 255, "the frame stays opaque");
    }

    // Wireframe: inside the board the wall behind shows between its edges.
    let square = 40;
    let (w, s, b) = (
        centre_square(&wireframe, square),
        centre_square(&solid, square),
        centre_square(&behind, square),
    );
    if renderer_supports_wireframe(&ctx, &db) {
        let background = w.iter().zip(&b).filter(|(p, q)| p == q).count();
        assert!(
            background * 2 > w.len(),
            "{background} of {} pixels show the wall through the wireframe",
            w.len()
        );
        assert!(w != s, "the wireframe looks solid");
        assert!(wireframe != behind, "no edge of the wireframe is drawn");
    } else {
        assert!(
            w == s,
            "without fillModeNonSolid the selection is drawn solid"
        );
    }
    drop(renderer);
    check_validation(ctx);
}

/// Whether the device draws wireframes.
fn renderer_supports_wireframe(ctx: &GpuContext, db: &Loaded) -> bool {
    OffscreenRenderer::new(ctx, db)
        .unwrap()
        .wireframe_supported()
}

#[test]
fn a_hovered_object_is_drawn_lighter() {
    let db = room();
    let ctx = context();
    let camera = facing_the_whiteboard();
    let board = whiteboard(&db) as u32;
    let mut renderer = OffscreenRenderer::new(&ctx, &db).unwrap();
    let plain = renderer.render(&db, &db.instances, &camera, W, H).unwrap();
    let input = FrameInput {
        hovered: Some(board),
        ..FrameInput::default()
    };
    let hovered = renderer
        .render_frame(&db, &db.instances, &camera, W, H, &input)
        .unwrap();
    let (old, new) = (plain.pixel(W / 2, H / 2), hovered.pixel(W / 2, H / 2));
    assert!((0..3).all(|c| new[c] > old[c]), "{old:?} -> {new:?}");
    // Out-of-range indices are errors, not panics.
    let bad = FrameInput {
        hovered: Some(db.instances.len() as u32),
        ..FrameInput::default()
    };
    assert!(renderer
        .render_frame(&db, &db.instances, &camera, W, H, &bad)
        .is_err());
    let bad_set = [u32::MAX];
    let bad = FrameInput {
        visible_instances: Some(&bad_set),
        ..FrameInput::default()
    };
    assert!(renderer
        .submit_frame(&db, &db.instances, &camera, W, H, &bad)
        .is_err());
    renderer.render(&db, &db.instances, &camera, W, H).unwrap();
    drop(renderer);
    check_validation(ctx);
}
