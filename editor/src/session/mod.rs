//! Recorded sessions, replay state and per-frame hashes: the three file formats of DESIGN §13
//! that outside tools rely on (documented in full in `docs/session-format.md`).
//!
//! A [`Session`] is what `walkedit replay SCENE SESSION` feeds the app frame by frame and what
//! `walkedit --record FILE` writes: a viewport, a starting camera and a list of frames, each a
//! list of [`Event`]s (the same type a window produces, so replay and the window are one code
//! path) with a `repeat` count for idle stretches. [`state::StateDoc`] is the world after a
//! frame (`replay --state`), and [`hashes`] the one-line-per-frame digest (`replay --hashes`).
//!
//! Reading is strict and happens before any frame runs: every problem — JSON syntax, a wrong
//! type, a missing or unknown field, an unknown event kind, button, modifier, mode, key or
//! command, a version other than 1, a zero or absurd viewport, a number beyond `f32`, a
//! `repeat` of 0 — is a [`SessionError`] naming `file:line:column` of the offending value. The
//! positions come from a JSON tree that records where each value starts (`session/json.rs`); the
//! decoding is a hand walk over that tree rather than serde derives, so each check can point at
//! its own value. Writing is canonical: fixed key order, one frame per line, every float in its
//! shortest round-trip form, so `Session::parse(&s.to_json(), ..) == s` and equal sessions give
//! byte-identical files.

mod error;
pub mod hashes;
mod json;
mod keys;
mod number;
mod read;
pub mod state;
mod write;

use std::path::Path;

pub use error::SessionError;
pub use keys::{check_key, KEYS};

use crate::input::{CameraPose, Event};

/// The session format version this build reads and writes.
pub const VERSION: u32 = 1;

/// The largest viewport edge a session may ask for, in pixels.
pub const MAX_VIEWPORT: u32 = 16_384;

/// The largest `repeat` of one frame (about 4.6 hours at 60 frames per second).
pub const MAX_REPEAT: u32 = 1_000_000;

/// A recorded session: the window size, the starting camera and the frames to run.
#[derive(Clone, Debug, PartialEq)]
pub struct Session {
    /// The format version ([`VERSION`]).
    pub version: u32,
    /// Width and height of the view in pixels.
    pub viewport: (u32, u32),
    /// The camera before the first frame.
    pub camera: CameraPose,
    /// The frames, in order.
    pub frames: Vec<Frame>,
}

/// One recorded frame: its events, then `repeat − 1` further frames without events.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// The events of the frame, in order.
    pub events: Vec<Event>,
    /// How many frames this entry stands for (at least 1).
    pub repeat: u32,
}

impl Session {
    /// An empty session (no frames) of this viewport and starting camera.
    #[must_use]
    pub fn new(viewport: (u32, u32), camera: CameraPose) -> Self {
        Self {
            version: VERSION,
            viewport,
            camera,
            frames: Vec::new(),
        }
    }

    /// Reads a session from `text`; `path` names the file in errors.
    pub fn parse(text: &str, path: &str) -> Result<Self, SessionError> {
        read::session(text).map_err(|spot| spot.in_file(path))
    }

    /// Reads the session file at `path`.
    pub fn load(path: &Path) -> Result<Self, SessionError> {
        let shown = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| SessionError::in_file(&shown, 1, 1, format!("cannot read: {e}")))?;
        Self::parse(&text, &shown)
    }

    /// The canonical JSON text of the session (what recording writes).
    #[must_use]
    pub fn to_json(&self) -> String {
        write::session(self)
    }

    /// Writes the canonical text to `path` atomically ([`crate::atomic_write`]).
    pub fn save(&self, path: &Path) -> std::io::Result<()> {
        crate::atomic_write::write_atomically(path, self.to_json().as_bytes())
    }

    /// Appends a frame as a recorder sees it: a frame without events extends the previous
    /// entry's `repeat` (up to [`MAX_REPEAT`]) instead of adding an entry.
    pub fn push_frame(&mut self, events: Vec<Event>) {
        if events.is_empty() {
            if let Some(last) = self.frames.last_mut() {
                if last.repeat < MAX_REPEAT {
                    last.repeat += 1;
                    return;
                }
            }
        }
        self.frames.push(Frame { events, repeat: 1 });
    }

    /// The events of every frame to run, `repeat` expanded: an entry's events once, then
    /// `repeat − 1` empty frames (an entry with `repeat` 0 gives no frame).
    pub fn frames_expanded(&self) -> impl Iterator<Item = &[Event]> + '_ {
        self.frames.iter().flat_map(|frame| {
            std::iter::once(frame.events.as_slice())
                .chain(std::iter::repeat(&[][..]))
                .take(frame.repeat as usize)
        })
    }

    /// How many frames the session runs (the length of [`Self::frames_expanded`]).
    #[must_use]
    pub fn frame_count(&self) -> u64 {
        self.frames.iter().map(|f| u64::from(f.repeat)).sum()
    }
}
