//! The Vulkan smoke test: clear an image on the GPU and read it back.
//!
//! It exercises the whole path a rendered frame takes to a PNG (image and buffer creation,
//! memory from the allocator, a one-time command buffer, synchronization2 barriers, a fenced submit, a host
//! read) without shaders, so a broken driver or setup shows up before the renderer does.

use ash::vk;

use super::context::GpuContext;
use super::error::{RenderError, VkResultExt};
use super::resource::{copy_to_host_barrier, image_barrier, whole_color_copy, HostBuffer, Image2d};
use super::submit::submit_and_wait;
use gpu_allocator::MemoryLocation;

/// The image format of the smoke test: 8-bit RGBA, normalised.
const FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;

/// Bytes per pixel of [`FORMAT`].
const BYTES_PER_PIXEL: u64 = 4;

/// Clears a `width`×`height` `R8G8B8A8_UNORM` image to `rgba` on the GPU and returns its pixels,
/// tightly packed RGBA8, rows top to bottom (`width * height * 4` bytes).
///
/// Every object it creates is destroyed before it returns, on error paths too.
pub fn clear_and_read_back(
    ctx: &GpuContext,
    width: u32,
    height: u32,
    rgba: [f32; 4],
) -> Result<Vec<u8>, RenderError> {
    let max = ctx.limits().max_image_dimension2_d;
    let size_error = || RenderError::ImageSize { width, height, max };
    if width == 0 || height == 0 || width > max || height > max {
        return Err(size_error());
    }
    let byte_len = u64::from(width) * u64::from(height) * BYTES_PER_PIXEL;
    let len = usize::try_from(byte_len).map_err(|_| size_error())?;
    let device = ctx.device();

    let image = Image2d::new(
        ctx,
        width,
        height,
        FORMAT,
        // Colour-attachment usage only makes the image viewable; the test clears and copies.
        vk::ImageUsageFlags::TRANSFER_DST
            | vk::ImageUsageFlags::TRANSFER_SRC
            | vk::ImageUsageFlags::COLOR_ATTACHMENT,
        vk::ImageAspectFlags::COLOR,
        "the cleared image",
    )?;
    let readback = HostBuffer::new(
        ctx,
        byte_len,
        vk::BufferUsageFlags::TRANSFER_DST,
        MemoryLocation::GpuToCpu,
        "the readback buffer",
    )?;
    let (image_handle, buffer) = (image.image(), readback.handle());
    // SAFETY: the image, its memory and the readback buffer are owned here and outlive the call.
    unsafe {
        submit_and_wait(ctx, |cmd| {
            record(device, cmd, image_handle, buffer, width, height, rgba)
        })
    }?;
    readback.read(len)
}

/// Records the clear, the copy into `buffer` and the barriers around them into `cmd`.
fn record(
    device: &ash::Device,
    cmd: vk::CommandBuffer,
    image: vk::Image,
    buffer: vk::Buffer,
    width: u32,
    height: u32,
    rgba: [f32; 4],
) -> Result<(), RenderError> {
    let color = vk::ImageSubresourceRange {
        aspect_mask: vk::ImageAspectFlags::COLOR,
        base_mip_level: 0,
        level_count: 1,
        base_array_layer: 0,
        layer_count: 1,
    };
    let image_barrier = |src_stage, src_access, dst_stage, dst_access, old, new| {
        image_barrier(
            image,
            color,
            (src_stage, src_access),
            (dst_stage, dst_access),
            (old, new),
        )
    };
    type S = vk::PipelineStageFlags2;
    type A = vk::AccessFlags2;
    type L = vk::ImageLayout;

    // Nothing to wait for: the old contents are discarded (UNDEFINED).
    let to_clear = [image_barrier(
        S::NONE,
        A::NONE,
        S::CLEAR,
        A::TRANSFER_WRITE,
        L::UNDEFINED,
        L::TRANSFER_DST_OPTIMAL,
    )];
    // The copy reads what the clear wrote.
    let to_copy = [image_barrier(
        S::CLEAR,
        A::TRANSFER_WRITE,
        S::COPY,
        A::TRANSFER_READ,
        L::TRANSFER_DST_OPTIMAL,
        L::TRANSFER_SRC_OPTIMAL,
    )];
    // The host reads what the copy wrote, after the fence.
    let to_host = [copy_to_host_barrier(buffer)];
    let clear_value = vk::ClearColorValue { float32: rgba };
    let region = whole_color_copy(width, height);

    let begin =
        vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
    // SAFETY: `cmd` was freshly allocated from a pool of this device and is in the initial
    // state; the pool is externally synchronised (`GpuContext` is not `Sync`). The image and
    // the buffer are live, bound to memory, and were created with the usages these commands
    // need (TRANSFER_DST|TRANSFER_SRC, TRANSFER_DST); the layouts follow the barriers; the
    // copy region lies inside both; synchronization2 was enabled at device creation.
    unsafe {
        device
            .begin_command_buffer(cmd, &begin)
            .vk("vkBeginCommandBuffer")?;
        device.cmd_pipeline_barrier2(
            cmd,
            &vk::DependencyInfo::default().image_memory_barriers(&to_clear),
        );
        device.cmd_clear_color_image(cmd, image, L::TRANSFER_DST_OPTIMAL, &clear_value, &[color]);
        device.cmd_pipeline_barrier2(
            cmd,
            &vk::DependencyInfo::default().image_memory_barriers(&to_copy),
        );
        device.cmd_copy_image_to_buffer(cmd, image, L::TRANSFER_SRC_OPTIMAL, buffer, &[region]);
        device.cmd_pipeline_barrier2(
            cmd,
            &vk::DependencyInfo::default().buffer_memory_barriers(&to_host),
        );
        device.end_command_buffer(cmd).vk("vkEndCommandBuffer")?;
    }
    Ok(())
}
