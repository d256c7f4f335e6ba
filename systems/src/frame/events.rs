//! The input events of a frame (DESIGN §13): what a window turns the user's mouse and keys
//! into, what a recorded session stores, and what the `input` system reads. One type for both
//! sources is what makes the window and the headless replay one code path.

use glam::Vec3;

/// A mouse button.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Button {
    /// The left button (select, drag).
    Left,
    /// The middle button (rotate in the horizontal relocation).
    Middle,
    /// The right button.
    Right,
}

impl Button {
    /// The session name: `left`, `middle` or `right`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Left => "left",
            Self::Middle => "middle",
            Self::Right => "right",
        }
    }

    /// The button a session name stands for.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "left" => Some(Self::Left),
            "middle" => Some(Self::Middle),
            "right" => Some(Self::Right),
            _ => None,
        }
    }
}

/// The modifier keys held with a button or key event.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Mods {
    /// Shift: show the box under the cursor; shift-click selects.
    pub shift: bool,
    /// Alt: alt-click toggles an object in or out of the selection.
    pub alt: bool,
    /// Ctrl: ctrl-click warps the selection; Ctrl+key shortcuts.
    pub ctrl: bool,
}

impl Mods {
    /// No modifier.
    pub const NONE: Self = Self {
        shift: false,
        alt: false,
        ctrl: false,
    };

    /// The session names of the held modifiers, in the order `shift`, `alt`, `ctrl`.
    #[must_use]
    pub fn names(self) -> Vec<&'static str> {
        [
            (self.shift, "shift"),
            (self.alt, "alt"),
            (self.ctrl, "ctrl"),
        ]
        .into_iter()
        .filter_map(|(held, name)| held.then_some(name))
        .collect()
    }

    /// Adds the modifier a session name stands for; false for an unknown name.
    pub fn add_name(&mut self, name: &str) -> bool {
        match name {
            "shift" => self.shift = true,
            "alt" => self.alt = true,
            "ctrl" => self.ctrl = true,
            _ => return false,
        }
        true
    }
}

/// How the avatar moves: at eye height over the floors, or freely.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum CameraMode {
    /// At eye height above the floor; does not pass through walls.
    #[default]
    Walk,
    /// Free flight, through everything.
    Fly,
}

impl CameraMode {
    /// The session name: `walk` or `fly`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Walk => "walk",
            Self::Fly => "fly",
        }
    }

    /// The mode a session name stands for.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "walk" => Some(Self::Walk),
            "fly" => Some(Self::Fly),
            _ => None,
        }
    }
}

/// A camera pose and mode, as a session's header and its `camera` events give it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraPose {
    /// The eye in world coordinates (metres, Z up).
    pub eye: Vec3,
    /// Heading in degrees: 0 looks along +X, 90 along +Y.
    pub yaw_deg: f32,
    /// Elevation in degrees, positive upward.
    pub pitch_deg: f32,
    /// Vertical field of view in degrees.
    pub fov_y_deg: f32,
    /// Walk or fly.
    pub mode: CameraMode,
}

/// One input event of a frame (DESIGN §13, "Events").
#[derive(Clone, Debug, PartialEq)]
pub enum Event {
    /// The pointer moved to this pixel (origin top left).
    Pointer([f32; 2]),
    /// The pointer moved to where this world point projects through the current camera.
    PointerWorld(Vec3),
    /// A mouse button went down with these modifiers.
    Down(Button, Mods),
    /// A mouse button went up with these modifiers.
    Up(Button, Mods),
    /// A key was pressed with these modifiers (key names as in `docs/session-format.md`).
    Key(String, Mods),
    /// The camera is set to this pose and mode.
    Camera(CameraPose),
    /// Walking intent held for this frame.
    Walk {
        /// Forward speed in metres per second (negative walks back).
        forward: f32,
        /// Sideways speed in metres per second (positive to the right).
        strafe: f32,
        /// Turn this frame, degrees (positive to the left, counter-clockwise seen from above).
        turn_deg: f32,
        /// Look up this frame, degrees.
        pitch_deg: f32,
    },
    /// A UI command by its stable name ([`crate::commands`]).
    Command(String),
}
