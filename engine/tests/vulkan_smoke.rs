//! The Vulkan smoke test: set up a context on the machine's device (lavapipe on CI), clear
//! images and read them back.
//!
//! These tests never skip: without a Vulkan driver they fail with a message saying how to
//! install one. Run them as `cargo xtask test`, or by hand as
//! `XDG_RUNTIME_DIR=/tmp/xdg MESA_SHADER_CACHE_DIR=/tmp/mesa-cache cargo test -p walkedit-engine`.

mod render_support;

use render_support::{check_validation, context};
use std::path::Path;

use walkedit_engine::render::{
    clear_and_read_back, describe_devices, validation_layer_available, GpuContext, GpuOptions,
    RenderError, Validation,
};

/// The byte a UNORM8 channel holds for `x`: round to nearest (Vulkan spec, "Conversion from
/// Floating-Point to Normalized Fixed-Point").
fn unorm8(x: f32) -> u8 {
    (x.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// Clears a `width`×`height` image to `rgba` and checks every pixel and the length.
fn check_clear(ctx: &GpuContext, width: u32, height: u32, rgba: [f32; 4]) {
    let pixels = clear_and_read_back(ctx, width, height, rgba)
        .unwrap_or_else(|err| panic!("clear_and_read_back({width}x{height}, {rgba:?}): {err}"));
    assert_eq!(
        pixels.len(),
        width as usize * height as usize * 4,
        "RGBA8, tightly packed"
    );
    let expected = rgba.map(unorm8);
    // Exact match: lavapipe converts with round-to-nearest, ties away from zero
    // (0.5 -> 128, like f32::round), so no ±1 tolerance is needed.
    for (index, pixel) in pixels.chunks_exact(4).enumerate() {
        assert_eq!(
            pixel,
            expected,
            "pixel ({}, {}) of {width}x{height} cleared to {rgba:?}",
            index % width as usize,
            index / width as usize
        );
    }
}

#[test]
fn clears_two_colours_and_reads_them_back() {
    let ctx = context();
    eprintln!(
        "device: {} ({}); validation: {}",
        ctx.device_name(),
        ctx.device_type(),
        ctx.validation_enabled()
    );
    check_clear(&ctx, 64, 48, [0.25, 0.5, 0.75, 1.0]);
    // A second colour on the same context, so a hard-wired result cannot pass.
    check_clear(&ctx, 64, 48, [0.8, 0.2, 0.6, 0.4]);
    check_validation(ctx);
}

#[test]
fn odd_sizes_read_back_tightly_packed() {
    let ctx = context();
    check_clear(&ctx, 33, 17, [1.0, 0.0, 0.1, 0.9]);
    check_clear(&ctx, 1, 1, [0.0, 1.0, 0.0, 0.0]);
    check_validation(ctx);
}

#[test]
fn zero_sized_image_is_an_error() {
    let ctx = context();
    let err = clear_and_read_back(&ctx, 0, 48, [0.0; 4]).unwrap_err();
    assert!(
        matches!(
            err,
            RenderError::ImageSize {
                width: 0,
                height: 48,
                ..
            }
        ),
        "{err}"
    );
    check_validation(ctx);
}

#[test]
fn unknown_device_selector_lists_the_devices() {
    let options = GpuOptions {
        device: Some("no-such-device".to_owned()),
        validation: Validation::Off,
    };
    let err = GpuContext::new(&options).unwrap_err();
    let text = err.to_string();
    assert!(
        matches!(err, RenderError::NoSuitableDevice { .. }),
        "{text}"
    );
    assert!(text.contains("\"no-such-device\""), "{text}");
    let devices = describe_devices().expect("describe_devices");
    for device in &devices {
        assert!(
            text.contains(device.as_str()),
            "{device:?} missing from: {text}"
        );
    }
}

#[test]
fn selector_picks_the_named_device_ignoring_case() {
    let best = context();
    let name = best.device_name().to_owned();
    // A middle part of the name, in upper case.
    let needle: String = name
        .chars()
        .skip(1)
        .take(6)
        .collect::<String>()
        .to_uppercase();
    let options = GpuOptions {
        device: Some(needle.clone()),
        validation: Validation::build_default(),
    };
    let picked = GpuContext::new(&options).unwrap_or_else(|err| panic!("{needle:?}: {err}"));
    assert!(
        picked.device_name().to_uppercase().contains(&needle),
        "{needle:?} picked {}",
        picked.device_name()
    );
    check_validation(picked);
}

#[test]
fn describe_devices_includes_the_device_in_use() {
    let ctx = context();
    let devices = describe_devices().unwrap_or_else(|err| panic!("{err}"));
    assert!(!devices.is_empty());
    let expected = format!("{} ({}, Vulkan ", ctx.device_name(), ctx.device_type());
    assert!(
        devices.iter().any(|d| d.starts_with(&expected)),
        "{expected:?} not in {devices:?}"
    );
    check_validation(ctx);
}

#[test]
fn validation_layer_is_found_when_installed() {
    // Independent of the loader: the manifests `apt-get install vulkan-validationlayers` writes.
    let manifest = [
        "/usr/share/vulkan/explicit_layer.d",
        "/etc/vulkan/explicit_layer.d",
    ]
    .iter()
    .any(|dir| {
        Path::new(dir)
            .join("VkLayer_khronos_validation.json")
            .exists()
    });
    let available = validation_layer_available().unwrap_or_else(|err| panic!("{err}"));
    if manifest {
        assert!(
            available,
            "the layer's manifest exists but the loader does not list it"
        );
    }
    let ctx = GpuContext::new(&GpuOptions {
        device: None,
        validation: Validation::IfAvailable,
    })
    .unwrap_or_else(|err| panic!("{err}"));
    assert_eq!(ctx.validation_enabled(), available);
    check_validation(ctx);
}
