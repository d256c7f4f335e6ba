//! Two frames in flight (DESIGN §8, thesis §3.5): [`FramesInFlight`] and its [`FrameSlot`]s.
//!
//! Each slot owns what one frame needs while the GPU works on it: a command pool with one
//! command buffer (the pool is reset as a whole before recording), a fence, a timestamp
//! query pool (when the device has timestamps), the instance buffer of its frame and a
//! [`DeletionQueue`]. Frame `N` uses slot `N % 2`. Before recording it, the renderer waits for
//! that slot's previous frame (`N − 2`), reads its GPU time and empties its deletion queue; it
//! does not wait for frame `N − 1`, which the GPU may still be drawing. Frame data the host
//! writes (the instances) lives in the slot's own buffer, so writing it never races the other
//! frame; the push constants are recorded into the slot's command buffer.
//!
//! Resources shared by both slots (the vertex and index buffers, the offscreen targets) are
//! never written while in flight: to replace one, [`FramesInFlight::retire`] moves the old one
//! into the deletion queue of the newest submitted frame's slot (see `deletion.rs` for why one
//! queue suffices), or drops it at once when no frame is pending.

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

use ash::vk;

use super::context::GpuContext;
use super::deletion::DeletionQueue;
use super::error::{RenderError, VkResultExt};
use super::resource::HostBuffer;
use super::submit::FENCE_TIMEOUT_NS;

/// Frames the host may record ahead of the GPU.
pub(crate) const FRAMES_IN_FLIGHT: usize = 2;

/// How timestamps convert to time: nanoseconds per tick and the valid bits' mask.
#[derive(Clone, Copy, Debug)]
struct Timestamps {
    /// `VkPhysicalDeviceLimits::timestampPeriod`.
    period_ns: f64,
    /// Mask of `timestampValidBits`.
    mask: u64,
}

/// What one frame in flight owns. See the module docs.
pub(crate) struct FrameSlot<'c> {
    /// The context the objects below belong to.
    ctx: &'c GpuContext,
    /// The slot's own pool (reset before each recording).
    pool: vk::CommandPool,
    /// The command buffer of the slot's frame.
    cmd: vk::CommandBuffer,
    /// Signalled when the slot's frame completes.
    fence: vk::Fence,
    /// Two timestamps around the frame's rendering pass, when the device has them.
    queries: vk::QueryPool,
    /// The frame number submitted with `fence` and not yet waited for.
    pending: Option<u64>,
    /// Whether the pending frame wrote its timestamps.
    timed: bool,
    /// Per-instance data of the slot's frame (grown on demand).
    pub(crate) instances: Option<HostBuffer<'c>>,
    /// Resources dropped once the fence has signalled.
    pub(crate) deletions: DeletionQueue<'c>,
}

impl<'c> FrameSlot<'c> {
    /// A slot with its pool, command buffer, fence and (when `timestamps`) query pool.
    fn new(ctx: &'c GpuContext, timestamps: bool) -> Result<Self, RenderError> {
        let device = ctx.device();
        let mut slot = Self {
            ctx,
            pool: vk::CommandPool::null(),
            cmd: vk::CommandBuffer::null(),
            fence: vk::Fence::null(),
            queries: vk::QueryPool::null(),
            pending: None,
            timed: false,
            instances: None,
            deletions: DeletionQueue::default(),
        };
        // From here on an error drops `slot`, destroying what was made (null handles are
        // ignored by Vulkan's destroy calls).
        let pool_info = vk::CommandPoolCreateInfo::default()
            .flags(vk::CommandPoolCreateFlags::TRANSIENT)
            .queue_family_index(ctx.queue_family());
        // SAFETY: the device is live and the family is the one of its queue.
        slot.pool =
            unsafe { device.create_command_pool(&pool_info, None) }.vk("vkCreateCommandPool")?;
        let alloc_info = vk::CommandBufferAllocateInfo::default()
            .command_pool(slot.pool)
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(1);
        // SAFETY: the pool was created on this device just above and is used by no other
        // thread (the slot is not shared).
        slot.cmd = unsafe { device.allocate_command_buffers(&alloc_info) }
            .vk("vkAllocateCommandBuffers")?[0];
        // SAFETY: the device is live; the create info is fully initialised.
        slot.fence = unsafe { device.create_fence(&vk::FenceCreateInfo::default(), None) }
            .vk("vkCreateFence")?;
        if timestamps {
            let info = vk::QueryPoolCreateInfo::default()
                .query_type(vk::QueryType::TIMESTAMP)
                .query_count(2);
            // SAFETY: the device is live; timestamp queries need no feature.
            slot.queries =
                unsafe { device.create_query_pool(&info, None) }.vk("vkCreateQueryPool")?;
        }
        Ok(slot)
    }

    /// Waits for the slot's pending frame, if any, then empties its deletion queue. Returns
    /// the frame's GPU time when it was timed.
    fn wait(&mut self, timestamps: Option<Timestamps>) -> Result<Option<Duration>, RenderError> {
        let Some(_) = self.pending else {
            self.deletions.drain();
            return Ok(None);
        };
        let device = self.ctx.device();
        // SAFETY: the fence belongs to this device and was submitted with the pending frame.
        unsafe { device.wait_for_fences(&[self.fence], true, FENCE_TIMEOUT_NS) }
            .vk("vkWaitForFences")?;
        self.pending = None;
        // SAFETY: the fence is signalled and no longer used by a pending submission.
        unsafe { device.reset_fences(&[self.fence]) }.vk("vkResetFences")?;
        // The frame is complete: nothing pending uses what waited for it.
        self.deletions.drain();
        let mut gpu = None;
        if let (true, Some(t)) = (std::mem::take(&mut self.timed), timestamps) {
            let mut ticks = [0u64; 2];
            // SAFETY: both queries were reset and written by the completed frame (`timed`),
            // so their results are available; 64-bit results fit `ticks`.
            let read = unsafe {
                device.get_query_pool_results(
                    self.queries,
                    0,
                    &mut ticks,
                    vk::QueryResultFlags::TYPE_64,
                )
            };
            if read.is_ok() {
                let elapsed = ticks[1].wrapping_sub(ticks[0]) & t.mask;
                gpu = Some(Duration::from_nanos((elapsed as f64 * t.period_ns) as u64));
            }
        }
        Ok(gpu)
    }

    /// Resets the pool and begins the slot's command buffer. The slot's frame must have been
    /// waited for ([`FramesInFlight::begin`] does). A buffer left recording by an error
    /// (nothing submitted) is reset here too.
    fn begin(&mut self) -> Result<vk::CommandBuffer, RenderError> {
        debug_assert!(self.pending.is_none(), "recording a slot still in flight");
        let device = self.ctx.device();
        // SAFETY: the pool's only command buffer is not pending (the slot's frame completed
        // or was never submitted); the slot is used by one thread.
        unsafe { device.reset_command_pool(self.pool, vk::CommandPoolResetFlags::empty()) }
            .vk("vkResetCommandPool")?;
        let begin = vk::CommandBufferBeginInfo::default()
            .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
        // SAFETY: the buffer is in the initial state after the pool reset.
        unsafe { device.begin_command_buffer(self.cmd, &begin) }.vk("vkBeginCommandBuffer")?;
        Ok(self.cmd)
    }

    /// Records a reset of the timestamp queries and the first timestamp.
    fn time_start(&mut self, cmd: vk::CommandBuffer) {
        if self.queries == vk::QueryPool::null() {
            return;
        }
        let device = self.ctx.device();
        // SAFETY: `cmd` is this slot's buffer in the recording state, outside a rendering
        // pass; the pool has two timestamp queries, no longer used by a pending frame.
        unsafe {
            device.cmd_reset_query_pool(cmd, self.queries, 0, 2);
            device.cmd_write_timestamp2(cmd, vk::PipelineStageFlags2::TOP_OF_PIPE, self.queries, 0);
        }
    }

    /// Records the second timestamp.
    fn time_end(&mut self, cmd: vk::CommandBuffer) {
        if self.queries == vk::QueryPool::null() {
            return;
        }
        // SAFETY: as in `time_start`; query 1 was reset there, in the same command buffer.
        unsafe {
            self.ctx.device().cmd_write_timestamp2(
                cmd,
                vk::PipelineStageFlags2::BOTTOM_OF_PIPE,
                self.queries,
                1,
            );
        }
        self.timed = true;
    }
}

impl Drop for FrameSlot<'_> {
    fn drop(&mut self) {
        let device = self.ctx.device();
        if self.pending.is_some() {
            // SAFETY: the fence belongs to this device. On failure, wait for the whole device.
            let waited = unsafe { device.wait_for_fences(&[self.fence], true, FENCE_TIMEOUT_NS) };
            if waited.is_err() {
                // SAFETY: the device is live; waiting has no other precondition.
                let _ = unsafe { device.device_wait_idle() };
            }
        }
        self.deletions.drain();
        self.instances = None;
        // SAFETY: the slot's frame completed (waited above), so its command buffer, fence and
        // queries are not in use; each handle was made on this device or is null, which the
        // destroy calls accept; destroying the pool frees its command buffer.
        unsafe {
            device.destroy_query_pool(self.queries, None);
            device.destroy_fence(self.fence, None);
            device.destroy_command_pool(self.pool, None);
        }
    }
}

/// The two frame slots and the frame counter.
pub(crate) struct FramesInFlight<'c> {
    /// The slots; frame `N` uses `slots[N % 2]`.
    slots: [FrameSlot<'c>; FRAMES_IN_FLIGHT],
    /// The number of the next frame to record.
    next: u64,
    /// Timestamp conversion, when the device has timestamps.
    timestamps: Option<Timestamps>,
    /// GPU time of the newest frame known to be complete.
    last_gpu: Option<Duration>,
    /// Tells this ring's frame numbers apart from another ring's (unique in the process).
    id: u64,
}

/// The id of the next [`FramesInFlight`].
static NEXT_RING_ID: AtomicU64 = AtomicU64::new(0);

impl<'c> FramesInFlight<'c> {
    /// Two idle slots.
    pub(crate) fn new(ctx: &'c GpuContext) -> Result<Self, RenderError> {
        let limits = ctx.limits();
        // SAFETY: the physical device belongs to the context's live instance.
        let families = unsafe {
            ctx.instance()
                .get_physical_device_queue_family_properties(ctx.physical_device())
        };
        let valid_bits = families
            .get(ctx.queue_family() as usize)
            .map_or(0, |f| f.timestamp_valid_bits);
        let timestamps = (limits.timestamp_compute_and_graphics == vk::TRUE && valid_bits > 0)
            .then(|| Timestamps {
                period_ns: f64::from(limits.timestamp_period),
                mask: if valid_bits >= 64 {
                    u64::MAX
                } else {
                    (1u64 << valid_bits) - 1
                },
            });
        Ok(Self {
            slots: [
                FrameSlot::new(ctx, timestamps.is_some())?,
                FrameSlot::new(ctx, timestamps.is_some())?,
            ],
            next: 0,
            timestamps,
            last_gpu: None,
            id: NEXT_RING_ID.fetch_add(1, Ordering::Relaxed),
        })
    }

    /// This ring's id: a frame is named by the ring's id and its number (a window's
    /// image-available semaphore is reused once the frame that waited on it completed).
    #[must_use]
    pub(crate) fn id(&self) -> u64 {
        self.id
    }

    /// Frames submitted so far.
    #[must_use]
    pub(crate) fn submitted(&self) -> u64 {
        self.next
    }

    /// Whether GPU times are measured (the device has timestamps on its graphics queue).
    #[must_use]
    pub(crate) fn timed(&self) -> bool {
        self.timestamps.is_some()
    }

    /// GPU time of the newest frame known to be complete.
    #[must_use]
    pub(crate) fn last_gpu_time(&self) -> Option<Duration> {
        self.last_gpu
    }

    /// Waits for the slot of the next frame (frame `N − 2`), empties its deletion queue and
    /// begins its command buffer; records the first timestamp. Returns the slot.
    pub(crate) fn begin(&mut self) -> Result<(&mut FrameSlot<'c>, vk::CommandBuffer), RenderError> {
        let timestamps = self.timestamps;
        let index = (self.next % FRAMES_IN_FLIGHT as u64) as usize;
        if let Some(gpu) = self.slots[index].wait(timestamps)? {
            self.last_gpu = Some(gpu);
        }
        let slot = &mut self.slots[index];
        let cmd = slot.begin()?;
        slot.time_start(cmd);
        Ok((slot, cmd))
    }

    /// Records the second timestamp, ends the command buffer begun by [`Self::begin`] and
    /// submits it with `wait` and `signal` semaphores. Returns the frame's number.
    ///
    /// # Safety
    ///
    /// Every object the recorded commands use stays alive until the frame completes: owned
    /// by the slot, by the renderer (which waits for its frames before dropping them) or put
    /// in a deletion queue with [`Self::retire`] when replaced.
    pub(crate) unsafe fn submit(
        &mut self,
        wait: &[vk::SemaphoreSubmitInfo<'_>],
        signal: &[vk::SemaphoreSubmitInfo<'_>],
    ) -> Result<u64, RenderError> {
        let frame = self.next;
        let slot = &mut self.slots[(frame % FRAMES_IN_FLIGHT as u64) as usize];
        let device = slot.ctx.device();
        slot.time_end(slot.cmd);
        // SAFETY: the buffer is in the recording state (begun by `begin`).
        unsafe { device.end_command_buffer(slot.cmd) }.vk("vkEndCommandBuffer")?;
        let commands = [vk::CommandBufferSubmitInfo::default().command_buffer(slot.cmd)];
        let submits = [vk::SubmitInfo2::default()
            .wait_semaphore_infos(wait)
            .command_buffer_infos(&commands)
            .signal_semaphore_infos(signal)];
        // SAFETY: the command buffer is fully recorded and not pending; the fence is
        // unsignalled (reset after its last wait, or new) and not pending; the queue is
        // externally synchronised (`GpuContext` is not `Sync`); what the commands use
        // outlives the frame (this function's contract).
        let submitted = unsafe { device.queue_submit2(slot.ctx.queue(), &submits, slot.fence) }
            .vk("vkQueueSubmit2");
        if submitted.is_err() {
            slot.timed = false;
        }
        submitted?;
        slot.pending = Some(frame);
        self.next += 1;
        Ok(frame)
    }

    /// Waits for frame `frame` (if still pending) and empties its slot's deletion queue.
    pub(crate) fn wait_for(&mut self, frame: u64) -> Result<(), RenderError> {
        let timestamps = self.timestamps;
        let slot = &mut self.slots[(frame % FRAMES_IN_FLIGHT as u64) as usize];
        if slot.pending == Some(frame) {
            if let Some(gpu) = slot.wait(timestamps)? {
                self.last_gpu = Some(gpu);
            }
        }
        Ok(())
    }

    /// Waits for every pending frame, oldest first, emptying all deletion queues.
    pub(crate) fn wait_all(&mut self) -> Result<(), RenderError> {
        for frame in self.next.saturating_sub(FRAMES_IN_FLIGHT as u64)..self.next {
            self.wait_for(frame)?;
        }
        for slot in &mut self.slots {
            slot.deletions.drain();
        }
        Ok(())
    }

    /// Keeps `resource` alive until the frames that may use it — every frame submitted so
    /// far — have completed; drops it now when none is pending.
    pub(crate) fn retire(&mut self, resource: impl Sized + 'c) {
        let newest = self.next.checked_sub(1);
        match newest {
            Some(frame) => {
                let slot = &mut self.slots[(frame % FRAMES_IN_FLIGHT as u64) as usize];
                if slot.pending == Some(frame) {
                    slot.deletions.push(resource);
                } else {
                    drop(resource);
                }
            }
            None => drop(resource),
        }
    }

    /// Resources waiting in the deletion queues.
    #[must_use]
    pub(crate) fn pending_deletions(&self) -> usize {
        self.slots.iter().map(|s| s.deletions.len()).sum()
    }
}
