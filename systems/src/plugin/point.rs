//! [`Point`]: where in the frame schedule a plug-in's system goes.

use std::fmt;

/// A named point of the frame schedule: right after or right before a system.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Point {
    /// Right after the system with this name.
    After(&'static str),
    /// Right before the system with this name.
    Before(&'static str),
}

impl Point {
    /// Right after the system `name` (`Point::after("associate")`).
    #[must_use]
    pub fn after(name: &'static str) -> Self {
        Self::After(name)
    }

    /// Right before the system `name`.
    #[must_use]
    pub fn before(name: &'static str) -> Self {
        Self::Before(name)
    }

    /// The system the point is next to.
    #[must_use]
    pub fn anchor(self) -> &'static str {
        match self {
            Self::After(name) | Self::Before(name) => name,
        }
    }
}

impl fmt::Display for Point {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::After(name) => write!(f, "after(\"{name}\")"),
            Self::Before(name) => write!(f, "before(\"{name}\")"),
        }
    }
}
