//! [`Command`]: a UI command, parsed once at `input` from its stable name (DESIGN §3, §13).
//!
//! # Design
//! Menus, shortcuts and sessions send commands as text (`undo`, `selection.offset=1,0,0`,
//! `option.grouping=off`; the names are listed in [`super::commands`]). The `input` system
//! parses each into a [`Command`] — arguments checked and turned into numbers, option values
//! into checked settings — so the systems match on variants and never on strings: a typo is
//! refused at input with a message naming it ([`CommandError`]), and a system cannot miss a
//! command by spelling it differently. [`Command`] prints back as its stable text, which
//! chunk labels and messages use.

use std::fmt;

use glam::{Quat, Vec2, Vec3};

use super::commands::{find, OPTIONS};
use super::events::CameraMode;
use super::settings::{check_setting, SettingError};
use walkedit_engine::scene::Axis;

use crate::association::BehaviorEdit;

/// A change of walk/fly mode asked for by a command.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModeChange {
    /// `view.walk` or `view.fly`.
    Set(CameraMode),
    /// `view.toggle_mode`.
    Toggle,
}

/// A view command: how the selection is shown, or a helper toggled.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ViewCommand {
    /// `view.selection_solid`.
    SelectionSolid,
    /// `view.selection_transparent`.
    SelectionTransparent,
    /// `view.selection_wireframe`.
    SelectionWireframe,
    /// `view.selection_box`.
    SelectionBox,
    /// `view.hint_lines`.
    HintLines,
    /// `view.portals`.
    Portals,
    /// `view.minimap`.
    Minimap,
    /// `view.stats`.
    Stats,
}

/// What the knapsack does (thesis §3.4).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum KnapsackCommand {
    /// `knapsack.cut`: the selection into the knapsack.
    Cut,
    /// `knapsack.copy`: a copy of the selection into the knapsack.
    Copy,
    /// `knapsack.paste`: the item out at the cursor.
    Paste,
    /// `knapsack.paste_copy`: a copy of the item out at the cursor.
    PasteCopy,
    /// `knapsack.delete`: the item thrown away.
    Delete,
    /// `knapsack.rename=<name>`.
    Rename(String),
    /// `knapsack.select=<index>`.
    Select(usize),
    /// `knapsack.load=<path>`.
    Load(String),
}

/// What a structure command draws (thesis §5.1): a wall, or an opening cut into a wall.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StructureItem {
    /// `structure.wall=…`.
    Wall,
    /// `structure.door=…`.
    Door,
    /// `structure.window=…`.
    Window,
}

impl StructureItem {
    /// Its word in the command (`wall`, `door`, `window`).
    #[must_use]
    pub fn word(self) -> &'static str {
        match self {
            Self::Wall => "wall",
            Self::Door => "door",
            Self::Window => "window",
        }
    }
}

/// A structure tool (thesis §5.1): what a plain click in the view does.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum StructureTool {
    /// Clicks do nothing to the structure (shift-click selects, as for objects).
    #[default]
    Select,
    /// Click, move, click draws a wall on the eye's storey (and goes on from its end).
    Wall,
    /// A click on a wall cuts a door into it.
    Door,
    /// A click on a wall cuts a window into it.
    Window,
}

impl StructureTool {
    /// Its word in `structure.tool=…`.
    #[must_use]
    pub fn word(self) -> &'static str {
        match self {
            Self::Select => "select",
            Self::Wall => "wall",
            Self::Door => "door",
            Self::Window => "window",
        }
    }
}

/// A UI command, checked (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// A command the program itself carries out (files, windows, dialogs, help, quit, and
    /// `knapsack.rename` or `knapsack.load` without an argument, which open their dialogs):
    /// its stable name.
    Program(&'static str),
    /// `undo`.
    Undo,
    /// `redo`.
    Redo,
    /// `delete`: the selection is deleted (undoably).
    Delete,
    /// `simulate`: the selection settles under gravity.
    Simulate,
    /// `selection.clear`.
    ClearSelection,
    /// `door.toggle`: the door in front of the avatar opens, or closes.
    ToggleDoor,
    /// `selection.whole`: each selected part gives way to what it hangs on (up to the whole
    /// object).
    SelectWhole,
    /// `joint.<part>=<value>`: the selected objects' part `part` at `value` (metres or degrees,
    /// held to the joint's limits).
    Joint {
        /// The part, as the class's `joint` names it.
        part: String,
        /// The value.
        value: f32,
    },
    /// `view.walk`, `view.fly` or `view.toggle_mode`.
    Mode(ModeChange),
    /// A view command.
    View(ViewCommand),
    /// `elevator.ride`: the car under the avatar to its next stop.
    ElevatorRide,
    /// `elevator.call=<stop>`.
    ElevatorCall(usize),
    /// `option.<name>=<value>`, the value checked against the option.
    Option {
        /// The option.
        name: &'static str,
        /// Its new value, as given.
        value: String,
    },
    /// `selection.offset=<dx>,<dy>,<dz>` in metres.
    Offset(Vec3),
    /// `structure.wall|door|window=<x1>,<y1>,<x2>,<y2>`: a wall drawn, or an opening cut, on
    /// the eye's storey along the plan segment from `a` to `b` (metres).
    Structure {
        /// What is drawn.
        item: StructureItem,
        /// The segment's first end.
        a: Vec2,
        /// Its second end.
        b: Vec2,
    },
    /// `structure.door_at|window_at=<x>,<y>`: a door or window of the default width (options
    /// `door_width`, `window_width`) cut into the wall of the eye's storey under that plan point,
    /// centred on it.
    CutAt {
        /// A door or a window.
        item: StructureItem,
        /// The plan point.
        at: Vec2,
    },
    /// `structure.set_wall=<k>,<x1>,<y1>,<x2>,<y2>`: wall `k` of the eye's storey moved to that
    /// centre line, the walls joined to it and what hangs on it following.
    SetWall {
        /// The wall (index into the storey's walls).
        wall: usize,
        /// Its new first end.
        a: Vec2,
        /// Its new second end.
        b: Vec2,
    },
    /// `structure.select=<k>`: wall `k` of the eye's storey selected.
    SelectWall(usize),
    /// `structure.tool=select|wall|door|window`.
    Tool(StructureTool),
    /// `selection.rotate=<x|y|z>,<degrees>`.
    Rotate {
        /// The axis.
        axis: Axis,
        /// The angle, degrees.
        degrees: f32,
    },
    /// `behavior.relocation|add|remove|move=…`.
    Behavior(BehaviorEdit),
    /// A knapsack command.
    Knapsack(KnapsackCommand),
}

/// Why a command was refused.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum CommandError {
    /// No command has that name.
    #[error(
        "unknown command {0:?} (see `walkedit --help` and docs/session-format.md for the list)"
    )]
    Unknown(String),
    /// A known command with a bad argument.
    #[error("command {command:?}: {problem}")]
    Argument {
        /// The command as given.
        command: String,
        /// What is wrong with it.
        problem: String,
    },
    /// A bad option setting.
    #[error(transparent)]
    Setting(#[from] SettingError),
}

/// The commands without an argument that a frame system carries out.
const PLAIN: &[(&str, Command)] = &[
    ("undo", Command::Undo),
    ("redo", Command::Redo),
    ("delete", Command::Delete),
    ("simulate", Command::Simulate),
    ("selection.clear", Command::ClearSelection),
    ("selection.whole", Command::SelectWhole),
    ("door.toggle", Command::ToggleDoor),
    (
        "view.walk",
        Command::Mode(ModeChange::Set(CameraMode::Walk)),
    ),
    ("view.fly", Command::Mode(ModeChange::Set(CameraMode::Fly))),
    ("view.toggle_mode", Command::Mode(ModeChange::Toggle)),
    ("elevator.ride", Command::ElevatorRide),
    (
        "view.selection_solid",
        Command::View(ViewCommand::SelectionSolid),
    ),
    (
        "view.selection_transparent",
        Command::View(ViewCommand::SelectionTransparent),
    ),
    (
        "view.selection_wireframe",
        Command::View(ViewCommand::SelectionWireframe),
    ),
    (
        "view.selection_box",
        Command::View(ViewCommand::SelectionBox),
    ),
    ("view.hint_lines", Command::View(ViewCommand::HintLines)),
    ("view.portals", Command::View(ViewCommand::Portals)),
    ("view.minimap", Command::View(ViewCommand::Minimap)),
    ("view.stats", Command::View(ViewCommand::Stats)),
    ("knapsack.cut", Command::Knapsack(KnapsackCommand::Cut)),
    ("knapsack.copy", Command::Knapsack(KnapsackCommand::Copy)),
    ("knapsack.paste", Command::Knapsack(KnapsackCommand::Paste)),
    (
        "knapsack.paste_copy",
        Command::Knapsack(KnapsackCommand::PasteCopy),
    ),
    (
        "knapsack.delete",
        Command::Knapsack(KnapsackCommand::Delete),
    ),
];

impl Command {
    /// Parses a command's stable text; refused, naming it, when it is not a command or its
    /// argument is bad.
    pub fn parse(text: &str) -> Result<Self, CommandError> {
        if let Some((_, command)) = PLAIN.iter().find(|(name, _)| *name == text) {
            return Ok(command.clone());
        }
        let argument = |problem: String| CommandError::Argument {
            command: text.to_owned(),
            problem,
        };
        if let Some(setting) = text.strip_prefix("option.") {
            check_setting(setting)?;
            let (name, value) = setting.split_once('=').unwrap_or((setting, ""));
            let name = OPTIONS
                .iter()
                .find(|o| o.name == name)
                .map(|o| o.name)
                .unwrap_or_default();
            return Ok(Self::Option {
                name,
                value: value.to_owned(),
            });
        }
        if let Some(edit) = BehaviorEdit::parse(text) {
            return edit.map(Self::Behavior).map_err(argument);
        }
        if let Some(rest) = text.strip_prefix("joint.") {
            return parse_joint(rest).map_err(argument);
        }
        if let Some((verb, arg)) = text.split_once('=') {
            return match verb {
                "selection.offset" => parse_offset(arg).map(Self::Offset),
                "selection.rotate" => {
                    parse_rotation(arg).map(|(axis, degrees)| Self::Rotate { axis, degrees })
                }
                "structure.door_at" | "structure.window_at" => {
                    let item = if verb == "structure.door_at" {
                        StructureItem::Door
                    } else {
                        StructureItem::Window
                    };
                    parse_numbers::<2>(arg, "<x>,<y> in metres").map(|v| Self::CutAt {
                        item,
                        at: Vec2::new(v[0], v[1]),
                    })
                }
                "structure.set_wall" => {
                    let (index, rest) = arg.split_once(',').unwrap_or((arg, ""));
                    let wall = index
                        .trim()
                        .parse::<usize>()
                        .map_err(|_| format!("{arg:?} is not <wall index>,<x1>,<y1>,<x2>,<y2>"));
                    wall.and_then(|wall| {
                        parse_segment(rest).map(|(a, b)| Self::SetWall { wall, a, b })
                    })
                }
                "structure.select" => arg
                    .trim()
                    .parse()
                    .map(Self::SelectWall)
                    .map_err(|_| format!("{arg:?} is not a wall index (0, 1, …)")),
                "structure.tool" => match arg.trim() {
                    "select" => Ok(Self::Tool(StructureTool::Select)),
                    "wall" => Ok(Self::Tool(StructureTool::Wall)),
                    "door" => Ok(Self::Tool(StructureTool::Door)),
                    "window" => Ok(Self::Tool(StructureTool::Window)),
                    _ => Err(format!("{arg:?} is not select, wall, door or window")),
                },
                "structure.wall" | "structure.door" | "structure.window" => {
                    let item = match verb {
                        "structure.wall" => StructureItem::Wall,
                        "structure.door" => StructureItem::Door,
                        _ => StructureItem::Window,
                    };
                    parse_segment(arg).map(|(a, b)| Self::Structure { item, a, b })
                }
                "elevator.call" => arg.trim().parse().map(Self::ElevatorCall).map_err(|_| {
                    format!("elevator.call takes a stop index (0, 1, …), not {arg:?}")
                }),
                "knapsack.rename" => {
                    check_name(arg).map(|()| Self::Knapsack(KnapsackCommand::Rename(arg.into())))
                }
                "knapsack.select" => arg
                    .trim()
                    .parse()
                    .map(|i| Self::Knapsack(KnapsackCommand::Select(i)))
                    .map_err(|_| format!("{arg:?} is not an item number")),
                "knapsack.load" if arg.trim().is_empty() => {
                    Err("knapsack.load needs a path".to_owned())
                }
                "knapsack.load" => Ok(Self::Knapsack(KnapsackCommand::Load(arg.to_owned()))),
                _ => return Err(CommandError::Unknown(text.to_owned())),
            }
            .map_err(argument);
        }
        match find(text) {
            // `knapsack.rename` and `knapsack.load` without an argument are the menu items
            // that open their dialogs: the program's.
            Some(info) => Ok(Self::Program(info.name)),
            None => Err(CommandError::Unknown(text.to_owned())),
        }
    }
}

impl fmt::Display for Command {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some((name, _)) = PLAIN.iter().find(|(_, c)| c == self) {
            return f.write_str(name);
        }
        match self {
            Self::Program(name) => f.write_str(name),
            Self::ElevatorCall(stop) => write!(f, "elevator.call={stop}"),
            Self::Option { name, value } => write!(f, "option.{name}={value}"),
            Self::Offset(v) => write!(f, "selection.offset={},{},{}", v.x, v.y, v.z),
            Self::CutAt { item, at } => {
                write!(f, "structure.{}_at={},{}", item.word(), at.x, at.y)
            }
            Self::SetWall { wall, a, b } => {
                write!(
                    f,
                    "structure.set_wall={wall},{},{},{},{}",
                    a.x, a.y, b.x, b.y
                )
            }
            Self::SelectWall(k) => write!(f, "structure.select={k}"),
            Self::Tool(t) => write!(f, "structure.tool={}", t.word()),
            Self::Structure { item, a, b } => {
                write!(
                    f,
                    "structure.{}={},{},{},{}",
                    item.word(),
                    a.x,
                    a.y,
                    b.x,
                    b.y
                )
            }
            Self::Joint { part, value } => write!(f, "joint.{part}={value}"),
            Self::Rotate { axis, degrees } => {
                write!(f, "selection.rotate={},{degrees}", letter(*axis))
            }
            Self::Behavior(BehaviorEdit::SetRelocation(name)) => {
                write!(f, "behavior.relocation={name}")
            }
            Self::Behavior(BehaviorEdit::Add(name)) => write!(f, "behavior.add={name}"),
            Self::Behavior(BehaviorEdit::Remove(name)) => write!(f, "behavior.remove={name}"),
            Self::Behavior(BehaviorEdit::Move { name, to }) => {
                write!(f, "behavior.move={name},{to}")
            }
            Self::Knapsack(KnapsackCommand::Rename(name)) => write!(f, "knapsack.rename={name}"),
            Self::Knapsack(KnapsackCommand::Select(i)) => write!(f, "knapsack.select={i}"),
            Self::Knapsack(KnapsackCommand::Load(path)) => write!(f, "knapsack.load={path}"),
            // Every other variant is in PLAIN.
            other => write!(f, "{other:?}"),
        }
    }
}

/// `<part>=<value>` of `joint.<part>=<value>`.
fn parse_joint(arg: &str) -> Result<Command, String> {
    let bad = || format!("{arg:?} is not <part>=<value> (metres or degrees)");
    let (part, value) = arg.split_once('=').ok_or_else(bad)?;
    let value: f32 = value.trim().parse().map_err(|_| bad())?;
    if part.is_empty() || part.contains(char::is_whitespace) || !value.is_finite() {
        return Err(bad());
    }
    Ok(Command::Joint {
        part: part.to_owned(),
        value,
    })
}

/// `<dx>,<dy>,<dz>` in metres.
fn parse_offset(arg: &str) -> Result<Vec3, String> {
    let parts: Vec<&str> = arg.split(',').map(str::trim).collect();
    let numbers: Result<Vec<f32>, _> = parts.iter().map(|p| p.parse::<f32>()).collect();
    match numbers {
        Ok(v) if v.len() == 3 && v.iter().all(|x| x.is_finite()) => Ok(Vec3::new(v[0], v[1], v[2])),
        _ => Err(format!("{arg:?} is not <dx>,<dy>,<dz> in metres")),
    }
}

/// `<x|y|z>,<degrees>`.
fn parse_numbers<const N: usize>(arg: &str, form: &str) -> Result<[f32; N], String> {
    let numbers: Result<Vec<f32>, _> = arg.split(',').map(|p| p.trim().parse::<f32>()).collect();
    match numbers {
        Ok(v) if v.len() == N && v.iter().all(|x| x.is_finite()) => {
            let mut out = [0.0; N];
            out.copy_from_slice(&v);
            Ok(out)
        }
        _ => Err(format!("{arg:?} is not {form}")),
    }
}

fn parse_segment(arg: &str) -> Result<(Vec2, Vec2), String> {
    let numbers: Result<Vec<f32>, _> = arg.split(',').map(|p| p.trim().parse::<f32>()).collect();
    match numbers {
        Ok(v) if v.len() == 4 && v.iter().all(|x| x.is_finite()) => {
            let (a, b) = (Vec2::new(v[0], v[1]), Vec2::new(v[2], v[3]));
            if a == b {
                Err(format!("{arg:?} has both ends at one point"))
            } else {
                Ok((a, b))
            }
        }
        _ => Err(format!("{arg:?} is not <x1>,<y1>,<x2>,<y2> in metres")),
    }
}

fn parse_rotation(arg: &str) -> Result<(Axis, f32), String> {
    let bad = || format!("{arg:?} is not <x|y|z>,<degrees>");
    let (axis, degrees) = arg.split_once(',').ok_or_else(bad)?;
    let degrees: f32 = degrees.trim().parse().map_err(|_| bad())?;
    if !degrees.is_finite() {
        return Err(bad());
    }
    let axis = match axis.trim() {
        "x" => Axis::X,
        "y" => Axis::Y,
        "z" => Axis::Z,
        _ => return Err(bad()),
    };
    Ok((axis, degrees))
}

/// Checks a `command` event's name: a listed command (with a well-formed argument), or
/// `option.<name>=<value>` with a known option and a value it takes. The error says what is
/// known. Sessions check their commands with it at load.
pub fn check_command(name: &str) -> Result<(), String> {
    Command::parse(name).map(|_| ()).map_err(|e| e.to_string())
}

/// An axis's letter.
fn letter(axis: Axis) -> char {
    match axis {
        Axis::X => 'x',
        Axis::Y => 'y',
        Axis::Z => 'z',
    }
}

/// The turn of a `selection.rotate` command.
#[must_use]
pub fn rotation(axis: Axis, degrees: f32) -> Quat {
    Quat::from_axis_angle(axis.unit(), degrees.to_radians())
}

/// A new object name: not empty, no white space or `#`.
pub fn check_name(name: &str) -> Result<(), String> {
    if name.is_empty() || name.chars().any(|c| c.is_whitespace() || c == '#') {
        Err(format!("{name:?} is not an object name"))
    } else {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::commands::COMMANDS;

    #[test]
    fn every_listed_command_parses_and_prints_back() {
        for info in COMMANDS {
            let command = Command::parse(info.name).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(command.to_string(), info.name);
        }
        for text in [
            "selection.offset=1,0,-0.5",
            "selection.rotate=z,45",
            "behavior.move=on-wall,1",
            "knapsack.rename=desk2",
            "knapsack.select=0",
            "knapsack.load=models/chair.obj",
            "elevator.call=2",
            "option.eye_height=1.63",
            "joint.drawer=0.25",
            "joint.door.leaf=-30",
            "structure.wall=1,2,3.5,2",
            "structure.door=0,-1,0,0",
            "structure.window=2,0,3,0",
            "structure.door_at=1.5,0",
            "structure.window_at=2,0.5",
            "structure.set_wall=3,0,0,4,0",
            "structure.select=2",
            "structure.tool=wall",
            "structure.tool=select",
        ] {
            assert_eq!(Command::parse(text).unwrap().to_string(), text);
        }
    }

    #[test]
    fn bad_commands_are_refused_naming_them() {
        assert_eq!(Command::parse("undo"), Ok(Command::Undo));
        assert_eq!(
            Command::parse("selection.offset=1,2,3"),
            Ok(Command::Offset(Vec3::new(1.0, 2.0, 3.0)))
        );
        for (text, says) in [
            ("undoo", "unknown command \"undoo\""),
            ("selection.offset=1,0", "<dx>,<dy>,<dz>"),
            ("selection.rotate=w,45", "<x|y|z>,<degrees>"),
            ("knapsack.rename=two words", "not an object name"),
            ("knapsack.select=first", "not an item number"),
            ("elevator.call=up", "stop index"),
            ("option.grouping=maybe", "on or off"),
            ("option.colour=red", "unknown option"),
            ("option.grouping", "<name>=<value>"),
            ("frobnicate=1", "unknown command"),
            ("joint.drawer=far", "<part>=<value>"),
            ("joint.drawer", "<part>=<value>"),
            ("joint.=1", "<part>=<value>"),
        ] {
            let e = Command::parse(text).unwrap_err().to_string();
            assert!(e.contains(says), "{text}: {e}");
        }
    }

    #[test]
    fn names_are_unique_and_checked() {
        let mut names: Vec<&str> = COMMANDS.iter().map(|c| c.name).collect();
        names.sort_unstable();
        let before = names.len();
        names.dedup();
        assert_eq!(names.len(), before, "a command name is listed twice");
        assert!(check_command("undo").is_ok());
        assert!(check_command("knapsack.paste").is_ok());
        assert!(check_command("option.grouping=off").is_ok());
        assert!(check_command("option.grouping=maybe")
            .unwrap_err()
            .contains("on or off"));
        assert!(check_command("option.colour=red")
            .unwrap_err()
            .contains("unknown option"));
        assert!(check_command("option.grouping")
            .unwrap_err()
            .contains("<name>=<value>"));
        assert!(check_command("undoo")
            .unwrap_err()
            .contains("unknown command"));
        assert!(check_command("selection.offset=1,0,-0.5").is_ok());
        assert!(check_command("selection.offset=1,0").is_err());
        assert!(check_command("selection.rotate=z,45").is_ok());
        assert!(check_command("selection.rotate=w,45").is_err());
        assert!(check_command("behavior.add=on-wall").is_ok());
        assert!(check_command("behavior.move=on-wall,one").is_err());
        assert!(check_command("knapsack.rename=desk2").is_ok());
        assert!(check_command("knapsack.rename=two words").is_err());
        assert!(check_command("knapsack.select=0").is_ok());
        assert!(check_command("knapsack.select=first").is_err());
        assert!(check_command("elevator.call=1").is_ok());
        assert!(check_command("elevator.call=up").is_err());
        assert!(check_command("elevator.ride").is_ok());
        assert!(check_command("option.eye_height=1.7").is_ok());
    }
}
