//! The editor's frame schedule (DESIGN §3): the systems in their fixed order, each declaring
//! what it reads and writes.
//!
//! Built now: 1 `input`, 2 `camera`, 3 `avatar_gravity`, 4 `pick`, 5 `drag`, 6 `relocate`,
//! 7 `associate`, 9 `group`, then `commit`, `undo` and `knapsack`, `shared_receive` (a
//! peer's changes, when joined to a shared document), 10 `sync_spatial`, `shared_publish`
//! (the gestures committed, for the peers), 11 `visibility`, 12 `render`.
//!
//! Two departures from DESIGN §3's table. `commit` joins the late members `group` published
//! and closes a released drag, after `group` so that data flows one way (the release is an
//! event the frame's systems handle in order); `undo` and `knapsack` run after it, so an
//! `undo` in the frame of a release undoes that drag. There is no `collide` step: collision is
//! the `solid` and `settle` associations a drag appends under `option.collision` and
//! `option.simulation`, which keep their own warm starts, and the collision-link model
//! (`crate::collide`) that a per-frame step would keep is read by no system, so it is not
//! scheduled.

use crate::association::{Behavior, ClassBehaviors, Registry};
use walkedit_ecs::{Schedule, System};

use crate::components::{
    Body, CachedLinks, CellSpan, ClassRef, Focal, Joint, Name, ObjectIndex, OpeningOrigin, Part,
    Parts, PieceIndex, PlanIndex, Selected, SpatialSlot, Statement, Structure, Transform,
    WorldBounds,
};
use walkedit_engine::database::WorldDb;
use walkedit_engine::visibility::{Visibility, VisibilityStats, VisibleSet};

use super::avatar::{Avatar, Viewport};
use super::camera::camera_system;
use super::commit::commit_system;
use super::copies::CopyNames;
use super::drag::{associate_system, drag_system, relocate_system};
use super::edit_log::EditLog;
use super::entities::ObjectEntities;
use super::events::Event;
use super::gravity::{avatar_gravity_system, Elevators, Gravity};
use super::group::{group_system, GroupJob, Joiners};
use super::input_frame::{input_system, InputFrame};
use super::knapsack::Knapsack;
use super::knapsack_commands::knapsack_system;
use super::knapsack_load::LoadedClasses;
use super::links::DroppedLinks;
use super::manipulation::Drag;
use super::notice::Notice;
use super::options::ViewOptions;
use super::packet::{render_system, FramePacket};
use super::peers::Peers;
use super::pick::pick_system;
use super::placement_epoch::PlacementEpoch;
use super::selection::{Hover, Selection};
use super::selection_markers::{mark_selection_system, MarkedSelection};
use super::settings::Settings;
use super::shared::SharedSync;
use super::shared_publish::shared_publish_system;
use super::shared_receive::shared_receive_system;
use super::stowed::Stowed;
use super::structure_edit::{structure_system, StructureEdit};
use super::structure_tools::DrawnStatements;
use super::sync_spatial::{sync_spatial_system, PendingPlacements};
use super::undo::undo_system;
use super::visible::visibility_system;
use crate::objects::reads_objects;

/// The access of a system that reads and writes the association cache through a
/// [`LinkCache`](super::links::LinkCache): the objects' links, what lost one, and what each
/// linked entity is.
fn uses_links(system: System) -> System {
    reads_objects(system)
        .writes::<CachedLinks>()
        .writes_resource::<DroppedLinks>()
        .reads::<ObjectIndex>()
}

/// The access of a system that applies nodes of the operation log (undo, redo, the knapsack):
/// placements through the queue and its apply point, the objects' entities, presence, links,
/// behaviours, copies, the selection and the knapsack the chunks carry.
fn applies_the_log(system: System) -> System {
    uses_links(system)
        .writes_resource::<PendingPlacements>()
        .writes_resource::<ObjectEntities>()
        .writes::<ObjectIndex>()
        .writes::<SpatialSlot>()
        .writes::<Statement>()
        .writes::<Body>()
        .writes::<ClassRef>()
        .writes::<Transform>()
        .writes::<WorldBounds>()
        .writes::<CellSpan>()
        .writes::<Name>()
        .writes::<Part>()
        .writes::<Joint>()
        .writes::<Parts>()
        .writes_resource::<WorldDb>()
        .writes_resource::<Visibility>()
        .writes_resource::<Selection>()
        .writes::<Behavior>()
        .reads_resource::<ClassBehaviors>()
        .writes_resource::<EditLog>()
        .writes::<Stowed>()
        .writes_resource::<Knapsack>()
        .writes_resource::<CopyNames>()
        .writes_resource::<Notice>()
        .writes_resource::<PlacementEpoch>()
        .writes::<Structure>()
        .writes::<PlanIndex>()
        .writes::<PieceIndex>()
        .writes::<OpeningOrigin>()
        .writes_resource::<Avatar>()
        .reads_resource::<Settings>()
        .writes_resource::<DrawnStatements>()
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
            reads_objects(System::new("pick", pick_system))
                .writes_resource::<InputFrame>()
                .reads_resource::<Avatar>()
                .reads_resource::<Viewport>()
                .writes_resource::<Selection>()
                .writes_resource::<Hover>()
                .writes_resource::<ViewOptions>()
                .writes_resource::<Settings>(),
        )
        .with(
            uses_links(System::new("drag", drag_system))
                .reads_resource::<InputFrame>()
                .reads_resource::<Registry>()
                .reads_resource::<Avatar>()
                .reads_resource::<Viewport>()
                .reads_resource::<Settings>()
                .reads_resource::<GroupJob>()
                .writes_resource::<Drag>()
                .writes_resource::<PendingPlacements>()
                .writes_resource::<Selection>()
                .writes_resource::<EditLog>()
                .writes::<Behavior>()
                .reads_resource::<ClassBehaviors>()
                .writes_resource::<Notice>(),
        )
        .with(
            applies_the_log(System::new("structure", structure_system))
                .reads_resource::<InputFrame>()
                .reads_resource::<Viewport>()
                .writes_resource::<StructureEdit>(),
        )
        .with(
            reads_objects(System::new("relocate", relocate_system))
                .reads_resource::<Registry>()
                .writes_resource::<Drag>(),
        )
        .with(
            reads_objects(System::new("associate", associate_system))
                .reads_resource::<Registry>()
                .writes_resource::<Drag>()
                .writes_resource::<PendingPlacements>()
                .writes_resource::<Selection>(),
        )
        .with(
            uses_links(System::new("group", group_system))
                .reads_resource::<InputFrame>()
                .reads_resource::<Registry>()
                .reads::<Behavior>()
                .reads_resource::<ClassBehaviors>()
                .reads_resource::<Visibility>()
                .reads_resource::<Settings>()
                .reads_resource::<EditLog>()
                .reads_resource::<Drag>()
                .writes_resource::<GroupJob>()
                .writes_resource::<Joiners>()
                .writes_resource::<Selection>(),
        )
        .with(
            uses_links(System::new("commit", commit_system))
                .writes_resource::<Joiners>()
                .writes_resource::<Drag>()
                .writes_resource::<EditLog>()
                .writes_resource::<Selection>()
                .writes_resource::<PendingPlacements>(),
        )
        .with(
            applies_the_log(System::new("undo", undo_system))
                .reads_resource::<InputFrame>()
                .reads_resource::<Drag>(),
        )
        .with(
            applies_the_log(System::new("knapsack", knapsack_system))
                .reads_resource::<StructureEdit>()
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
            applies_the_log(System::new("shared_receive", shared_receive_system))
                .reads_resource::<Drag>()
                .writes_resource::<SharedSync>(),
        )
        .with(
            System::new("sync_spatial", sync_spatial_system)
                .writes_resource::<PendingPlacements>()
                .reads::<ObjectIndex>()
                .reads::<ClassRef>()
                .reads::<SpatialSlot>()
                .writes::<Transform>()
                .writes::<WorldBounds>()
                .writes::<CellSpan>()
                .writes_resource::<WorldDb>()
                .writes_resource::<Visibility>()
                .writes_resource::<PlacementEpoch>(),
        )
        .with(
            uses_links(System::new("shared_publish", shared_publish_system))
                .reads::<Behavior>()
                .reads::<Stowed>()
                .reads_resource::<ClassBehaviors>()
                .reads_resource::<EditLog>()
                .reads_resource::<Drag>()
                .reads_resource::<InputFrame>()
                .reads_resource::<Selection>()
                .writes_resource::<PendingPlacements>()
                .writes_resource::<SharedSync>(),
        )
        .with(
            System::new("mark_selection", mark_selection_system)
                .reads_resource::<Selection>()
                .writes_resource::<MarkedSelection>()
                .writes::<Selected>()
                .writes::<Focal>(),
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
            reads_objects(System::new("render", render_system))
                .reads_resource::<StructureEdit>()
                .reads::<Structure>()
                .reads::<PlanIndex>()
                .reads::<PieceIndex>()
                .reads_resource::<Avatar>()
                .reads_resource::<Viewport>()
                .reads_resource::<VisibleSet>()
                .reads_resource::<VisibilityStats>()
                .reads_resource::<Selection>()
                .reads_resource::<Hover>()
                .reads_resource::<ViewOptions>()
                .reads_resource::<InputFrame>()
                .reads_resource::<Elevators>()
                .reads_resource::<Peers>()
                .writes_resource::<FramePacket>(),
        )
}
