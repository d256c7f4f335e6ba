//! Buffers and images with their own (dedicated) memory, for the offscreen renderer.
//!
//! Allocation is manual, one `vkAllocateMemory` per resource: the renderer makes a handful of
//! long-lived resources (shared vertex and index buffers, an instance buffer, the targets and
//! a readback buffer), far below any allocation limit. Buffers live in host-visible, coherent
//! memory (device-local too where the device offers it, as lavapipe and resizable-BAR GPUs
//! do), so uploads are a plain copy without staging. `gpu-allocator` and staged uploads to
//! device-local memory come with streaming geometry.
//!
//! Invariant: every submission that uses these resources is waited on (its fence) before the
//! function that submitted it returns, so outside such a function no GPU work uses them and
//! the host may write, read or destroy them.

use ash::vk;

use super::context::GpuContext;
use super::error::{RenderError, VkResultExt};
use super::guard::Owned;
use super::memory::require_memory_type;

/// Allocates memory for `requirements` with `required` (and, if possible, `preferred`) flags.
pub(crate) fn allocate<'d>(
    ctx: &'d GpuContext,
    requirements: &vk::MemoryRequirements,
    required: vk::MemoryPropertyFlags,
    preferred: vk::MemoryPropertyFlags,
    resource: &'static str,
) -> Result<Owned<'d, vk::DeviceMemory>, RenderError> {
    let type_index = require_memory_type(
        ctx.memory_properties(),
        requirements,
        required,
        preferred,
        resource,
    )?;
    let info = vk::MemoryAllocateInfo::default()
        .allocation_size(requirements.size)
        .memory_type_index(type_index);
    // SAFETY: the device is live; `type_index` is one of its memory types (chosen from its
    // properties) and the size comes from the object's requirements.
    let memory = unsafe { ctx.device().allocate_memory(&info, None) }.vk("vkAllocateMemory")?;
    // SAFETY: allocated on this device just above; the module invariant keeps GPU work from
    // using it when the guard drops.
    Ok(unsafe { Owned::new(ctx.device(), memory) })
}

/// A host-visible buffer with its own memory. Drops the buffer, then the memory.
pub(crate) struct HostBuffer<'d> {
    /// The buffer.
    buffer: Owned<'d, vk::Buffer>,
    /// Its memory (host visible and coherent).
    memory: Owned<'d, vk::DeviceMemory>,
    /// The size in bytes the buffer was created with.
    size: u64,
}

impl<'d> HostBuffer<'d> {
    /// A buffer of `size` bytes (at least 4) for `usage`; `preferred` memory flags are used
    /// when the device has them (`DEVICE_LOCAL` for drawing, `HOST_CACHED` for reading back).
    pub(crate) fn new(
        ctx: &'d GpuContext,
        size: u64,
        usage: vk::BufferUsageFlags,
        preferred: vk::MemoryPropertyFlags,
        resource: &'static str,
    ) -> Result<Self, RenderError> {
        let device = ctx.device();
        let size = size.max(4);
        let info = vk::BufferCreateInfo::default()
            .size(size)
            .usage(usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE);
        // SAFETY: the device is live; the size is non-zero.
        let buffer = unsafe { device.create_buffer(&info, None) }.vk("vkCreateBuffer")?;
        // SAFETY: created on this device just above; the module invariant applies.
        let buffer = unsafe { Owned::new(device, buffer) };
        // SAFETY: the buffer is live and belongs to this device.
        let requirements = unsafe { device.get_buffer_memory_requirements(buffer.handle()) };
        let memory = allocate(
            ctx,
            &requirements,
            vk::MemoryPropertyFlags::HOST_VISIBLE | vk::MemoryPropertyFlags::HOST_COHERENT,
            preferred,
            resource,
        )?;
        // SAFETY: the buffer has no memory yet; the memory has the size and a type its
        // requirements allow, and offset 0 satisfies any alignment.
        unsafe { device.bind_buffer_memory(buffer.handle(), memory.handle(), 0) }
            .vk("vkBindBufferMemory")?;
        Ok(Self {
            buffer,
            memory,
            size,
        })
    }

    /// The buffer handle.
    #[must_use]
    pub(crate) fn handle(&self) -> vk::Buffer {
        self.buffer.handle()
    }

    /// The buffer's size in bytes.
    #[must_use]
    pub(crate) fn size(&self) -> u64 {
        self.size
    }

    /// Copies `bytes` into the buffer from its start.
    ///
    /// # Panics
    ///
    /// If `bytes` is longer than the buffer.
    pub(crate) fn write(&self, device: &ash::Device, bytes: &[u8]) -> Result<(), RenderError> {
        assert!(
            bytes.len() as u64 <= self.size,
            "write past the end of a buffer"
        );
        if bytes.is_empty() {
            return Ok(());
        }
        // SAFETY: the memory is host visible, belongs to `device` (the buffer's device), is
        // not mapped (every map in this module is unmapped before returning), and by the
        // module invariant no GPU work uses it.
        let mapped = unsafe {
            device.map_memory(
                self.memory.handle(),
                0,
                vk::WHOLE_SIZE,
                vk::MemoryMapFlags::empty(),
            )
        }
        .vk("vkMapMemory")?;
        debug_assert!(
            !mapped.is_null(),
            "vkMapMemory succeeded with a null pointer"
        );
        // SAFETY: the mapping covers the whole allocation (at least `self.size` >= `bytes.len()`
        // bytes) and cannot overlap `bytes`, a host allocation; nothing else accesses it now.
        // The memory is coherent, so no flush is needed before the next submission.
        unsafe {
            std::ptr::copy_nonoverlapping(bytes.as_ptr(), mapped.cast::<u8>(), bytes.len());
            device.unmap_memory(self.memory.handle());
        }
        Ok(())
    }

    /// The first `len` bytes of the buffer.
    ///
    /// # Panics
    ///
    /// If `len` exceeds the buffer's size.
    pub(crate) fn read(&self, device: &ash::Device, len: usize) -> Result<Vec<u8>, RenderError> {
        assert!(len as u64 <= self.size, "read past the end of a buffer");
        // SAFETY: as in `write`.
        let mapped = unsafe {
            device.map_memory(
                self.memory.handle(),
                0,
                vk::WHOLE_SIZE,
                vk::MemoryMapFlags::empty(),
            )
        }
        .vk("vkMapMemory")?;
        debug_assert!(
            !mapped.is_null(),
            "vkMapMemory succeeded with a null pointer"
        );
        // SAFETY: the mapping covers at least `len` bytes and stays valid until the unmap; the
        // GPU's writes were made visible to the host by a host-read barrier and the fence wait
        // (module invariant), and the memory is coherent.
        let bytes =
            unsafe { std::slice::from_raw_parts(mapped.cast::<u8>().cast_const(), len) }.to_vec();
        // SAFETY: mapped just above; the slice into it was copied out and is gone.
        unsafe { device.unmap_memory(self.memory.handle()) };
        Ok(bytes)
    }
}

/// A device-local 2D image with its memory and a view of the whole image. Drops the view,
/// the image, then the memory.
pub(crate) struct Image2d<'d> {
    /// The view of the whole image.
    view: Owned<'d, vk::ImageView>,
    /// The image.
    image: Owned<'d, vk::Image>,
    /// Its memory.
    _memory: Owned<'d, vk::DeviceMemory>,
}

impl<'d> Image2d<'d> {
    /// A `width`×`height` image of `format` for `usage`, with a view of `aspect`. The caller
    /// checked the size against the device's limits.
    pub(crate) fn new(
        ctx: &'d GpuContext,
        width: u32,
        height: u32,
        format: vk::Format,
        usage: vk::ImageUsageFlags,
        aspect: vk::ImageAspectFlags,
        resource: &'static str,
    ) -> Result<Self, RenderError> {
        let device = ctx.device();
        let info = vk::ImageCreateInfo::default()
            .image_type(vk::ImageType::TYPE_2D)
            .format(format)
            .extent(vk::Extent3D {
                width,
                height,
                depth: 1,
            })
            .mip_levels(1)
            .array_layers(1)
            .samples(vk::SampleCountFlags::TYPE_1)
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        // SAFETY: the device is live; the extent is within maxImageDimension2D (checked by the
        // caller); R8G8B8A8_UNORM colour attachments and D32_SFLOAT depth attachments with
        // optimal tiling are formats Vulkan requires every device to support.
        let image = unsafe { device.create_image(&info, None) }.vk("vkCreateImage")?;
        // SAFETY: created on this device just above; the module invariant applies.
        let image = unsafe { Owned::new(device, image) };
        // SAFETY: the image is live and belongs to this device.
        let requirements = unsafe { device.get_image_memory_requirements(image.handle()) };
        let memory = allocate(
            ctx,
            &requirements,
            vk::MemoryPropertyFlags::DEVICE_LOCAL,
            vk::MemoryPropertyFlags::empty(),
            resource,
        )?;
        // SAFETY: the image has no memory yet; the memory has the size and a type its
        // requirements allow, and offset 0 satisfies any alignment.
        unsafe { device.bind_image_memory(image.handle(), memory.handle(), 0) }
            .vk("vkBindImageMemory")?;
        let view_info = vk::ImageViewCreateInfo::default()
            .image(image.handle())
            .view_type(vk::ImageViewType::TYPE_2D)
            .format(format)
            .subresource_range(whole(aspect));
        // SAFETY: the image is live, bound to memory, and the view matches its format and
        // its only subresource.
        let view = unsafe { device.create_image_view(&view_info, None) }.vk("vkCreateImageView")?;
        // SAFETY: created on this device just above; the module invariant applies.
        let view = unsafe { Owned::new(device, view) };
        Ok(Self {
            view,
            image,
            _memory: memory,
        })
    }

    /// The image handle.
    #[must_use]
    pub(crate) fn image(&self) -> vk::Image {
        self.image.handle()
    }

    /// The view of the whole image.
    #[must_use]
    pub(crate) fn view(&self) -> vk::ImageView {
        self.view.handle()
    }
}

/// The one mip level and layer of a single-level 2D image, for `aspect`.
pub(crate) fn whole(aspect: vk::ImageAspectFlags) -> vk::ImageSubresourceRange {
    vk::ImageSubresourceRange {
        aspect_mask: aspect,
        base_mip_level: 0,
        level_count: 1,
        base_array_layer: 0,
        layer_count: 1,
    }
}

/// The copy of a whole `width`×`height` colour image into a tightly packed buffer.
pub(crate) fn whole_color_copy(width: u32, height: u32) -> vk::BufferImageCopy {
    vk::BufferImageCopy {
        buffer_offset: 0,
        // Zero row length and image height mean tightly packed.
        buffer_row_length: 0,
        buffer_image_height: 0,
        image_subresource: vk::ImageSubresourceLayers {
            aspect_mask: vk::ImageAspectFlags::COLOR,
            mip_level: 0,
            base_array_layer: 0,
            layer_count: 1,
        },
        image_offset: vk::Offset3D::default(),
        image_extent: vk::Extent3D {
            width,
            height,
            depth: 1,
        },
    }
}

/// Makes a copy's writes into `buffer` visible to host reads (after the fence).
pub(crate) fn copy_to_host_barrier(buffer: vk::Buffer) -> vk::BufferMemoryBarrier2<'static> {
    vk::BufferMemoryBarrier2::default()
        .src_stage_mask(vk::PipelineStageFlags2::COPY)
        .src_access_mask(vk::AccessFlags2::TRANSFER_WRITE)
        .dst_stage_mask(vk::PipelineStageFlags2::HOST)
        .dst_access_mask(vk::AccessFlags2::HOST_READ)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .buffer(buffer)
        .offset(0)
        .size(vk::WHOLE_SIZE)
}
