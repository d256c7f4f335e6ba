//! Overlay lines drawn over the `room` preset offscreen (lavapipe on CI): the hover box, the
//! selection box, the selection-point octahedron, hint lines, the portal debug rectangle, and
//! how the depth test treats world and see-through lines.
//!
//! Never skips: without a Vulkan driver the tests fail with a message saying how to install
//! one. Validation (on in debug builds where installed) must report no error. Frames are
//! written under the system temp folder (`walkedit-overlay-*.png`) for a look.

mod render_support;

use glam::{Vec2, Vec3};
use render_support::{check_validation, context, room, save, whiteboard};
use walkedit_engine::geom::Aabb;
use walkedit_engine::render::{Image, OffscreenRenderer};
use walkedit_engine::view::{
    octahedron_radius, overlays_for, Camera, OverlayLines, OverlayOptions, BOX_MARGIN,
    HINT_X_COLOR, HINT_Z_COLOR, PORTAL_RECT_COLOR,
};

/// Frame size of the tests: small, so debug builds stay quick, large enough for clear lines.
const W: u32 = 320;
const H: u32 = 180;

const WHITE: [u8; 4] = [255, 255, 255, 255];
const BLACK: [u8; 4] = [0, 0, 0, 255];

/// West of the whiteboard, level with its middle, looking east at it.
fn facing_the_whiteboard() -> Camera {
    Camera::new(Vec3::new(0.8, 2.5, 1.5), 0.0, 0.0)
}

fn options(camera: &Camera) -> OverlayOptions {
    OverlayOptions::new(camera.eye, camera.fov_y_deg, H)
}

/// Where `point` lands in a `W`×`H` frame, in pixels (pixel centres at +0.5).
fn project(camera: &Camera, point: Vec3) -> Vec2 {
    let clip = camera.view_projection(W as f32 / H as f32) * point.extend(1.0);
    let ndc = clip.truncate() / clip.w;
    Vec2::new(
        (ndc.x + 1.0) * 0.5 * W as f32,
        (ndc.y + 1.0) * 0.5 * H as f32,
    )
}

/// The pixels (x, y) where two frames differ.
fn differences(a: &Image, b: &Image) -> Vec<(u32, u32)> {
    let mut out = Vec::new();
    for y in 0..H {
        for x in 0..W {
            if a.pixel(x, y) != b.pixel(x, y) {
                out.push((x, y));
            }
        }
    }
    out
}

/// The distance of point `p` from the segment `a`–`b`.
fn segment_distance(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let ab = b - a;
    let t = if ab.length_squared() > 0.0 {
        ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance(a + ab * t)
}

/// The projected segments of a world-space line list (all in front of the eye here).
fn projected_segments(
    camera: &Camera,
    vertices: &[walkedit_engine::view::LineVertex],
) -> Vec<(Vec2, Vec2)> {
    vertices
        .chunks_exact(2)
        .map(|l| {
            (
                project(camera, l[0].position),
                project(camera, l[1].position),
            )
        })
        .collect()
}

/// Whether any pixel within one pixel of `p` has `colour`.
fn colour_near(image: &Image, p: Vec2, colour: [u8; 4]) -> bool {
    let (cx, cy) = (p.x.floor() as i64, p.y.floor() as i64);
    (-1..=1).any(|dy| {
        (-1..=1).any(|dx| {
            let (x, y) = (cx + dx, cy + dy);
            (0..i64::from(W)).contains(&x)
                && (0..i64::from(H)).contains(&y)
                && image.pixel(x as u32, y as u32) == colour
        })
    })
}

/// Checks that every changed pixel lies within 1.5 px of a segment and that the box's front
/// face (its four edges nearest the eye, in front of the whiteboard) shows `colour` along
/// its length. Returns the number of changed pixels.
fn check_box_frame(
    camera: &Camera,
    plain: &Image,
    with: &Image,
    vertices: &[walkedit_engine::view::LineVertex],
    colour: [u8; 4],
) -> usize {
    let segments = projected_segments(camera, vertices);
    let changed = differences(plain, with);
    for &(x, y) in &changed {
        let p = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
        let nearest = segments
            .iter()
            .map(|&(a, b)| segment_distance(p, a, b))
            .fold(f32::INFINITY, f32::min);
        assert!(
            nearest <= 1.5,
            "pixel ({x}, {y}) changed {nearest} px from every edge"
        );
    }
    // The front face: the edges whose ends both lie on the side nearest the eye.
    let near_x = vertices
        .iter()
        .map(|v| v.position.x)
        .fold(f32::INFINITY, f32::min);
    let front: Vec<_> = vertices
        .chunks_exact(2)
        .filter(|l| {
            (l[0].position.x - near_x).abs() < 1e-4 && (l[1].position.x - near_x).abs() < 1e-4
        })
        .collect();
    assert_eq!(front.len(), 4, "a box has four edges on its front face");
    let mut samples = 0;
    let mut hits = 0;
    for line in front {
        for i in 1..10 {
            let t = i as f32 / 10.0;
            let p = line[0].position.lerp(line[1].position, t);
            samples += 1;
            if colour_near(with, project(camera, p), colour) {
                hits += 1;
            }
        }
    }
    assert_eq!(
        hits, samples,
        "{hits} of {samples} points on the front edges show {colour:?}"
    );
    changed.len()
}

#[test]
fn the_hover_box_is_white_and_changes_nothing_else() {
    let db = room();
    let ctx = context();
    let camera = facing_the_whiteboard();
    let board = whiteboard(&db);
    let lines = overlays_for(
        &db,
        &db.instances,
        Some(board),
        &[],
        None,
        &options(&camera),
    );
    assert_eq!(lines.world.vertices.len(), 24, "the hover box");
    assert!(lines.see_through.is_empty() && lines.screen.is_empty());
    // The class's local box under the placement: the board's world box, grown by the margin.
    let span = Aabb::from_points(lines.world.vertices.iter().map(|v| v.position));
    let bounds = db.instances[board].bounds;
    assert!((span.min - (bounds.min - BOX_MARGIN)).abs().max_element() < 1e-4);
    assert!((span.max - (bounds.max + BOX_MARGIN)).abs().max_element() < 1e-4);

    let mut renderer = OffscreenRenderer::new(&ctx, &db).unwrap();
    let plain = renderer.render(&db, &db.instances, &camera, W, H).unwrap();
    let with = renderer
        .render_with_overlays(&db, &db.instances, &camera, W, H, &lines)
        .unwrap();
    save("overlay-hover", &with);
    let changed = check_box_frame(&camera, &plain, &with, &lines.world.vertices, WHITE);
    assert!(changed > 200, "only {changed} pixels changed");
    // The same overlay frame again is byte-identical.
    let again = renderer
        .render_with_overlays(&db, &db.instances, &camera, W, H, &lines)
        .unwrap();
    assert!(again == with, "the same overlay frame differs");
    // Empty overlays draw the plain frame.
    let empty = renderer
        .render_with_overlays(&db, &db.instances, &camera, W, H, &OverlayLines::new())
        .unwrap();
    assert!(empty == plain, "empty overlays changed the frame");
    drop(renderer);
    check_validation(ctx);
}

#[test]
fn the_selection_box_is_black() {
    let db = room();
    let ctx = context();
    let camera = facing_the_whiteboard();
    let board = whiteboard(&db);
    // Hovering the selected object adds no white box.
    let lines = overlays_for(
        &db,
        &db.instances,
        Some(board),
        &[board],
        None,
        &options(&camera),
    );
    assert!(lines.world.is_empty());
    assert_eq!(lines.see_through.vertices.len(), 24, "the selection box");

    let mut renderer = OffscreenRenderer::new(&ctx, &db).unwrap();
    let plain = renderer.render(&db, &db.instances, &camera, W, H).unwrap();
    let with = renderer
        .render_with_overlays(&db, &db.instances, &camera, W, H, &lines)
        .unwrap();
    save("overlay-selection", &with);
    let changed = check_box_frame(&camera, &plain, &with, &lines.see_through.vertices, BLACK);
    assert!(changed > 200, "only {changed} pixels changed");
    drop(renderer);
    check_validation(ctx);
}

/// The changed pixels' bounding box (min x, min y, max x, max y).
fn changed_extent(changed: &[(u32, u32)]) -> (u32, u32, u32, u32) {
    changed
        .iter()
        .fold((u32::MAX, u32::MAX, 0, 0), |(a, b, c, d), &(x, y)| {
            (a.min(x), b.min(y), c.max(x), d.max(y))
        })
}

#[test]
fn the_octahedron_marks_the_selection_point_at_a_constant_size() {
    let db = room();
    let ctx = context();
    let mut renderer = OffscreenRenderer::new(&ctx, &db).unwrap();
    // A point on the whiteboard's face, seen from two distances.
    let point = Vec3::new(3.45, 2.5, 1.5);
    let mut heights = Vec::new();
    for eye_x in [0.5, 2.5] {
        let camera = Camera::new(Vec3::new(eye_x, 2.5, 1.5), 0.0, 0.0);
        let lines = overlays_for(
            &db,
            &db.instances,
            None,
            &[],
            Some(point),
            &options(&camera),
        );
        assert_eq!(lines.see_through.vertices.len(), 24, "the octahedron");
        let radius = octahedron_radius(camera.eye, point, camera.fov_y_deg, H, 10.0);
        assert!(lines
            .see_through
            .vertices
            .iter()
            .all(|v| (v.position.distance(point) - radius).abs() < 1e-5));
        let plain = renderer.render(&db, &db.instances, &camera, W, H).unwrap();
        let with = renderer
            .render_with_overlays(&db, &db.instances, &camera, W, H, &lines)
            .unwrap();
        save(&format!("overlay-octahedron-{eye_x}"), &with);
        let changed = differences(&plain, &with);
        assert!(changed.len() >= 8, "only {} pixels changed", changed.len());
        let centre = project(&camera, point);
        for &(x, y) in &changed {
            let d = Vec2::new(x as f32 + 0.5, y as f32 + 0.5).distance(centre);
            assert!(
                d <= 7.5,
                "pixel ({x}, {y}) changed {d} px from the selection point"
            );
        }
        assert!(
            changed.iter().any(|&(x, y)| with.pixel(x, y) == BLACK),
            "the octahedron is not black"
        );
        let (_, y0, _, y1) = changed_extent(&changed);
        heights.push(y1 - y0 + 1);
    }
    for h in &heights {
        assert!(
            (8..=12).contains(h),
            "octahedron heights {heights:?} px, not about 10"
        );
    }
    drop(renderer);
    check_validation(ctx);
}

#[test]
fn a_box_behind_a_wall_is_hidden_unless_it_is_see_through() {
    let db = room();
    let ctx = context();
    let camera = facing_the_whiteboard();
    // East of the east wall (x 3.5..3.7), outside the room.
    let behind = Aabb::from_corners(Vec3::new(4.2, 2.0, 1.0), Vec3::new(5.0, 3.0, 2.0));
    let mut renderer = OffscreenRenderer::new(&ctx, &db).unwrap();
    let plain = renderer.render(&db, &db.instances, &camera, W, H).unwrap();

    let mut world = OverlayLines::new();
    world.push_box(&behind, [1.0, 1.0, 1.0, 1.0]);
    let hidden = renderer
        .render_with_overlays(&db, &db.instances, &camera, W, H, &world)
        .unwrap();
    assert!(
        hidden == plain,
        "a depth-tested box behind the wall is drawn"
    );

    let mut see_through = OverlayLines::new();
    see_through
        .see_through
        .push_box(&behind, [0.0, 0.0, 0.0, 1.0]);
    let faded = renderer
        .render_with_overlays(&db, &db.instances, &camera, W, H, &see_through)
        .unwrap();
    save("overlay-see-through", &faded);
    let changed = differences(&plain, &faded);
    assert!(changed.len() > 100, "only {} pixels changed", changed.len());
    for &(x, y) in &changed {
        let (before, after) = (plain.pixel(x, y), faded.pixel(x, y));
        // Black at reduced opacity: darker in every channel, but not black.
        assert!(
            (0..3).all(|c| after[c] < before[c]) && after != BLACK,
            "pixel ({x}, {y}) went from {before:?} to {after:?}"
        );
    }
    drop(renderer);
    check_validation(ctx);
}

#[test]
fn hint_lines_and_the_portal_rectangle_are_drawn() {
    let db = room();
    let ctx = context();
    // Looking north (+Y) across the room: world X runs across the frame, Z up it.
    let camera = Camera::new(Vec3::new(1.8, 0.5, 1.5), 90.0, 0.0);
    let point = Vec3::new(1.8, 3.0, 1.2);
    let mut opts = options(&camera);
    opts.hint_lines = true;
    let mut lines = overlays_for(&db, &db.instances, None, &[], Some(point), &opts);
    assert_eq!(lines.world.vertices.len(), 6, "three hint lines");
    // A portal seen through the middle half of the screen (no polygon).
    lines.push_portal_debug(
        &[(Vec::new(), Some((Vec2::splat(-0.5), Vec2::splat(0.5))))],
        &[],
    );
    let mut renderer = OffscreenRenderer::new(&ctx, &db).unwrap();
    let with = renderer
        .render_with_overlays(&db, &db.instances, &camera, W, H, &lines)
        .unwrap();
    save("overlay-hints", &with);
    let to_byte = |c: [f32; 4]| c.map(|v| (v * 255.0).round() as u8);
    let centre = project(&camera, point);
    // The red X line crosses the frame on the point's row, left and right of it; the blue
    // Z line runs up and down its column.
    let row = centre.y.floor() as u32;
    let column = centre.x.floor() as u32;
    let red = to_byte(HINT_X_COLOR);
    let blue = to_byte(HINT_Z_COLOR);
    // (Left of the frame the filing cabinet hides it; the rectangle's sides are at W/4, 3W/4.)
    for x in [W * 3 / 10, W * 7 / 10] {
        let p = Vec2::new(x as f32 + 0.5, row as f32 + 0.5);
        assert!(
            colour_near(&with, p, red),
            "no red hint line at ({x}, {row})"
        );
    }
    for y in [H / 8, H * 7 / 8] {
        let p = Vec2::new(column as f32 + 0.5, y as f32 + 0.5);
        assert!(
            colour_near(&with, p, blue),
            "no blue hint line at ({column}, {y})"
        );
    }
    // The rectangle's left and right sides at NDC x = ±0.5, its top and bottom at y = ±0.5.
    let magenta = to_byte(PORTAL_RECT_COLOR);
    let (left, right) = (W as f32 * 0.25, W as f32 * 0.75);
    let (top, bottom) = (H as f32 * 0.25, H as f32 * 0.75);
    for p in [
        Vec2::new(left, H as f32 * 0.4),
        Vec2::new(right, H as f32 * 0.4),
        Vec2::new(W as f32 * 0.4, top),
        Vec2::new(W as f32 * 0.4, bottom),
    ] {
        assert!(colour_near(&with, p, magenta), "no portal rectangle at {p}");
    }
    drop(renderer);
    check_validation(ctx);
}
