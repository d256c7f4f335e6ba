//! The `undo` system (thesis §3.3): `undo` and `redo` of the operation log, one chunk each.
//!
//! It runs right after `drag` and before `knapsack`. Like the knapsack, it first applies what
//! the drag system queued this frame ([`apply_pending`]), so the chunk it undoes starts from
//! the placements the user sees; a drag in progress must be finished first. In a frame with
//! both, `undo` and `redo` come before the knapsack's commands.

use walkedit_ecs::World;

use super::command::Command;
use super::edit_log;
use super::input_frame::InputFrame;
use super::manipulation::Drag;
use super::notice::Notice;
use super::sync_spatial::apply_pending;

/// The `undo` system (see the module docs).
pub fn undo_system(world: &mut World) {
    let commands: Vec<Command> = world
        .resource::<InputFrame>()
        .commands
        .iter()
        .filter(|c| matches!(c, Command::Undo | Command::Redo))
        .cloned()
        .collect();
    if commands.is_empty() {
        return;
    }
    apply_pending(world);
    for command in commands {
        let say = if world.resource::<Drag>().is_active() {
            Some(format!("{command}: finish the drag first"))
        } else if command == Command::Undo {
            (!edit_log::undo(world)).then(|| "nothing to undo".to_owned())
        } else {
            (!edit_log::redo(world)).then(|| "nothing to redo".to_owned())
        };
        if let Some(message) = say {
            world.resource_mut::<Notice>().0 = Some(message);
        }
    }
}
