//! The editor's frame schedule (DESIGN §3): the systems in their fixed order, each declaring
//! what it reads and writes.
//!
//! Built now: 1 `input`, 2 `camera`, 4 `pick`, 11 `visibility`, 12 `render`. The slots of the
//! systems still to come stay where DESIGN §3 puts them: `avatar_gravity` after `camera`;
//! `drag`, `relocate`, `associate`, `collide`, `group` and `sync_spatial` (in that order)
//! between `pick` and `visibility`.

use walkedit_ecs::{Schedule, System};
use walkedit_engine::database::WorldDb;
use walkedit_engine::visibility::{Visibility, VisibilityStats, VisibleSet};

use super::avatar::{Avatar, Viewport};
use super::camera::camera_system;
use super::input_frame::{input_system, InputFrame};
use super::options::{Settings, ViewOptions};
use super::packet::{render_system, FramePacket};
use super::pick::pick_system;
use super::selection::{Hover, Selection};
use super::visible::visibility_system;
use crate::input::Event;

/// The systems of one frame, in order.
#[must_use]
pub fn frame_schedule() -> Schedule {
    Schedule::new()
        .with(
            System::new("input", input_system)
                .reads_events::<Event>()
                .reads_resource::<Avatar>()
                .reads_resource::<Viewport>()
                .writes_resource::<InputFrame>(),
        )
        .with(
            System::new("camera", camera_system)
                .reads_resource::<InputFrame>()
                .reads_resource::<WorldDb>()
                .writes_resource::<Avatar>(),
        )
        .with(
            System::new("pick", pick_system)
                .reads_resource::<InputFrame>()
                .reads_resource::<WorldDb>()
                .reads_resource::<Avatar>()
                .reads_resource::<Viewport>()
                .writes_resource::<Selection>()
                .writes_resource::<Hover>()
                .writes_resource::<ViewOptions>()
                .writes_resource::<Settings>(),
        )
        .with(
            System::new("visibility", visibility_system)
                .reads_resource::<Avatar>()
                .reads_resource::<Viewport>()
                .reads_resource::<WorldDb>()
                .reads_resource::<Visibility>()
                .writes_resource::<VisibleSet>()
                .writes_resource::<VisibilityStats>(),
        )
        .with(
            System::new("render", render_system)
                .reads_resource::<WorldDb>()
                .reads_resource::<Avatar>()
                .reads_resource::<Viewport>()
                .reads_resource::<VisibleSet>()
                .reads_resource::<VisibilityStats>()
                .reads_resource::<Selection>()
                .reads_resource::<Hover>()
                .reads_resource::<ViewOptions>()
                .reads_resource::<InputFrame>()
                .writes_resource::<FramePacket>(),
        )
}
