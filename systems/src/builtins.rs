//! The registry of the built-in procedures: the relocations of [`crate::relocations`] and the
//! associations of [`crate::associations`]. It lives above both and above the framework
//! ([`crate::association`]), so the framework never imports the procedures built on it.

use crate::association::Registry;

impl Registry {
    /// A registry with every built-in procedure (DESIGN §5).
    #[must_use]
    pub fn with_builtins() -> Self {
        let mut registry = Self::empty();
        crate::relocations::register(&mut registry).expect("built-in relocation names are unique");
        crate::associations::register(&mut registry)
            .expect("built-in association names are unique");
        registry
    }
}
