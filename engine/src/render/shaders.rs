//! The SPIR-V of the renderer's shaders, compiled from `shaders/*.{vert,frag}` by naga in
//! `engine/build.rs` and embedded here.

use ash::vk;

use super::context::GpuContext;
use super::error::{RenderError, VkResultExt};
use super::guard::Owned;

/// The SPIR-V magic number, the first word of every module.
pub(crate) const SPIRV_MAGIC: u32 = 0x0723_0203;

/// `shaders/mesh.vert`: lit meshes, vertex stage.
pub(crate) const MESH_VERT: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/mesh.vert.spv"));

/// `shaders/mesh.frag`: lit meshes, fragment stage.
pub(crate) const MESH_FRAG: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/mesh.frag.spv"));

/// `shaders/line.vert`: overlay lines, vertex stage.
pub(crate) const LINE_VERT: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/line.vert.spv"));

/// `shaders/line.frag`: overlay lines, fragment stage.
pub(crate) const LINE_FRAG: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/line.frag.spv"));

/// Every embedded shader with its file name under `shaders/`.
#[cfg(test)]
pub(crate) const ALL: &[(&str, &[u8])] = &[
    ("mesh.vert", MESH_VERT),
    ("mesh.frag", MESH_FRAG),
    ("line.vert", LINE_VERT),
    ("line.frag", LINE_FRAG),
];

/// The words of a little-endian SPIR-V binary. `None` when it is not one (length not a
/// multiple of four, too short for a header, or a wrong magic number).
#[must_use]
pub(crate) fn words(bytes: &[u8]) -> Option<Vec<u32>> {
    if !bytes.len().is_multiple_of(4) || bytes.len() < 20 {
        return None;
    }
    let words: Vec<u32> = bytes
        .chunks_exact(4)
        .map(|w| u32::from_le_bytes([w[0], w[1], w[2], w[3]]))
        .collect();
    (words[0] == SPIRV_MAGIC).then_some(words)
}

/// A shader module of the embedded SPIR-V `bytes`.
pub(crate) fn module<'d>(
    ctx: &'d GpuContext,
    bytes: &[u8],
) -> Result<Owned<'d, vk::ShaderModule>, RenderError> {
    let code = words(bytes).expect("build.rs embeds valid SPIR-V");
    let info = vk::ShaderModuleCreateInfo::default().code(&code);
    // SAFETY: the device is live; `code` is a complete SPIR-V module written by naga's
    // validated SPIR-V back end (the magic number is checked above).
    let module =
        unsafe { ctx.device().create_shader_module(&info, None) }.vk("vkCreateShaderModule")?;
    // SAFETY: created on this device just above; modules are only used while creating
    // pipelines, which completes before the guard drops.
    Ok(unsafe { Owned::new(ctx.device(), module) })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_shaders_are_spirv_1_0_modules() {
        for &(name, bytes) in ALL {
            let words = words(bytes).unwrap_or_else(|| panic!("{name} is not SPIR-V"));
            // Word 1 is the version: 0x00MMmm00, naga's default 1.0.
            assert_eq!(words[1], 0x0001_0000, "{name} version");
            // Word 3 is the id bound, word 4 reserved (zero).
            assert!(words[3] > 1, "{name} id bound");
            assert_eq!(words[4], 0, "{name} schema");
        }
    }

    /// The validation layer runs the SPIR-V validator (`spirv-val`) on every module created:
    /// creating each embedded shader with the layer loaded must report no error.
    #[test]
    fn embedded_shaders_pass_the_spirv_validator() {
        let layer = super::super::validation_layer_available().expect("listing layers");
        assert!(
            layer,
            "the Vulkan validation layer is not installed: apt-get install vulkan-validationlayers"
        );
        let ctx = GpuContext::new(&super::super::GpuOptions {
            device: None,
            validation: super::super::Validation::IfAvailable,
        })
        .unwrap_or_else(|e| panic!("cannot set up Vulkan: {e}"));
        assert!(
            ctx.validation_messages_counted(),
            "validation is not counting"
        );
        for &(name, bytes) in ALL {
            let module = module(&ctx, bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
            drop(module);
            assert_eq!(
                ctx.validation_errors(),
                0,
                "{name} fails SPIR-V validation (printed above)"
            );
        }
    }

    #[test]
    fn non_spirv_is_refused() {
        assert!(words(&[0; 20]).is_none());
        assert!(words(&MESH_VERT[..MESH_VERT.len() - 1]).is_none());
        assert!(words(&[3, 2, 35, 7]).is_none());
    }
}
