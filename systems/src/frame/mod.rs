//! The systems of one frame (DESIGN §3) and the resources they share: each a plain
//! `fn(&mut World)` declaring what it reads and writes, in the fixed order of
//! [`frame_schedule`], at [`FRAME_SECONDS`] a step.
//!
//! # Design
//! `input` folds the frame's [`events::Event`]s into the [`InputFrame`] (commands are checked
//! against [`commands`]); `camera` walks or flies the [`Avatar`] (no walking through walls);
//! `avatar_gravity` keeps the walking eye over the floors and moves the elevator cars
//! ([`Gravity`], [`Elevators`], thesis §4.1); `pick` keeps the [`Hover`] and the
//! [`Selection`] as thesis §2.3.1 describes and applies the view commands; `drag` begins
//! and releases manipulations; `relocate` and `associate` move the manipulation's ADP; `group`
//! steps the gathering and publishes late members; `commit` joins them and closes a released
//! drag; `undo` and `knapsack` edit through the [`EditLog`] (every edit a chunk, thesis
//! §3.3); `sync_spatial` files moved objects in the
//! spatial index and the cells; `visibility` finds the visible set; and `render` fills the
//! [`FramePacket`] that the editor lends the renderer. Whenever objects moved the
//! [`PlacementEpoch`] goes up, so checks derived from the placements (plug-ins' systems, which
//! report into [`Warnings`]) recompute only then. The program (`walkedit`) owns the world
//! and runs this schedule; it never calls the spatial index, the probes or physics itself.
//!
//! Entities: every object, structure piece, opening, elevator car and the avatar is an entity
//! (`entities.rs`, components in [`crate::components`]). Every change of an object's placement
//! is queued on [`PendingPlacements`] and applied by `sync_spatial` ([`apply_pending`]), which
//! writes the database, the spatial and visibility indexes and the entity's components.
//!
//! Determinism: nothing here reads a clock or a hash-map order.

pub mod commands;
pub mod events;

mod avatar;
mod behaviors;
mod camera;
mod command;
mod commit;
mod copies;
mod drag;
mod edit_log;
mod end_session;
mod entities;
mod gravity;
mod group;
mod input_frame;
mod install;
mod knapsack;
mod knapsack_commands;
mod knapsack_load;
mod links;
mod manipulation;
mod notice;
mod options;
mod packet;
mod peers;
mod pick;
mod picked;
mod placement_epoch;
mod projection;
mod restructure;
mod schedule;
mod selection;
mod selection_markers;
mod settings;
mod shared;
mod shared_publish;
mod shared_receive;
mod stowed;
mod structure_drag;
mod structure_edit;
mod structure_tools;
mod sync_spatial;
mod undo;
mod visible;
mod warnings;

pub use avatar::{camera_of, clamped, Avatar, Viewport, DEFAULT_EYE_HEIGHT, MAX_PITCH_DEG};
pub use behaviors::{set_behavior, ObjectBehaviors};
pub use camera::{
    apply_move, camera_system, capsule_motion, walk_motion, walk_step, Capsule, PROBE_SPACING,
    STEP_OVER, WALK_RADIUS,
};
pub use command::{
    check_command, check_name, rotation, Command, CommandError, KnapsackCommand, ModeChange,
    StructureItem, StructureTool, ViewCommand,
};
pub use commit::commit_system;
pub use copies::{append_copy, name_taken, CopyNames};
pub use drag::{associate_system, drag_system, relocate_system};
pub use edit_log::{
    apply_chunk, apply_operation, commit, redo, undo, Chunk, EditLog, ObjectEdit, Operation,
    PlanChange,
};
pub use end_session::end_session;
pub use entities::{
    add_object, object_entity, object_row, spawn_entities, world_of, NewObject, ObjectEntities,
    LOCAL_USER,
};
pub use gravity::{
    avatar_gravity_system, car_under, floor_below, gravity_params, toe_hold_below, Elevators,
    Gravity, DEFAULT_ELEVATOR_SPEED, FLOOR_RANGE,
};
pub use group::{group_system, moving_group, GroupJob, Joiners};
pub use input_frame::{
    fold_events, input_system, key_walk, Click, InputFrame, Move, KEY_WALK_SPEED,
};
pub use install::{install_plugin, reserved_resources};
pub use knapsack::{Item, Knapsack};
pub use knapsack_commands::knapsack_system;
pub use knapsack_load::{load_into_knapsack, LoadedClasses};
pub use links::{with_links, DroppedLinks, LinkCache, LinkWrites};
pub use manipulation::Drag;
pub use notice::Notice;
pub use options::{apply_option_command, apply_view_command, ViewOptions};
pub use packet::{fill_packet, render_system, FramePacket};
pub use peers::{push_peers, PeerView, Peers};
pub use pick::{pick, pick_at, pick_system};
pub use picked::Picked;
pub use placement_epoch::PlacementEpoch;
pub use projection::{pixel_ray, world_to_pixel};
pub use restructure::{
    apply_plan, commit_plan, forget_change, plan_change, plan_entities, plan_motion, PlanEntities,
};
pub use schedule::frame_schedule;
pub use selection::{Hover, Selection};
pub use selection_markers::{mark_selection_system, MarkedSelection};
pub use settings::{check_setting, RedoMode, SelectBy, SettingError, Settings};
pub use shared::{
    find_all_links, shared_objects, world_poses, LogMark, SharedChange, SharedObject, SharedSync,
    SAME_POSE,
};
pub use shared_publish::{publish_changes, shared_publish_system};
pub use shared_receive::{apply_changes, place_with_parts, shared_receive_system};
pub use stowed::{mark_presence, set_presence, Presence, Presences, Stowed};
pub use structure_drag::{
    plan_interval, Grip, StructureDrag, END_REACH, ON_FACE, SNAP, SNAP_DEGREES, SNAP_STEP,
};
pub use structure_edit::{eye_storey, pick_structure, structure_system, StructureEdit};
pub use structure_tools::{cut_at, floor_point, next_drawn, set_wall, snap_point, DrawnStatements};
pub use sync_spatial::{apply_pending, place_now, queue, sync_spatial_system, PendingPlacements};
pub use undo::undo_system;
pub use visible::visibility_system;
pub use warnings::{Warning, Warnings};

/// The length of one frame in seconds: the fixed step of every simulation.
pub const FRAME_SECONDS: f32 = 1.0 / 64.0;
