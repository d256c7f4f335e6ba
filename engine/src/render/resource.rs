//! Buffers and images in memory from `gpu-allocator` (the context's [`Allocator`]).
//!
//! Every buffer and image of the renderer is placed by the allocator, which suballocates
//! large device-memory blocks: [`MemoryLocation::CpuToGpu`] for what the host writes each
//! frame or once (vertex, index and instance data; host visible and coherent, device local
//! too where the device offers it, as lavapipe and resizable-BAR GPUs do, so uploads are a
//! plain copy without staging), [`MemoryLocation::GpuToCpu`] for read-back buffers (host
//! cached where available) and [`MemoryLocation::GpuOnly`] for images. Host-visible
//! allocations stay mapped for their whole life.
//!
//! A resource is freed in `Drop`: the allocation goes back to the allocator first, then the
//! buffer or image is destroyed (the order of the crate's examples; nothing uses the memory
//! in between). Every allocation is freed before the context drops the allocator, because
//! each resource borrows the context. Whoever drops a resource makes sure no pending GPU
//! work uses it: the frames in flight put it in a deletion queue (`deletion.rs`) that is
//! emptied only once the frames that used it have completed; one-time submissions wait for
//! their fence before returning.

use std::sync::{Arc, Mutex, PoisonError};

use ash::vk;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme, Allocator};
use gpu_allocator::MemoryLocation;

use super::context::GpuContext;
use super::error::{RenderError, VkResultExt};
use super::guard::Owned;

/// An allocation of the context's allocator, returned to it on drop.
struct Memory {
    /// The allocator it came from.
    allocator: Arc<Mutex<Allocator>>,
    /// The allocation; `None` only while being freed.
    allocation: Option<Allocation>,
}

impl Memory {
    /// Allocates memory for `requirements` at `location` (`linear` for buffers).
    fn new(
        ctx: &GpuContext,
        requirements: vk::MemoryRequirements,
        location: MemoryLocation,
        linear: bool,
        resource: &'static str,
    ) -> Result<Self, RenderError> {
        let allocator = Arc::clone(ctx.allocator());
        let allocation = allocator
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .allocate(&AllocationCreateDesc {
                name: resource,
                requirements,
                location,
                linear,
                allocation_scheme: AllocationScheme::GpuAllocatorManaged,
            })
            .map_err(|source| RenderError::Allocation { resource, source })?;
        Ok(Self {
            allocator,
            allocation: Some(allocation),
        })
    }

    /// The allocation.
    fn allocation(&self) -> &Allocation {
        self.allocation.as_ref().expect("present until dropped")
    }

    /// The allocation, mutably (for its mapped bytes).
    fn allocation_mut(&mut self) -> &mut Allocation {
        self.allocation.as_mut().expect("present until dropped")
    }
}

impl Drop for Memory {
    fn drop(&mut self) {
        if let Some(allocation) = self.allocation.take() {
            let freed = self
                .allocator
                .lock()
                .unwrap_or_else(PoisonError::into_inner)
                .free(allocation);
            if let Err(e) = freed {
                eprintln!("walkedit: freeing device memory failed: {e}");
            }
        }
    }
}

/// A buffer with its memory. Frees the memory, then destroys the buffer.
pub(crate) struct HostBuffer<'d> {
    /// Its memory (freed first: see the module docs).
    memory: Memory,
    /// The buffer.
    buffer: Owned<'d, vk::Buffer>,
    /// The size in bytes the buffer was created with.
    size: u64,
}

impl<'d> HostBuffer<'d> {
    /// A buffer of `size` bytes (at least 4) for `usage`, in memory at `location`
    /// (`CpuToGpu` or `GpuToCpu`: mapped, so [`Self::write`] and [`Self::read`] work).
    pub(crate) fn new(
        ctx: &'d GpuContext,
        size: u64,
        usage: vk::BufferUsageFlags,
        location: MemoryLocation,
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
        // SAFETY: created on this device just above; not yet used by any GPU work, and later
        // dropped only when no pending work uses it (module docs).
        let buffer = unsafe { Owned::new(device, buffer) };
        // SAFETY: the buffer is live and belongs to this device.
        let requirements = unsafe { device.get_buffer_memory_requirements(buffer.handle()) };
        let memory = Memory::new(ctx, requirements, location, true, resource)?;
        let allocation = memory.allocation();
        // SAFETY: the buffer has no memory yet; the allocation was made for its requirements
        // (size, alignment of the offset, memory type) and is not bound to anything else.
        unsafe {
            device.bind_buffer_memory(buffer.handle(), allocation.memory(), allocation.offset())
        }
        .vk("vkBindBufferMemory")?;
        Ok(Self {
            memory,
            buffer,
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

    /// Copies `bytes` into the buffer from its start. The caller makes sure no pending GPU
    /// work reads the bytes written (module docs); the memory is coherent, so the next
    /// submission sees them without a flush.
    pub(crate) fn write(&mut self, bytes: &[u8]) -> Result<(), RenderError> {
        if bytes.len() as u64 > self.size {
            return Err(RenderError::Geometry(format!(
                "{} bytes do not fit a buffer of {}",
                bytes.len(),
                self.size
            )));
        }
        let mapped = self
            .memory
            .allocation_mut()
            .mapped_slice_mut()
            .ok_or(RenderError::NotMapped)?;
        mapped[..bytes.len()].copy_from_slice(bytes);
        Ok(())
    }

    /// The first `len` bytes of the buffer. The caller waited for the GPU's writes (fence)
    /// and made them visible to the host (a host-read barrier); the memory is coherent.
    pub(crate) fn read(&self, len: usize) -> Result<Vec<u8>, RenderError> {
        let mapped = self
            .memory
            .allocation()
            .mapped_slice()
            .ok_or(RenderError::NotMapped)?;
        mapped.get(..len).map(<[u8]>::to_vec).ok_or_else(|| {
            RenderError::Geometry(format!("{len} bytes read from a buffer of {}", self.size))
        })
    }
}

/// A device-local 2D image with its memory and a view of the whole image. Destroys the
/// view, frees the memory, then destroys the image.
pub(crate) struct Image2d<'d> {
    /// The view of the whole image.
    view: Owned<'d, vk::ImageView>,
    /// Its memory.
    _memory: Memory,
    /// The image.
    image: Owned<'d, vk::Image>,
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
        // caller); the renderer's formats (R8G8B8A8_UNORM colour, D32_SFLOAT depth, with
        // optimal tiling and attachment/transfer usage) are ones Vulkan requires every device
        // to support.
        let image = unsafe { device.create_image(&info, None) }.vk("vkCreateImage")?;
        // SAFETY: created on this device just above; dropped only when no pending work uses
        // it (module docs).
        let image = unsafe { Owned::new(device, image) };
        // SAFETY: the image is live and belongs to this device.
        let requirements = unsafe { device.get_image_memory_requirements(image.handle()) };
        let memory = Memory::new(ctx, requirements, MemoryLocation::GpuOnly, false, resource)?;
        let allocation = memory.allocation();
        // SAFETY: the image has no memory yet; the allocation was made for its requirements
        // (optimal tiling, so `linear: false` keeps it apart from linear resources per
        // bufferImageGranularity) and is not bound to anything else.
        unsafe {
            device.bind_image_memory(image.handle(), allocation.memory(), allocation.offset())
        }
        .vk("vkBindImageMemory")?;
        let view_info = vk::ImageViewCreateInfo::default()
            .image(image.handle())
            .view_type(vk::ImageViewType::TYPE_2D)
            .format(format)
            .subresource_range(whole(aspect));
        // SAFETY: the image is live, bound to memory, and the view matches its format and
        // its only subresource.
        let view = unsafe { device.create_image_view(&view_info, None) }.vk("vkCreateImageView")?;
        // SAFETY: created on this device just above; dropped with the image.
        let view = unsafe { Owned::new(device, view) };
        Ok(Self {
            view,
            _memory: memory,
            image,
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
/// A barrier on `range` of `image` within one queue family: from the `src` (stage, access)
/// pair to the `dst` pair, changing the layout from `layouts.0` to `layouts.1`.
pub(crate) fn image_barrier(
    image: vk::Image,
    range: vk::ImageSubresourceRange,
    src: (vk::PipelineStageFlags2, vk::AccessFlags2),
    dst: (vk::PipelineStageFlags2, vk::AccessFlags2),
    layouts: (vk::ImageLayout, vk::ImageLayout),
) -> vk::ImageMemoryBarrier2<'static> {
    vk::ImageMemoryBarrier2::default()
        .src_stage_mask(src.0)
        .src_access_mask(src.1)
        .dst_stage_mask(dst.0)
        .dst_access_mask(dst.1)
        .old_layout(layouts.0)
        .new_layout(layouts.1)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .image(image)
        .subresource_range(range)
}
