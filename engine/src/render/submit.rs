//! One-time submissions: record a command buffer, submit it with a fence and wait for it.
//!
//! The smoke test submits this way: everything a submission uses is idle again when
//! [`submit_and_wait`] returns. The renderer's frames do not wait like this: they are two in
//! flight (`frames.rs`).

use ash::vk;

use super::context::GpuContext;
use super::error::{RenderError, VkResultExt};
use super::guard::Owned;

/// How long to wait for the GPU before reporting `VK_TIMEOUT`, in nanoseconds.
pub(crate) const FENCE_TIMEOUT_NS: u64 = 60_000_000_000;

/// Allocates a primary command buffer, lets `record` fill it, submits it on the context's queue
/// and waits for its fence. The command buffer and fence are destroyed before returning, on
/// error paths too (after the device is idle).
///
/// # Safety
///
/// Every Vulkan object the recorded commands use must stay alive until this function returns
/// (`record` receives only the command buffer, so the objects must be owned outside it).
pub(crate) unsafe fn submit_and_wait(
    ctx: &GpuContext,
    record: impl FnOnce(vk::CommandBuffer) -> Result<(), RenderError>,
) -> Result<(), RenderError> {
    let device = ctx.device();
    let alloc_info = vk::CommandBufferAllocateInfo::default()
        .command_pool(ctx.command_pool())
        .level(vk::CommandBufferLevel::PRIMARY)
        .command_buffer_count(1);
    // SAFETY: the pool belongs to this device; `GpuContext` is not `Sync`, so no other thread
    // uses the pool meanwhile (external synchronisation).
    let buffers =
        unsafe { device.allocate_command_buffers(&alloc_info) }.vk("vkAllocateCommandBuffers")?;
    debug_assert_eq!(buffers.len(), 1, "one command buffer was asked for");
    // SAFETY: allocated from this pool on this device just above; it is pending only between
    // the submit and the fence wait below, and every return in between waits for the device.
    let commands = unsafe { Owned::new(device, (ctx.command_pool(), buffers[0])) };
    let cmd = commands.handle().1;
    record(cmd)?;

    // SAFETY: the device is live; the create info is fully initialised.
    let fence = unsafe { device.create_fence(&vk::FenceCreateInfo::default(), None) }
        .vk("vkCreateFence")?;
    // SAFETY: created on this device just above; waited on before the guard drops.
    let fence = unsafe { Owned::new(device, fence) };
    let command_infos = [vk::CommandBufferSubmitInfo::default().command_buffer(cmd)];
    let submits = [vk::SubmitInfo2::default().command_buffer_infos(&command_infos)];
    // SAFETY: the command buffer is fully recorded and not pending; the fence is unsignalled;
    // the queue is externally synchronised (`GpuContext` is not `Sync`); the objects the
    // commands use outlive this call (this function's contract).
    unsafe { device.queue_submit2(ctx.queue(), &submits, fence.handle()) }.vk("vkQueueSubmit2")?;
    // SAFETY: the fence belongs to this device and was submitted with the work above.
    let waited = unsafe { device.wait_for_fences(&[fence.handle()], true, FENCE_TIMEOUT_NS) };
    if let Err(result) = waited {
        // The guards are about to destroy objects the GPU may still use: let it finish first.
        // SAFETY: the device is live; waiting has no other precondition.
        let _ = unsafe { device.device_wait_idle() };
        return Err(RenderError::Vk {
            call: "vkWaitForFences",
            result,
        });
    }
    Ok(())
}
