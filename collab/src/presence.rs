//! Presence (Yjs awareness): who else is in the building, where each one's eye is, what each
//! has selected, and whether a headless client is still playing its session. Each user's
//! state is one small JSON object; a peer's is checked before it is shown.

use serde::{Deserialize, Serialize};

/// The longest user name shown, in bytes.
pub const MAX_USER: usize = 64;

/// The most selected names a peer's presence may carry.
const MAX_SELECTION: usize = 4096;

/// One user's presence.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Presence {
    /// The user's name.
    pub user: String,
    /// The user's colour (sRGB).
    pub colour: [u8; 3],
    /// Where the user's eye is (metres, Z up).
    pub eye: [f32; 3],
    /// Which way the user looks (degrees; 0 along +X, 90 along +Y).
    pub yaw: f32,
    /// The names of the objects the user has selected.
    pub selection: Vec<String>,
    /// A headless client still playing its session (its peers wait for it before ending).
    #[serde(default)]
    pub busy: bool,
}

impl Presence {
    /// Whether a peer's presence is well-formed: a short name, a finite eye, a bounded
    /// selection.
    #[must_use]
    pub fn is_valid(&self) -> bool {
        !self.user.is_empty()
            && self.user.len() <= MAX_USER
            && self.eye.iter().all(|v| v.is_finite())
            && self.yaw.is_finite()
            && self.selection.len() <= MAX_SELECTION
    }
}

/// A peer: its client id and its presence.
#[derive(Clone, Debug, PartialEq)]
pub struct Peer {
    /// Its Yjs client id.
    pub client: u64,
    /// Its presence.
    pub presence: Presence,
}

/// A user's colour, from their name (the same on every client): a bright hue.
#[must_use]
pub fn colour_of(user: &str) -> [u8; 3] {
    // FNV-1a of the name picks the hue.
    let hash = user.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    });
    #[allow(clippy::cast_precision_loss)]
    let hue = (hash % 360) as f32;
    let sector = hue / 60.0;
    let x = 1.0 - (sector % 2.0 - 1.0).abs();
    let (r, g, b) = match sector as u32 {
        0 => (1.0, x, 0.0),
        1 => (x, 1.0, 0.0),
        2 => (0.0, 1.0, x),
        3 => (0.0, x, 1.0),
        4 => (x, 0.0, 1.0),
        _ => (1.0, 0.0, x),
    };
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let byte = |v: f32| (55.0 + 200.0 * v) as u8;
    [byte(r), byte(g), byte(b)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colours_are_stable_and_differ_between_users() {
        assert_eq!(colour_of("ada"), colour_of("ada"));
        assert_ne!(colour_of("ada"), colour_of("grace"));
    }

    #[test]
    fn bad_presences_are_not_valid() {
        let good = Presence {
            user: "ada".into(),
            colour: [1, 2, 3],
            eye: [0.0, 1.0, 1.7],
            yaw: 90.0,
            selection: vec!["desk1".into()],
            busy: false,
        };
        assert!(good.is_valid());
        let mut bad = good.clone();
        bad.eye[1] = f32::NAN;
        assert!(!bad.is_valid());
        let mut long = good;
        long.user = "x".repeat(MAX_USER + 1);
        assert!(!long.is_valid());
    }
}
