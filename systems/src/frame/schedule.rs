//! The editor's frame schedule (DESIGN §3): the systems in their fixed order, each declaring
//! what it reads and writes.
//!
//! Built now: 1 `input`, 2 `camera`, 3 `avatar_gravity`, 4 `pick`, 5 `drag` (then `undo` and
//! `knapsack`), 6 `relocate`, 7 `associate`, 9 `group`, 8 `collide`, 10 `sync_spatial`,
//! 11 `visibility`, 12 `render`.
//! `collide` runs after `group` rather than before it as DESIGN §3 lists it, so that what the
//! gathering met this frame is linked this frame.

use crate::association::{Behaviors, Registry};
use crate::collide::Collide;
use walkedit_ecs::{Schedule, System};

use crate::components::{CellSpan, Name, Transform, WorldBounds};
use walkedit_engine::database::WorldDb;
use walkedit_engine::visibility::{Visibility, VisibilityStats, VisibleSet};

use super::avatar::{Avatar, Viewport};
use super::camera::camera_system;
use super::collide::collide_system;
use super::copies::CopyNames;
use super::drag::{associate_system, drag_system, relocate_system};
use super::edit_log::EditLog;
use super::entities::ObjectEntities;
use super::events::Event;
use super::gravity::{avatar_gravity_system, Elevators, Gravity};
use super::group::{group_system, GroupJob};
use super::input_frame::{input_system, InputFrame};
use super::knapsack::Knapsack;
use super::knapsack_commands::knapsack_system;
use super::knapsack_load::LoadedClasses;
use super::links::LinkTable;
use super::manipulation::Drag;
use super::notice::Notice;
use super::options::ViewOptions;
use super::packet::{render_system, FramePacket};
use super::pick::pick_system;
use super::placement_epoch::PlacementEpoch;
use super::selection::{Hover, Selection};
use super::settings::Settings;
use super::stowed::Stowed;
use super::sync_spatial::{sync_spatial_system, PendingPlacements};
use super::undo::undo_system;
use super::visible::visibility_system;

/// The access of a system that applies nodes of the operation log (undo, redo, the knapsack):
/// placements through the queue and its apply point, the objects' entities, presence, links,
/// behaviours, copies, the selection and the knapsack the chunks carry.
fn applies_the_log(system: System) -> System {
    system
        .writes_resource::<PendingPlacements>()
        .writes_resource::<ObjectEntities>()
        .writes::<Transform>()
        .writes::<WorldBounds>()
        .writes::<CellSpan>()
        .writes::<Name>()
        .writes_resource::<WorldDb>()
        .writes_resource::<Visibility>()
        .writes_resource::<Selection>()
        .writes_resource::<LinkTable>()
        .writes_resource::<Behaviors>()
        .writes_resource::<EditLog>()
        .writes_resource::<Stowed>()
        .writes_resource::<Knapsack>()
        .writes_resource::<CopyNames>()
        .writes_resource::<Notice>()
        .writes_resource::<PlacementEpoch>()
}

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
                .reads_resource::<Gravity>()
                .reads_resource::<Settings>()
                .writes_resource::<Avatar>(),
        )
        .with(
            System::new("avatar_gravity", avatar_gravity_system)
                .reads_resource::<InputFrame>()
                .reads_resource::<Settings>()
                .writes_resource::<WorldDb>()
                .writes_resource::<Avatar>()
                .writes_resource::<Gravity>()
                .writes_resource::<Elevators>(),
        )
        .with(
            System::new("pick", pick_system)
                .writes_resource::<InputFrame>()
                .reads_resource::<WorldDb>()
                .reads_resource::<Avatar>()
                .reads_resource::<Viewport>()
                .writes_resource::<Selection>()
                .writes_resource::<Hover>()
                .writes_resource::<ViewOptions>()
                .writes_resource::<Settings>(),
        )
        .with(
            System::new("drag", drag_system)
                .reads_resource::<InputFrame>()
                .reads_resource::<WorldDb>()
                .reads_resource::<Registry>()
                .reads_resource::<Avatar>()
                .reads_resource::<Viewport>()
                .reads_resource::<Settings>()
                .reads_resource::<Visibility>()
                .writes_resource::<GroupJob>()
                .writes_resource::<Drag>()
                .writes_resource::<PendingPlacements>()
                .writes_resource::<Selection>()
                .writes_resource::<LinkTable>()
                .writes_resource::<EditLog>()
                .writes_resource::<Behaviors>()
                .writes_resource::<Notice>(),
        )
        .with(
            applies_the_log(System::new("undo", undo_system))
                .reads_resource::<InputFrame>()
                .reads_resource::<Drag>(),
        )
        .with(
            applies_the_log(System::new("knapsack", knapsack_system))
                .reads_resource::<InputFrame>()
                .reads_resource::<GroupJob>()
                .reads_resource::<Registry>()
                .reads_resource::<Avatar>()
                .reads_resource::<Viewport>()
                .reads_resource::<Settings>()
                .writes_resource::<LoadedClasses>()
                .writes_resource::<Drag>(),
        )
        .with(
            System::new("relocate", relocate_system)
                .reads_resource::<WorldDb>()
                .reads_resource::<Registry>()
                .writes_resource::<Drag>(),
        )
        .with(
            System::new("associate", associate_system)
                .reads_resource::<WorldDb>()
                .reads_resource::<Registry>()
                .writes_resource::<Drag>()
                .writes_resource::<PendingPlacements>()
                .writes_resource::<Selection>(),
        )
        .with(
            System::new("group", group_system)
                .reads_resource::<InputFrame>()
                .reads_resource::<WorldDb>()
                .reads_resource::<Registry>()
                .reads_resource::<Behaviors>()
                .reads_resource::<Visibility>()
                .reads_resource::<Settings>()
                .reads_resource::<EditLog>()
                .writes_resource::<GroupJob>()
                .writes_resource::<LinkTable>()
                .writes_resource::<Drag>()
                .writes_resource::<PendingPlacements>()
                .writes_resource::<Selection>(),
        )
        .with(
            System::new("collide", collide_system)
                .reads_resource::<WorldDb>()
                .reads_resource::<Visibility>()
                .reads_resource::<GroupJob>()
                .reads_resource::<PendingPlacements>()
                .reads_resource::<Settings>()
                .writes_resource::<Collide>(),
        )
        .with(
            System::new("sync_spatial", sync_spatial_system)
                .writes_resource::<PendingPlacements>()
                .reads_resource::<ObjectEntities>()
                .writes::<Transform>()
                .writes::<WorldBounds>()
                .writes::<CellSpan>()
                .writes_resource::<WorldDb>()
                .writes_resource::<Visibility>()
                .writes_resource::<PlacementEpoch>(),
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
                .reads_resource::<Elevators>()
                .writes_resource::<FramePacket>(),
        )
}
