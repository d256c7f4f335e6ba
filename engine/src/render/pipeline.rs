//! The graphics pipelines for lit meshes (`shaders/mesh.{vert,frag}`), for dynamic rendering
//! into a colour attachment of a given format (`R8G8B8A8_UNORM` offscreen, the swapchain's
//! `B8G8R8A8_SRGB`/`_UNORM` in a window) and a `D32_SFLOAT` depth attachment.
//!
//! [`MeshPipelines`] holds, for one colour format, one layout and the pipelines of the three
//! [`MeshStyle`]s: opaque (everything, and the selection shown solid), transparent (the
//! selection drawn after the opaque meshes, alpha blended, depth tested but not written) and
//! wireframe (the selection as lines: `polygonMode LINE`, made only when the device enabled
//! `fillModeNonSolid`). All share the vertex layout and the push constants.
//!
//! Fixed choices: triangle lists; **no back-face culling** (class meshes are wound outward,
//! but OBJ models in the wild are not always, and structure faces are seen from both sides:
//! the fragment shader lights both sides alike); reversed depth (`GREATER`, cleared to 0);
//! viewport and scissor are dynamic state.

use ash::vk;
use glam::{Mat4, Vec3};

use super::context::GpuContext;
use super::error::{RenderError, VkResultExt};
use super::guard::Owned;
use super::shaders;

/// The offscreen colour attachment's format.
pub(crate) const COLOR_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;

/// The depth attachment's format.
pub(crate) const DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;

/// Floats per vertex: position, normal, colour.
pub(crate) const VERTEX_FLOATS: usize = 9;

/// Words (4 bytes) per instance: model matrix (16 floats), normal matrix as three vec4
/// columns (12), tint (4, alpha used by the transparent style), highlight flags (one `u32`,
/// [`InstanceFlags`]) and three words of padding.
pub(crate) const INSTANCE_FLOATS: usize = 36;

/// Per-instance highlight flags, mirrored by the `FLAG_*` constants of the shaders.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct InstanceFlags(pub u32);

impl InstanceFlags {
    /// No highlight.
    pub const NONE: Self = Self(0);
    /// Under the pointer (drawn lighter).
    pub const HOVERED: Self = Self(1);
    /// In the selection.
    pub const SELECTED: Self = Self(2);
    /// The focal object of the selection.
    pub const FOCAL: Self = Self(4);

    /// Whether every flag of `other` is set.
    #[must_use]
    pub const fn contains(self, other: Self) -> bool {
        self.0 & other.0 == other.0
    }
}

impl std::ops::BitOr for InstanceFlags {
    type Output = Self;

    fn bitor(self, other: Self) -> Self {
        Self(self.0 | other.0)
    }
}

/// How a mesh pipeline draws its triangles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum MeshStyle {
    /// Filled, opaque, depth written.
    Opaque,
    /// Filled, alpha blended (the tint's alpha), depth tested but not written.
    Transparent,
    /// Edges only (`polygonMode LINE`), depth tested and written.
    Wireframe,
}

/// The push constants of both stages, mirroring the `Push` block of the shaders.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PushConstants {
    /// World to clip space.
    pub(crate) view_proj: Mat4,
    /// The eye in world coordinates.
    pub(crate) eye: Vec3,
    /// Unit vector towards the key light.
    pub(crate) light_dir: Vec3,
    /// Strength of the key light.
    pub(crate) key: f32,
    /// Strength of the ambient light.
    pub(crate) ambient: f32,
    /// Whether the fragment shader encodes to sRGB (UNORM targets) or the format does.
    pub(crate) encode_srgb: bool,
}

/// Size of [`PushConstants`] in bytes (within the 128 bytes every device offers).
pub(crate) const PUSH_CONSTANT_BYTES: u32 = 112;

impl PushConstants {
    /// The bytes the shaders read: `mat4 view_proj; vec4 eye; vec4 light_dir; vec4 light`.
    #[must_use]
    pub(crate) fn to_bytes(self) -> Vec<u8> {
        let mut floats = Vec::with_capacity(28);
        floats.extend_from_slice(&self.view_proj.to_cols_array());
        floats.extend_from_slice(&self.eye.extend(1.0).to_array());
        floats.extend_from_slice(&self.light_dir.extend(0.0).to_array());
        floats.extend_from_slice(&[
            self.key,
            self.ambient,
            if self.encode_srgb { 1.0 } else { 0.0 },
            0.0,
        ]);
        let bytes: Vec<u8> = floats.iter().flat_map(|f| f.to_le_bytes()).collect();
        debug_assert_eq!(bytes.len(), PUSH_CONSTANT_BYTES as usize);
        bytes
    }
}

/// The mesh pipelines of one colour format and their shared layout. Drops the pipelines,
/// then the layout.
pub(crate) struct MeshPipelines<'d> {
    /// Filled, opaque.
    opaque: Owned<'d, vk::Pipeline>,
    /// Filled, alpha blended.
    transparent: Owned<'d, vk::Pipeline>,
    /// Lines; `None` when the device lacks `fillModeNonSolid`.
    wireframe: Option<Owned<'d, vk::Pipeline>>,
    /// The colour format they draw into.
    color_format: vk::Format,
    /// The layout: one push-constant range, no descriptor sets.
    layout: Owned<'d, vk::PipelineLayout>,
}

impl<'d> MeshPipelines<'d> {
    /// Creates the layout and the pipelines for colour attachments of `color_format` (the
    /// shader modules are destroyed afterwards).
    pub(crate) fn new(ctx: &'d GpuContext, color_format: vk::Format) -> Result<Self, RenderError> {
        let device = ctx.device();
        let ranges = [vk::PushConstantRange {
            stage_flags: vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT,
            offset: 0,
            size: PUSH_CONSTANT_BYTES,
        }];
        let layout_info = vk::PipelineLayoutCreateInfo::default().push_constant_ranges(&ranges);
        // SAFETY: the device is live; 112 bytes of push constants are within the 128 that
        // `maxPushConstantsSize` guarantees.
        let layout = unsafe { device.create_pipeline_layout(&layout_info, None) }
            .vk("vkCreatePipelineLayout")?;
        // SAFETY: created on this device just above; pipelines using it are destroyed first
        // (field order) and no pending work uses it when dropped (the renderer waits for its
        // frames before dropping its pipelines).
        let layout = unsafe { Owned::new(device, layout) };
        let make = |style| create(ctx, layout.handle(), color_format, style);
        let opaque = make(MeshStyle::Opaque)?;
        let transparent = make(MeshStyle::Transparent)?;
        let wireframe = if ctx.wireframe_supported() {
            Some(make(MeshStyle::Wireframe)?)
        } else {
            None
        };
        Ok(Self {
            opaque,
            transparent,
            wireframe,
            color_format,
            layout,
        })
    }

    /// The pipeline of `style`; `None` for a wireframe the device cannot draw.
    #[must_use]
    pub(crate) fn handle(&self, style: MeshStyle) -> Option<vk::Pipeline> {
        match style {
            MeshStyle::Opaque => Some(self.opaque.handle()),
            MeshStyle::Transparent => Some(self.transparent.handle()),
            MeshStyle::Wireframe => self.wireframe.as_ref().map(Owned::handle),
        }
    }

    /// The colour format the pipelines draw into.
    #[must_use]
    pub(crate) fn color_format(&self) -> vk::Format {
        self.color_format
    }

    /// Their layout.
    #[must_use]
    pub(crate) fn layout(&self) -> vk::PipelineLayout {
        self.layout.handle()
    }
}

/// One mesh pipeline of `style` with `layout`, drawing into `color_format`.
fn create<'d>(
    ctx: &'d GpuContext,
    layout: vk::PipelineLayout,
    color_format: vk::Format,
    style: MeshStyle,
) -> Result<Owned<'d, vk::Pipeline>, RenderError> {
    let float = 4u32;
    let bindings = [
        vk::VertexInputBindingDescription {
            binding: 0,
            stride: VERTEX_FLOATS as u32 * float,
            input_rate: vk::VertexInputRate::VERTEX,
        },
        vk::VertexInputBindingDescription {
            binding: 1,
            stride: INSTANCE_FLOATS as u32 * float,
            input_rate: vk::VertexInputRate::INSTANCE,
        },
    ];
    let attribute =
        |location: u32, binding: u32, format, floats: u32| vk::VertexInputAttributeDescription {
            location,
            binding,
            format,
            offset: floats * float,
        };
    let vec3 = vk::Format::R32G32B32_SFLOAT;
    let vec4 = vk::Format::R32G32B32A32_SFLOAT;
    let mut attributes = vec![
        attribute(0, 0, vec3, 0),
        attribute(1, 0, vec3, 3),
        attribute(2, 0, vec3, 6),
    ];
    // Model matrix columns (3..=6), normal matrix columns (7..=9), tint (10), flags (11).
    for i in 0..8 {
        attributes.push(attribute(3 + i, 1, vec4, 4 * i));
    }
    attributes.push(attribute(11, 1, vk::Format::R32_UINT, 32));
    create_pipeline(
        ctx,
        layout,
        &PipelineDesc {
            vert: shaders::MESH_VERT,
            frag: shaders::MESH_FRAG,
            bindings: &bindings,
            attributes: &attributes,
            topology: vk::PrimitiveTopology::TRIANGLE_LIST,
            wireframe: style == MeshStyle::Wireframe,
            depth_compare: Some(vk::CompareOp::GREATER),
            depth_write: style != MeshStyle::Transparent,
            blend: style == MeshStyle::Transparent,
            color_format,
        },
    )
}

/// What differs between the renderer's graphics pipelines. Shared by all: one viewport and
/// scissor as dynamic state, no back-face culling, line width 1, one sample, straight alpha
/// blending when on, and dynamic rendering into one colour attachment of `color_format` and
/// a [`DEPTH_FORMAT`] depth attachment.
pub(crate) struct PipelineDesc<'a> {
    /// The vertex shader's SPIR-V.
    pub(crate) vert: &'a [u8],
    /// The fragment shader's SPIR-V.
    pub(crate) frag: &'a [u8],
    /// The vertex buffer bindings.
    pub(crate) bindings: &'a [vk::VertexInputBindingDescription],
    /// The vertex attributes (formats the shaders' inputs declare).
    pub(crate) attributes: &'a [vk::VertexInputAttributeDescription],
    /// Triangle or line lists.
    pub(crate) topology: vk::PrimitiveTopology,
    /// Triangles rasterised as their edges (needs `fillModeNonSolid`).
    pub(crate) wireframe: bool,
    /// The depth test's comparison (reversed depth); `None` turns the test off.
    pub(crate) depth_compare: Option<vk::CompareOp>,
    /// Whether depth is written.
    pub(crate) depth_write: bool,
    /// Whether colour is alpha blended (source alpha over the target).
    pub(crate) blend: bool,
    /// The colour attachment's format.
    pub(crate) color_format: vk::Format,
}

/// Creates the graphics pipeline `desc` describes with `layout`. Wireframe without the
/// device feature is a [`RenderError::Geometry`] error.
pub(crate) fn create_pipeline<'d>(
    ctx: &'d GpuContext,
    layout: vk::PipelineLayout,
    desc: &PipelineDesc<'_>,
) -> Result<Owned<'d, vk::Pipeline>, RenderError> {
    if desc.wireframe && !ctx.wireframe_supported() {
        return Err(RenderError::Geometry(
            "wireframe drawing needs the fillModeNonSolid feature".to_owned(),
        ));
    }
    let device = ctx.device();
    let vert = shaders::module(ctx, desc.vert)?;
    let frag = shaders::module(ctx, desc.frag)?;
    let stages = [
        vk::PipelineShaderStageCreateInfo::default()
            .stage(vk::ShaderStageFlags::VERTEX)
            .module(vert.handle())
            .name(c"main"),
        vk::PipelineShaderStageCreateInfo::default()
            .stage(vk::ShaderStageFlags::FRAGMENT)
            .module(frag.handle())
            .name(c"main"),
    ];
    let vertex_input = vk::PipelineVertexInputStateCreateInfo::default()
        .vertex_binding_descriptions(desc.bindings)
        .vertex_attribute_descriptions(desc.attributes);
    let input_assembly =
        vk::PipelineInputAssemblyStateCreateInfo::default().topology(desc.topology);
    let viewport = vk::PipelineViewportStateCreateInfo::default()
        .viewport_count(1)
        .scissor_count(1);
    let polygon_mode = if desc.wireframe {
        vk::PolygonMode::LINE
    } else {
        vk::PolygonMode::FILL
    };
    let rasterization = vk::PipelineRasterizationStateCreateInfo::default()
        .polygon_mode(polygon_mode)
        .cull_mode(vk::CullModeFlags::NONE)
        .front_face(vk::FrontFace::COUNTER_CLOCKWISE)
        .line_width(1.0);
    let multisample = vk::PipelineMultisampleStateCreateInfo::default()
        .rasterization_samples(vk::SampleCountFlags::TYPE_1);
    let depth = vk::PipelineDepthStencilStateCreateInfo::default()
        .depth_test_enable(desc.depth_compare.is_some())
        .depth_write_enable(desc.depth_write)
        .depth_compare_op(desc.depth_compare.unwrap_or(vk::CompareOp::ALWAYS));
    let blend_attachments = [if desc.blend {
        vk::PipelineColorBlendAttachmentState::default()
            .blend_enable(true)
            .src_color_blend_factor(vk::BlendFactor::SRC_ALPHA)
            .dst_color_blend_factor(vk::BlendFactor::ONE_MINUS_SRC_ALPHA)
            .color_blend_op(vk::BlendOp::ADD)
            .src_alpha_blend_factor(vk::BlendFactor::ONE)
            .dst_alpha_blend_factor(vk::BlendFactor::ONE_MINUS_SRC_ALPHA)
            .alpha_blend_op(vk::BlendOp::ADD)
            .color_write_mask(vk::ColorComponentFlags::RGBA)
    } else {
        vk::PipelineColorBlendAttachmentState::default()
            .blend_enable(false)
            .color_write_mask(vk::ColorComponentFlags::RGBA)
    }];
    let blend = vk::PipelineColorBlendStateCreateInfo::default().attachments(&blend_attachments);
    let dynamic_states = [vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR];
    let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
    let color_formats = [desc.color_format];
    let mut rendering = vk::PipelineRenderingCreateInfo::default()
        .color_attachment_formats(&color_formats)
        .depth_attachment_format(DEPTH_FORMAT);
    let info = vk::GraphicsPipelineCreateInfo::default()
        .stages(&stages)
        .vertex_input_state(&vertex_input)
        .input_assembly_state(&input_assembly)
        .viewport_state(&viewport)
        .rasterization_state(&rasterization)
        .multisample_state(&multisample)
        .depth_stencil_state(&depth)
        .color_blend_state(&blend)
        .dynamic_state(&dynamic)
        .layout(layout)
        .push_next(&mut rendering);
    // SAFETY: the device is live with dynamic rendering enabled; the shader modules, the
    // layout and every referenced state struct are live for the call; the attribute formats
    // are mandatory vertex formats matching the shaders' inputs (the callers' descriptions);
    // LINE polygon mode only when fillModeNonSolid is enabled (checked above); line width 1
    // needs no wideLines; the colour format is one the caller renders into, on which
    // blending is supported (UNORM and sRGB 8-bit formats).
    let pipelines =
        unsafe { device.create_graphics_pipelines(vk::PipelineCache::null(), &[info], None) }
            .map_err(|(_, result)| RenderError::Vk {
                call: "vkCreateGraphicsPipelines",
                result,
            })?;
    // SAFETY: created on this device just above; the owner destroys it before its layout,
    // when no pending work uses it.
    Ok(unsafe { Owned::new(device, pipelines[0]) })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn push_constants_have_the_shader_layout() {
        let bytes = PushConstants {
            view_proj: Mat4::from_cols_array(&std::array::from_fn(|i| i as f32)),
            eye: Vec3::new(1.0, 2.0, 3.0),
            light_dir: Vec3::Z,
            key: 0.7,
            ambient: 0.3,
            encode_srgb: true,
        }
        .to_bytes();
        assert_eq!(bytes.len(), 112);
        let float = |i: usize| f32::from_le_bytes(bytes[i * 4..i * 4 + 4].try_into().unwrap());
        assert_eq!(float(5), 5.0, "column-major matrix");
        assert_eq!((float(16), float(18), float(19)), (1.0, 3.0, 1.0), "eye");
        assert_eq!(
            (float(22), float(24), float(25), float(26)),
            (1.0, 0.7, 0.3, 1.0),
            "light"
        );
    }
}
