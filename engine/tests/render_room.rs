//! Rendering the `room` preset offscreen on the machine's Vulkan device (lavapipe on CI).
//!
//! Never skips: without a Vulkan driver the tests fail with a message saying how to install
//! one. Validation (on in debug builds where installed) must report no error, also while the
//! renderer and the context are destroyed. Frames are written under the system temp folder
//! (`walkedit-render-*.png`) for a look.

mod render_support;

use glam::{Affine3A, Vec3, Vec4};
use render_support::{check_validation, context, room, save};
use walkedit_engine::database::Loaded;
use walkedit_engine::geom::{ray_triangle, Aabb, Ray};
use walkedit_engine::mesh::MeshData;
use walkedit_engine::render::{
    key_light_direction, render_offscreen, OffscreenRenderer, RenderError, CLEAR_COLOR,
};
use walkedit_engine::view::Camera;

/// Frame size of the tests: small, so debug builds stay quick.
const W: u32 = 160;
const H: u32 = 90;

/// Inside the office, 1.6 m up, looking east (+X) at the bare wall right of the whiteboard.
fn looking_at_east_wall() -> Camera {
    Camera::new(Vec3::new(1.0, 0.9, 1.6), 0.0, 0.0)
}

/// The sRGB byte of a linear value (the shader's encoding).
fn srgb_byte(linear: f32) -> u8 {
    let x = linear.clamp(0.0, 1.0);
    let encoded = if x < 0.003_130_8 {
        x * 12.92
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    };
    (encoded * 255.0).round() as u8
}

/// The ray from `camera`'s eye through the centre of pixel (`x`, `y`) of a `W`×`H` frame.
fn pixel_ray(camera: &Camera, x: u32, y: u32) -> Ray {
    let inverse = camera.view_projection(W as f32 / H as f32).inverse();
    let ndc_x = (x as f32 + 0.5) / W as f32 * 2.0 - 1.0;
    let ndc_y = (y as f32 + 0.5) / H as f32 * 2.0 - 1.0;
    let point = inverse * Vec4::new(ndc_x, ndc_y, 0.5, 1.0);
    Ray::new(camera.eye, point.truncate() / point.w - camera.eye)
}

/// The nearest surface along `ray` (structure and instances): distance, vertex colour of the
/// triangle's first corner and its world-space unit normal.
fn cast(db: &Loaded, ray: &Ray) -> Option<(f32, [f32; 3], Vec3)> {
    let mut best: Option<(f32, [f32; 3], Vec3)> = None;
    let mut consider = |mesh: &MeshData, placement: Affine3A| {
        let inverse = placement.inverse();
        let local = Ray::new(
            inverse.transform_point3(ray.origin),
            inverse.transform_vector3(ray.direction),
        );
        for t in 0..mesh.triangle_count() {
            let [a, b, c] = mesh.triangle(t);
            if let Some(d) = ray_triangle(&local, a, b, c) {
                if d > 0.0 && best.is_none_or(|(bd, _, _)| d < bd) {
                    let corners = [a, b, c].map(|p| placement.transform_point3(p));
                    let normal = (corners[1] - corners[0])
                        .cross(corners[2] - corners[0])
                        .normalize();
                    let colour = mesh.colors[mesh.indices[t * 3] as usize];
                    best = Some((d, colour, normal));
                }
            }
        }
    };
    for piece in &db.structure.pieces {
        consider(&piece.mesh, Affine3A::IDENTITY);
    }
    for instance in &db.instances {
        consider(&db.classes[instance.class].mesh, instance.placement);
    }
    best
}

/// The colour the renderer should give pixel (`x`, `y`): the surface a CPU ray cast finds,
/// lit by ambient light plus the key light on its side facing the eye; the clear colour if
/// the ray hits nothing.
fn expected_pixel(db: &Loaded, camera: &Camera, x: u32, y: u32) -> [u8; 4] {
    let ray = pixel_ray(camera, x, y);
    let Some((_, colour, normal)) = cast(db, &ray) else {
        return CLEAR_COLOR;
    };
    let facing = if normal.dot(ray.direction) > 0.0 {
        -normal
    } else {
        normal
    };
    let key = facing.dot(key_light_direction()).max(0.0);
    let [r, g, b] = colour.map(|c| srgb_byte(c * (0.35 + 0.65 * key)));
    [r, g, b, 255]
}

#[test]
fn pixels_match_a_cpu_ray_cast() {
    let db = room();
    let ctx = context();
    let camera = Camera::new(Vec3::new(1.0, 1.0, 1.6), 30.0, -10.0);
    let image = render_offscreen(&ctx, &db, &db.instances, &camera, W, H).unwrap();
    // A grid of pixels; a few may sit on an edge between two surfaces.
    let mut checked = 0;
    let mut matching = 0;
    for gy in 0..6 {
        for gx in 0..8 {
            let (x, y) = (W * (2 * gx + 1) / 16, H * (2 * gy + 1) / 12);
            let (pixel, expected) = (image.pixel(x, y), expected_pixel(&db, &camera, x, y));
            checked += 1;
            if (0..4).all(|c| pixel[c].abs_diff(expected[c]) <= 3) {
                matching += 1;
            } else {
                eprintln!("pixel ({x}, {y}) is {pixel:?}, the ray cast expects {expected:?}");
            }
        }
    }
    assert!(
        matching * 10 >= checked * 9,
        "{matching} of {checked} pixels match"
    );
    check_validation(ctx);
}

#[test]
fn the_room_renders_lit_walls_floor_and_ceiling() {
    let db = room();
    let ctx = context();
    let image = render_offscreen(&ctx, &db, &db.instances, &looking_at_east_wall(), W, H).unwrap();
    save("render-room-east-wall", &image);
    assert_eq!(image.pixels.len(), (W * H * 4) as usize);

    // Not uniform: walls, floor, ceiling and furniture in several shades.
    let mut colours: Vec<[u8; 4]> = image
        .pixels
        .chunks_exact(4)
        .map(|p| p.try_into().unwrap())
        .collect();
    colours.sort_unstable();
    colours.dedup();
    assert!(colours.len() > 8, "only {} colours", colours.len());
    assert!(image.pixels.chunks_exact(4).all(|p| p[3] == 255), "opaque");

    // The centre pixel shows the east wall's inner face, lit as a ray cast on the CPU says.
    let centre = image.pixel(W / 2, H / 2);
    let expected = expected_pixel(&db, &looking_at_east_wall(), W / 2, H / 2);
    assert!(
        (0..3).all(|c| centre[c].abs_diff(expected[c]) <= 3),
        "centre pixel {centre:?}, the ray cast expects about {expected:?}"
    );

    // Looking along the room's length with pitch 0, the horizon is the middle row: the top
    // centre pixel shows the ceiling (facing down: ambient light only), the bottom centre
    // pixel the floor (facing up: ambient plus most of the key light).
    let along = Camera::new(Vec3::new(1.8, 0.3, 1.6), 90.0, 0.0);
    let long_view = render_offscreen(&ctx, &db, &db.instances, &along, W, H).unwrap();
    save("render-room-along", &long_view);
    let top = long_view.pixel(W / 2, 0);
    let bottom = long_view.pixel(W / 2, H - 1);
    for (x, y) in [(W / 2, 0), (W / 2, H - 1)] {
        let (pixel, expected) = (long_view.pixel(x, y), expected_pixel(&db, &along, x, y));
        assert!(
            (0..3).all(|c| pixel[c].abs_diff(expected[c]) <= 3),
            "pixel ({x}, {y}) is {pixel:?}, the ray cast expects about {expected:?}"
        );
    }
    assert_ne!(top, bottom, "above and below the horizon look alike");
    // Neither shows the clear colour: the room is closed.
    assert!(
        !image
            .pixels
            .chunks_exact(4)
            .chain(long_view.pixels.chunks_exact(4))
            .any(|p| p == CLEAR_COLOR),
        "a hole in the room"
    );
    check_validation(ctx);
}

#[test]
fn the_same_frame_is_byte_identical() {
    let db = room();
    let ctx = context();
    let camera = Camera::new(Vec3::new(1.0, 1.0, 1.6), 30.0, -10.0);
    let once = {
        let mut renderer = OffscreenRenderer::new(&ctx, &db).unwrap();
        let first = renderer.render(&db, &db.instances, &camera, W, H).unwrap();
        // Another size in between rebuilds the targets; the frame must not change.
        renderer
            .render(&db, &db.instances, &camera, 64, 64)
            .unwrap();
        let second = renderer.render(&db, &db.instances, &camera, W, H).unwrap();
        assert!(first == second, "two frames of one renderer differ");
        first
    };
    save("render-room-corner", &once);
    let fresh = render_offscreen(&ctx, &db, &db.instances, &camera, W, H).unwrap();
    assert!(once == fresh, "a fresh renderer draws a different frame");
    check_validation(ctx);
}

#[test]
fn looking_out_into_nothing_shows_the_clear_colour() {
    let db = room();
    let ctx = context();
    // West of the building, looking further west and up.
    let camera = Camera::new(Vec3::new(-3.0, 2.0, 1.6), 180.0, 10.0);
    let image = render_offscreen(&ctx, &db, &db.instances, &camera, W, H).unwrap();
    assert!(
        image.pixels.chunks_exact(4).all(|p| p == CLEAR_COLOR),
        "something drawn in an empty direction"
    );
    // Turned round, the same eye sees the building.
    let back = Camera::new(Vec3::new(-3.0, 2.0, 1.6), 0.0, 0.0);
    let image = render_offscreen(&ctx, &db, &db.instances, &back, W, H).unwrap();
    assert_ne!(
        image.pixel(W / 2, H / 2),
        CLEAR_COLOR,
        "the building is not drawn"
    );
    check_validation(ctx);
}

#[test]
fn moving_an_instance_changes_the_next_frame() {
    let mut db = room();
    let ctx = context();
    let camera = looking_at_east_wall();
    let mut renderer = OffscreenRenderer::new(&ctx, &db).unwrap();
    let before = renderer.render(&db, &db.instances, &camera, W, H).unwrap();
    // Put the whiteboard straight in front of the eye.
    let board = db
        .instances
        .iter()
        .position(|i| i.name.ends_with("whiteboard1"))
        .expect("the room has a whiteboard");
    let shift = Vec3::new(0.0, -1.6, 0.0);
    let moved = &mut db.instances[board];
    moved.placement = Affine3A::from_translation(shift) * moved.placement;
    moved.bounds = Aabb::from_corners(moved.bounds.min + shift, moved.bounds.max + shift);
    let after = renderer.render(&db, &db.instances, &camera, W, H).unwrap();
    save("render-room-moved-whiteboard", &after);
    assert_ne!(before.pixel(W / 2, H / 2), after.pixel(W / 2, H / 2));
    drop(renderer);
    check_validation(ctx);
}

#[test]
fn bad_sizes_and_worlds_are_errors() {
    let db = room();
    let ctx = context();
    let mut renderer = OffscreenRenderer::new(&ctx, &db).unwrap();
    let camera = looking_at_east_wall();
    let err = renderer
        .render(&db, &db.instances, &camera, 0, 10)
        .unwrap_err();
    assert!(
        matches!(err, RenderError::ImageSize { width: 0, .. }),
        "{err}"
    );
    let err = renderer
        .render(&db, &db.instances, &camera, 10, 1 << 20)
        .unwrap_err();
    assert!(matches!(err, RenderError::ImageSize { .. }), "{err}");
    let mut other = room();
    other.classes.pop();
    let err = renderer
        .render(&other, &other.instances, &camera, 10, 10)
        .unwrap_err();
    assert!(matches!(err, RenderError::Geometry(_)), "{err}");
    // The renderer still works after errors.
    renderer
        .render(&db, &db.instances, &camera, 10, 10)
        .unwrap();
    drop(renderer);
    check_validation(ctx);
}

#[test]
fn frustum_culling_leaves_the_frame_unchanged() {
    let db = room();
    let ctx = context();
    let mut renderer = OffscreenRenderer::new(&ctx, &db).unwrap();
    let total = (db.instances.len() + db.structure.pieces.len()) as u32;
    for camera in [
        looking_at_east_wall(),
        Camera::new(Vec3::new(1.0, 1.0, 1.6), 30.0, -10.0),
        Camera::new(Vec3::new(1.8, 0.3, 1.6), 90.0, 0.0),
    ] {
        renderer.set_frustum_culling(true);
        let culled = renderer.render(&db, &db.instances, &camera, W, H).unwrap();
        let stats = renderer.last_frame_stats();
        renderer.set_frustum_culling(false);
        let all = renderer.render(&db, &db.instances, &camera, W, H).unwrap();
        let all_stats = renderer.last_frame_stats();
        assert!(culled == all, "culling changed the frame from {camera:?}");
        assert_eq!(all_stats.culled, 0);
        assert_eq!(all_stats.instances, total);
        assert_eq!(stats.instances + stats.culled, total);
        assert!(stats.culled > 0, "nothing culled from {camera:?}");
        assert!(stats.triangles < all_stats.triangles);
    }
    drop(renderer);
    check_validation(ctx);
}

#[test]
fn zero_normals_are_lit_as_facing_up_not_black() {
    let mut db = room();
    let ctx = context();
    // Looking east at the middle of the whiteboard, whose face looks west (no key light).
    let camera = Camera::new(Vec3::new(1.0, 2.5, 1.5), 0.0, 0.0);
    let before = render_offscreen(&ctx, &db, &db.instances, &camera, W, H).unwrap();
    let board = db
        .instances
        .iter()
        .find(|i| i.name.ends_with("whiteboard1"))
        .expect("the room has a whiteboard")
        .class;
    for normal in &mut db.classes[board].mesh.normals {
        *normal = Vec3::ZERO;
    }
    let after = render_offscreen(&ctx, &db, &db.instances, &camera, W, H).unwrap();
    let (old, new) = (before.pixel(W / 2, H / 2), after.pixel(W / 2, H / 2));
    // Facing up, the board now gets most of the key light: brighter in every channel.
    assert!((0..3).all(|c| new[c] > old[c]), "{old:?} -> {new:?}");
    check_validation(ctx);
}
