//! Elevator cars are drawn where the caller says they stand (`FrameInput::platform_heights`),
//! at their lowest stop by default, and culled by the frustum like everything else.
//!
//! Never skips: without a Vulkan driver the test fails saying how to install one.

use walkedit_engine::database::load_generated;
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::progress::Silent;
use walkedit_engine::render::{GpuContext, OffscreenRenderer, RenderError};
use walkedit_engine::view::{Camera, FrameInput};

#[test]
fn the_car_is_drawn_at_its_height_and_culled_when_out_of_view() {
    let ctx = GpuContext::from_env().unwrap_or_else(|err| panic!("cannot set up Vulkan: {err}"));
    let (db, _) = load_generated(&generate(Preset::Storeys, 1), &mut Silent).expect("storeys");
    let lift = &db.platforms[0];
    let (low, high) = (lift.stops[0], *lift.stops.last().expect("stops"));
    assert!(high > low + 2.0, "{:?}", lift.stops);
    let mut renderer = OffscreenRenderer::new(&ctx, &db).expect("renderer");
    // In the shaft, 1.5 m above the lowest stop, looking straight down.
    let camera = Camera::new(lift.car_center.extend(low + 1.5), 0.0, -89.0);
    let mut frame_at = |height: f32| {
        let heights = [height];
        let input = FrameInput {
            platform_heights: Some(&heights),
            ..FrameInput::default()
        };
        let image = renderer
            .render_frame(&db, &db.instances, &camera, 96, 64, &input)
            .expect("frame");
        (image, renderer.last_frame_stats().triangles)
    };
    let (down, down_triangles) = frame_at(low);
    let (up, up_triangles) = frame_at(high);
    // Far above the eye: out of the (downward) view.
    let (gone, gone_triangles) = frame_at(high + 1000.0);
    let car_triangles = (lift.car.indices.len() / 3) as u64;
    assert!(car_triangles > 0);
    assert_eq!(down_triangles, gone_triangles + car_triangles);
    assert_eq!(
        up_triangles, gone_triangles,
        "a car above the eye is culled"
    );
    assert!(down != gone, "the car below the eye is not drawn");
    assert!(up == gone, "a car out of view changed the frame");
    let default = renderer
        .render_frame(&db, &db.instances, &camera, 96, 64, &FrameInput::default())
        .expect("frame");
    assert!(
        default == down,
        "by default the car stands at its lowest stop"
    );
    let two = [low, high];
    let err = renderer
        .render_frame(
            &db,
            &db.instances,
            &camera,
            96,
            64,
            &FrameInput {
                platform_heights: Some(&two),
                ..FrameInput::default()
            },
        )
        .unwrap_err();
    assert!(matches!(err, RenderError::Geometry(_)), "{err}");
    drop(renderer);
    assert_eq!(
        ctx.validation_errors(),
        0,
        "validation errors (printed above)"
    );
}
