//! The `input` system (DESIGN §3 step 1): folds the events of a frame into the [`InputFrame`]
//! resource that every later system reads.
//!
//! What persists from frame to frame: the pointer pixel, the buttons held and the modifiers
//! held. The modifiers held are those of the latest `down`, `up` or `key` event (each carries
//! the modifiers held when it happened); a window sends a `key` event named after the modifier
//! (`shift`, `alt`, `ctrl`) with the new set when one is pressed or released, and a session
//! does the same, so "holding shift" is `{ "key": "Shift", "mods": ["shift"] }` and letting go
//! is `{ "key": "Shift" }`.
//!
//! What lasts one frame: the presses and releases of buttons (with the pointer where they
//! happened), the keys pressed, the UI commands, and the [`Move`]s for the camera system, in
//! event order. `pointer_world` events are projected through the camera as it stands at that
//! point of the frame (a `camera` event earlier in the same frame counts). Keys W/A/S/D and
//! the arrow keys (without Ctrl or Alt) are a frame of walking at [`KEY_WALK_SPEED`]: a window
//! sends one per frame while the key is held.

use walkedit_ecs::{StateHash, StateHasher, World};

use super::avatar::{camera_of, Avatar, Viewport};
use super::command::{Command, ModeChange};
use super::events::{Button, CameraPose, Event, Mods};
use super::picked::Picked;
use super::projection::world_to_pixel;

/// The walking speed of the W/A/S/D and arrow keys, metres per second.
pub const KEY_WALK_SPEED: f32 = 1.4;

/// A button press or release and where the pointer was.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Click {
    /// The button.
    pub button: Button,
    /// The modifiers held with it.
    pub mods: Mods,
    /// The pointer pixel at the time, if the pointer was ever placed.
    pub pointer: Option<[f32; 2]>,
    /// For a press, what it picked (filled by the `pick` system, once per press).
    pub hit: Option<Picked>,
}

/// One thing the camera system applies to the avatar, in event order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Move {
    /// Set the pose and mode (a `camera` event).
    Set(CameraPose),
    /// Walk for one frame: speeds in metres per second, turns in degrees.
    Walk {
        /// Forward speed (negative walks back).
        forward: f32,
        /// Sideways speed (positive to the right).
        strafe: f32,
        /// Turn to the left, degrees.
        turn_deg: f32,
        /// Look up, degrees.
        pitch_deg: f32,
    },
    /// Change the mode.
    Mode(ModeChange),
}

/// This frame's input, folded from its events (resource; see the module docs).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct InputFrame {
    /// The events of this frame, as they came.
    pub events: Vec<Event>,
    /// The pointer pixel (origin top left); `None` until the pointer is first placed.
    pub pointer: Option<[f32; 2]>,
    /// The buttons held, in the order left, middle, right.
    pub held: [bool; 3],
    /// The modifiers held.
    pub mods: Mods,
    /// Buttons pressed this frame.
    pub pressed: Vec<Click>,
    /// Buttons released this frame.
    pub released: Vec<Click>,
    /// Keys pressed this frame with their modifiers.
    pub keys: Vec<(String, Mods)>,
    /// Camera moves of this frame, in order.
    pub moves: Vec<Move>,
    /// UI commands of this frame, in order, parsed.
    pub commands: Vec<Command>,
    /// The commands of this frame refused at input, with why (for the status line).
    pub refused: Vec<String>,
}

impl InputFrame {
    /// Whether the button is held.
    #[must_use]
    pub fn is_held(&self, button: Button) -> bool {
        self.held[button_index(button)]
    }
}

impl StateHash for InputFrame {
    /// What persists between frames: the pointer, the buttons and the modifiers held.
    fn state_hash(&self, hasher: &mut StateHasher) {
        hasher.add(&self.pointer);
        hasher.add(&self.held);
        hasher.add(&[self.mods.shift, self.mods.alt, self.mods.ctrl]);
    }
}

/// The slot of a button in [`InputFrame::held`].
fn button_index(button: Button) -> usize {
    match button {
        Button::Left => 0,
        Button::Middle => 1,
        Button::Right => 2,
    }
}

/// The walk of one frame a walking key stands for (forward, strafe), if it is one.
#[must_use]
pub fn key_walk(key: &str) -> Option<(f32, f32)> {
    let s = KEY_WALK_SPEED;
    match key.to_ascii_lowercase().as_str() {
        "w" | "up" | "arrowup" => Some((s, 0.0)),
        "s" | "down" | "arrowdown" => Some((-s, 0.0)),
        "a" | "left" | "arrowleft" => Some((0.0, -s)),
        "d" | "right" | "arrowright" => Some((0.0, s)),
        _ => None,
    }
}

/// Folds `events` into `frame`: clears what lasts one frame and updates what persists.
/// `pose` is the avatar's pose at the start of the frame (for `pointer_world`).
pub fn fold_events(
    frame: &mut InputFrame,
    events: &[Event],
    mut pose: CameraPose,
    viewport: Viewport,
) {
    frame.events.clear();
    frame.events.extend_from_slice(events);
    frame.pressed.clear();
    frame.released.clear();
    frame.keys.clear();
    frame.moves.clear();
    frame.commands.clear();
    frame.refused.clear();
    for event in events {
        match event {
            Event::Pointer(pixel) => {
                if pixel.iter().all(|c| c.is_finite()) {
                    frame.pointer = Some(*pixel);
                }
            }
            Event::PointerWorld(point) => {
                if let Some(pixel) = world_to_pixel(&camera_of(&pose), viewport, *point) {
                    frame.pointer = Some(pixel);
                }
            }
            Event::Down(button, mods) | Event::Up(button, mods) => {
                let down = matches!(event, Event::Down(..));
                frame.mods = *mods;
                frame.held[button_index(*button)] = down;
                let click = Click {
                    button: *button,
                    mods: *mods,
                    pointer: frame.pointer,
                    hit: None,
                };
                if down {
                    frame.pressed.push(click);
                } else {
                    frame.released.push(click);
                }
            }
            Event::Key(key, mods) => {
                frame.mods = *mods;
                frame.keys.push((key.clone(), *mods));
                if !mods.ctrl && !mods.alt {
                    if let Some((forward, strafe)) = key_walk(key) {
                        frame.moves.push(Move::Walk {
                            forward,
                            strafe,
                            turn_deg: 0.0,
                            pitch_deg: 0.0,
                        });
                    }
                }
            }
            Event::Camera(new_pose) => {
                pose = *new_pose;
                frame.moves.push(Move::Set(*new_pose));
            }
            Event::Walk {
                forward,
                strafe,
                turn_deg,
                pitch_deg,
            } => frame.moves.push(Move::Walk {
                forward: *forward,
                strafe: *strafe,
                turn_deg: *turn_deg,
                pitch_deg: *pitch_deg,
            }),
            Event::Command(name) => match Command::parse(name) {
                Ok(command) => {
                    if let Command::Mode(change) = command {
                        frame.moves.push(Move::Mode(change));
                    }
                    frame.commands.push(command);
                }
                Err(e) => frame.refused.push(e.to_string()),
            },
        }
    }
}

/// The `input` system: this frame's [`Event`]s into the [`InputFrame`].
pub fn input_system(world: &mut World) {
    let events = world.read_events::<Event>().to_vec();
    let pose = world.resource::<Avatar>().pose;
    let viewport = *world.resource::<Viewport>();
    fold_events(world.resource_mut::<InputFrame>(), &events, pose, viewport);
}
