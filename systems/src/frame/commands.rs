//! The editor's commands by stable name (DESIGN §13): every menu item and shortcut maps to one,
//! and sessions name them in `command` events. A session naming a command that is not listed
//! here fails at load, before any frame runs.
//!
//! Options are set with `option.<name>=<value>`, for the names of [`OPTIONS`]: a choice takes
//! its listed values, a number any value in its [`NumberRange`] (the listed ones are presets).
//! Commands with an argument ([`EDIT_COMMANDS`]) move the selection by numbers or change its
//! behaviour.

/// A command: its stable name, the shortcut users expect (if any) and what it does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CommandInfo {
    /// The stable name used by sessions, menus and the help overlay.
    pub name: &'static str,
    /// The keyboard shortcut, as the help overlay shows it.
    pub shortcut: Option<&'static str>,
    /// One line for the help overlay and the menus.
    pub help: &'static str,
}

/// Shorthand for the table.
const fn command(
    name: &'static str,
    shortcut: Option<&'static str>,
    help: &'static str,
) -> CommandInfo {
    CommandInfo {
        name,
        shortcut,
        help,
    }
}

/// Every command, in menu order.
pub const COMMANDS: &[CommandInfo] = &[
    command("file.open", Some("Ctrl+O"), "open a scene file"),
    command(
        "save",
        Some("Ctrl+S"),
        "write the edits back into the scene files",
    ),
    command("file.write_script", None, "write the edit log as a script"),
    command(
        "file.load_script",
        None,
        "load a script and redo it onto the scene",
    ),
    command(
        "file.recover",
        None,
        "redo the unsaved gestures an unfinished session left in its journal",
    ),
    command(
        "file.discard_journal",
        None,
        "throw away the journal an unfinished session left",
    ),
    command(
        "screenshot",
        Some("F12"),
        "write the current frame as a PNG",
    ),
    command("quit", Some("Ctrl+Q"), "leave the editor"),
    command("undo", Some("Ctrl+Z"), "undo the last gesture"),
    command(
        "redo",
        Some("Ctrl+Shift+Z, Ctrl+Y"),
        "redo the gesture undone last",
    ),
    command(
        "delete",
        Some("Del"),
        "delete the selection (stowed until the session ends), or the selected wall, door or window",
    ),
    command(
        "edit.transform",
        None,
        "move or turn the selection by numbers",
    ),
    command("edit.options", None, "open the options window"),
    command(
        "simulate",
        None,
        "let the selection settle under gravity (each object with its group riding on it)",
    ),
    command("selection.clear", Some("Esc"), "clear the selection"),
    command(
        "door.toggle",
        Some("O"),
        "open the door in front of you (within 2.5 m), or close it",
    ),
    command(
        "selection.whole",
        Some("U"),
        "step up from a selected part (a drawer, a door) to what it hangs on, up to the whole object",
    ),
    command("view.walk", None, "walk at eye height"),
    command("view.fly", None, "fly freely"),
    command(
        "view.toggle_mode",
        Some("Tab"),
        "switch between walking and flying",
    ),
    command(
        "elevator.ride",
        Some("E"),
        "ride the elevator car you stand on to its next stop",
    ),
    command("view.selection_solid", None, "show the selection solid"),
    command(
        "view.selection_transparent",
        None,
        "show the selection transparent",
    ),
    command(
        "view.selection_wireframe",
        None,
        "show the selection as a wireframe",
    ),
    command("view.selection_box", None, "show the selection as its box"),
    command(
        "view.hint_lines",
        Some("H"),
        "show or hide the axis hint lines",
    ),
    command(
        "view.minimap",
        Some("M"),
        "show or hide the floor-plan minimap",
    ),
    command("view.stats", None, "show or hide the frame statistics"),
    command("view.portals", None, "show or hide the portal debug view"),
    command("view.behavior", None, "show or hide the behaviour panel"),
    command("view.knapsack", None, "show or hide the knapsack panel"),
    command(
        "view.plugins",
        None,
        "show or hide the plug-ins panel (run-time plug-ins, their procedures and errors)",
    ),
    command("help", Some("F1"), "show every mouse and key binding"),
    command(
        "knapsack.cut",
        Some("Ctrl+X"),
        "move the selection and its group into the knapsack",
    ),
    command(
        "knapsack.copy",
        Some("Ctrl+C"),
        "copy the selection and its group into the knapsack",
    ),
    command(
        "knapsack.paste",
        Some("Ctrl+V"),
        "warp the knapsack's item to the cursor",
    ),
    command(
        "knapsack.paste_copy",
        None,
        "paste a copy of the knapsack's item",
    ),
    command(
        "structure.tool=wall",
        Some("B"),
        "draw walls: click where one begins, click where it ends (Escape stops)",
    ),
    command(
        "structure.tool=door",
        Some("N"),
        "cut doors: click on a wall (width and head in the options)",
    ),
    command(
        "structure.tool=window",
        Some("I"),
        "cut windows: click on a wall (width, sill and head in the options)",
    ),
    command(
        "structure.tool=select",
        None,
        "stop drawing: clicks select and drag again",
    ),
    command("knapsack.rename", None, "rename the knapsack's item"),
    command("knapsack.delete", None, "delete the knapsack's item"),
    command(
        "knapsack.load",
        None,
        "load objects from an OBJ or .walk file into the knapsack",
    ),
];

/// The commands that take an argument after `=`: their form and what they do.
pub const EDIT_COMMANDS: &[(&str, &str)] = &[
    (
        "joint.<part>=<value>",
        "set the selected objects' part (a drawer, a door) to a value in metres or degrees",
    ),
    (
        "selection.offset=<dx>,<dy>,<dz>",
        "move the selection and its group by an offset in metres",
    ),
    (
        "selection.rotate=<x|y|z>,<degrees>",
        "turn the selection and its group about the focal object's centre",
    ),
    (
        "behavior.relocation=<name>",
        "give the selected objects this relocation procedure",
    ),
    (
        "behavior.add=<name>",
        "append an association to the selected objects' chains",
    ),
    (
        "behavior.remove=<name>",
        "take an association out of the selected objects' chains",
    ),
    (
        "behavior.move=<name>,<index>",
        "move an association to a place in the chain",
    ),
    (
        "knapsack.rename=<name>",
        "rename the knapsack's item (its focal object)",
    ),
    (
        "knapsack.select=<index>",
        "pick the knapsack's item the other knapsack commands act on",
    ),
    (
        "knapsack.load=<path>",
        "load objects from an OBJ or .walk file into the knapsack",
    ),
    (
        "structure.wall=<x1>,<y1>,<x2>,<y2>",
        "draw a wall on the eye's storey along a centre line (metres)",
    ),
    (
        "structure.door=<x1>,<y1>,<x2>,<y2>",
        "cut a door into the wall under that line on the eye's storey",
    ),
    (
        "structure.window=<x1>,<y1>,<x2>,<y2>",
        "cut a window into the wall under that line on the eye's storey",
    ),
    (
        "structure.door_at=<x>,<y>",
        "cut a door of the default width into the wall under that plan point",
    ),
    (
        "structure.window_at=<x>,<y>",
        "cut a window of the default width into the wall under that plan point",
    ),
    (
        "structure.set_wall=<k>,<x1>,<y1>,<x2>,<y2>",
        "move wall k of the eye's storey to that centre line (joined walls follow)",
    ),
    ("structure.select=<k>", "select wall k of the eye's storey"),
    (
        "structure.tool=<select|wall|door|window>",
        "what a plain click does: nothing, draw walls, cut doors, cut windows",
    ),
    (
        "elevator.call=<stop index>",
        "send the elevator car you stand on (else the nearest) to a stop",
    ),
];

/// An option: its name, the values the UI offers (the first is the default) and, for a
/// number, the range of values it takes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OptionInfo {
    /// The name in `option.<name>=<value>`.
    pub name: &'static str,
    /// The presets; the first is the default. A choice takes exactly these; a number takes
    /// these words and any number in its range.
    pub values: &'static [&'static str],
    /// For a number option, the values it takes.
    pub number: Option<NumberRange>,
}

/// The values a number option takes: finite numbers from `min` to `max`, whole ones only
/// when `whole`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NumberRange {
    /// The least value.
    pub min: f64,
    /// The greatest value.
    pub max: f64,
    /// Only whole numbers.
    pub whole: bool,
}

impl OptionInfo {
    /// What the option takes, in words (for messages and the help).
    #[must_use]
    pub fn takes(&self) -> String {
        let words: Vec<&str> = self
            .values
            .iter()
            .copied()
            .filter(|v| v.parse::<f64>().is_err())
            .collect();
        match self.number {
            None => self.values.join(" or "),
            Some(range) => {
                let kind = if range.whole {
                    "a whole number"
                } else {
                    "a number"
                };
                let number = format!("{kind} from {} to {}", range.min, range.max);
                if words.is_empty() {
                    number
                } else {
                    format!("{} or {number}", words.join(" or "))
                }
            }
        }
    }

    /// What `value` is for this option, if it takes it: one of its words, or a finite number
    /// in its range.
    #[must_use]
    pub fn accepts(&self, value: &str) -> Option<OptionValue> {
        match self.number {
            None => self.values.contains(&value).then_some(OptionValue::Word),
            Some(range) => match value.parse::<f64>() {
                Ok(n)
                    if n.is_finite()
                        && (range.min..=range.max).contains(&n)
                        && (!range.whole || n.fract() == 0.0) =>
                {
                    Some(OptionValue::Number(n))
                }
                Ok(_) => None,
                Err(_) => self.values.contains(&value).then_some(OptionValue::Word),
            },
        }
    }
}

/// A value an option takes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum OptionValue {
    /// One of its words (`on`, `faces`, `initial`, …).
    Word,
    /// A number in its range.
    Number(f64),
}

/// Every option.
pub const OPTIONS: &[OptionInfo] = &[
    OptionInfo {
        name: "grouping",
        values: &["on", "off"],
        number: None,
    },
    OptionInfo {
        name: "select_by",
        values: &["faces", "boxes"],
        number: None,
    },
    OptionInfo {
        name: "collision",
        values: &["off", "on"],
        number: None,
    },
    OptionInfo {
        name: "scaling",
        values: &["off", "on"],
        number: None,
    },
    OptionInfo {
        name: "redo",
        values: &["drop", "insert"],
        number: None,
    },
    OptionInfo {
        name: "one_reference",
        values: &["on", "off"],
        number: None,
    },
    OptionInfo {
        name: "grouping_steps",
        values: &["16", "1", "2", "4", "8", "32", "64", "256"],
        number: Some(NumberRange {
            min: 1.0,
            max: 4096.0,
            whole: true,
        }),
    },
    OptionInfo {
        name: "eye_height",
        values: &["initial", "1.6", "1.5", "1.7", "1.8", "1.2"],
        number: Some(NumberRange {
            min: 0.3,
            max: 3.0,
            whole: false,
        }),
    },
    OptionInfo {
        name: "rise",
        values: &["75", "25", "50", "90", "100"],
        number: Some(NumberRange {
            min: 0.0,
            max: 100.0,
            whole: false,
        }),
    },
    OptionInfo {
        name: "fall_acceleration",
        values: &["9.8", "2.5", "4.9", "19.6"],
        number: Some(NumberRange {
            min: 0.1,
            max: 100.0,
            whole: false,
        }),
    },
    OptionInfo {
        name: "landing_damping",
        values: &["4.5", "0", "1", "2", "3", "6", "9"],
        number: Some(NumberRange {
            min: 0.0,
            max: 50.0,
            whole: false,
        }),
    },
    OptionInfo {
        name: "small_step",
        values: &["50", "0", "25", "75"],
        number: Some(NumberRange {
            min: 0.0,
            max: 100.0,
            whole: false,
        }),
    },
    OptionInfo {
        name: "toe_hold",
        values: &["20", "0", "10", "30"],
        number: Some(NumberRange {
            min: 0.0,
            max: 100.0,
            whole: false,
        }),
    },
    OptionInfo {
        name: "walk_collision",
        values: &["on", "off"],
        number: None,
    },
    OptionInfo {
        name: "capsule_radius",
        values: &["0.25", "0.15", "0.35"],
        number: Some(NumberRange {
            min: 0.05,
            max: 1.0,
            whole: false,
        }),
    },
    OptionInfo {
        name: "step_over",
        values: &["0.35", "0.2", "0.5"],
        number: Some(NumberRange {
            min: 0.0,
            max: 1.5,
            whole: false,
        }),
    },
    OptionInfo {
        name: "elevator_speed",
        values: &["1.5", "0.5", "1", "3"],
        number: Some(NumberRange {
            min: 0.1,
            max: 20.0,
            whole: false,
        }),
    },
    OptionInfo {
        name: "simulation",
        values: &["off", "on"],
        number: None,
    },
    OptionInfo {
        name: "repulsion",
        values: &["1e-7", "0", "1e-8", "1e-6", "1e-5", "1e-4"],
        number: Some(NumberRange {
            min: 0.0,
            max: 1e-3,
            whole: false,
        }),
    },
    OptionInfo {
        name: "wall_thickness",
        values: &["0.2", "0.1", "0.3"],
        number: Some(NumberRange {
            min: 0.02,
            max: 2.0,
            whole: false,
        }),
    },
    OptionInfo {
        name: "door_width",
        values: &["0.9", "0.8", "1.2"],
        number: Some(NumberRange {
            min: 0.3,
            max: 5.0,
            whole: false,
        }),
    },
    OptionInfo {
        name: "door_head",
        values: &["2.1", "2", "2.4"],
        number: Some(NumberRange {
            min: 0.5,
            max: 10.0,
            whole: false,
        }),
    },
    OptionInfo {
        name: "window_width",
        values: &["1.2", "0.8", "2"],
        number: Some(NumberRange {
            min: 0.2,
            max: 10.0,
            whole: false,
        }),
    },
    OptionInfo {
        name: "window_sill",
        values: &["0.9", "0.6", "1.2"],
        number: Some(NumberRange {
            min: 0.0,
            max: 5.0,
            whole: false,
        }),
    },
    OptionInfo {
        name: "window_head",
        values: &["2.1", "1.8", "2.4"],
        number: Some(NumberRange {
            min: 0.1,
            max: 10.0,
            whole: false,
        }),
    },
];

/// The command called `name`.
#[must_use]
pub fn find(name: &str) -> Option<&'static CommandInfo> {
    COMMANDS.iter().find(|c| c.name == name)
}
