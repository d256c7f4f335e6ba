//! The [`Registry`]: relocation and association procedures by stable name (thesis §3.2.7).
//! The built-in procedures are registered by [`Registry::with_builtins`]; a plug-in crate adds
//! its own through [`Plugin::register`] on the app builder (and its own systems through
//! [`Plugin::systems`]). Procedures keep their registration
//! order, which is the order menus list them in.

use std::sync::Arc;

use super::{Association, Relocation};
use crate::plugin::PluginSystems;

/// A registry problem: a name taken twice, or a name nobody registered.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum RegistryError {
    /// A procedure with this name is already registered.
    #[error("a procedure named `{0}` is already registered")]
    Duplicate(String),
    /// No relocation procedure has this name.
    #[error("unknown relocation `{name}` (known: {known})")]
    UnknownRelocation {
        /// The name asked for.
        name: String,
        /// The registered relocations, comma separated.
        known: String,
    },
    /// No association procedure has this name.
    #[error("unknown association `{name}` (known: {known})")]
    UnknownAssociation {
        /// The name asked for.
        name: String,
        /// The registered associations, comma separated.
        known: String,
    },
}

/// A crate that adds procedures, and per-frame systems, to the editor.
pub trait Plugin {
    /// The plug-in's name (for messages).
    fn name(&self) -> &'static str;
    /// Registers the plug-in's procedures.
    fn register(&self, registry: &mut Registry) -> Result<(), RegistryError>;
    /// Adds the plug-in's per-frame systems at named points of the frame schedule, and the
    /// resources they need (none by default); the host checks them at start-up
    /// ([`crate::frame::install_plugin`]).
    fn systems(&self, systems: &mut PluginSystems) {
        let _ = systems;
    }
}

/// Relocations and associations by stable name.
#[derive(Clone, Default)]
pub struct Registry {
    relocations: Vec<Arc<dyn Relocation>>,
    associations: Vec<Arc<dyn Association>>,
}

impl std::fmt::Debug for Registry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Registry")
            .field("relocations", &self.relocation_names())
            .field("associations", &self.association_names())
            .finish()
    }
}

impl Registry {
    /// A registry with no procedures.
    #[must_use]
    pub fn empty() -> Self {
        Self::default()
    }

    /// Adds a relocation procedure under its name.
    pub fn add_relocation(&mut self, procedure: impl Relocation) -> Result<(), RegistryError> {
        if self.relocation(procedure.name()).is_some() {
            return Err(RegistryError::Duplicate(procedure.name().to_owned()));
        }
        self.relocations.push(Arc::new(procedure));
        Ok(())
    }

    /// Adds an association procedure under its name.
    pub fn add_association(&mut self, procedure: impl Association) -> Result<(), RegistryError> {
        if self.association(procedure.name()).is_some() {
            return Err(RegistryError::Duplicate(procedure.name().to_owned()));
        }
        self.associations.push(Arc::new(procedure));
        Ok(())
    }

    /// Takes the relocation and the association called `name` out (a plug-in being reloaded);
    /// whether there was one.
    pub fn remove(&mut self, name: &str) -> bool {
        let before = self.relocations.len() + self.associations.len();
        self.relocations.retain(|r| r.name() != name);
        self.associations.retain(|a| a.name() != name);
        before != self.relocations.len() + self.associations.len()
    }

    /// Registers a plug-in's procedures.
    pub fn add_plugin(&mut self, plugin: &dyn Plugin) -> Result<(), RegistryError> {
        plugin.register(self)
    }

    /// The relocation called `name`.
    #[must_use]
    pub fn relocation(&self, name: &str) -> Option<&dyn Relocation> {
        self.relocations
            .iter()
            .find(|r| r.name() == name)
            .map(|r| &**r)
    }

    /// The association called `name`.
    #[must_use]
    pub fn association(&self, name: &str) -> Option<&dyn Association> {
        self.associations
            .iter()
            .find(|a| a.name() == name)
            .map(|a| &**a)
    }

    /// The relocation called `name`, or an error listing the known ones.
    pub fn find_relocation(&self, name: &str) -> Result<&dyn Relocation, RegistryError> {
        self.relocation(name)
            .ok_or_else(|| RegistryError::UnknownRelocation {
                name: name.to_owned(),
                known: self.relocation_names().join(", "),
            })
    }

    /// The association called `name`, or an error listing the known ones.
    pub fn find_association(&self, name: &str) -> Result<&dyn Association, RegistryError> {
        self.association(name)
            .ok_or_else(|| RegistryError::UnknownAssociation {
                name: name.to_owned(),
                known: self.association_names().join(", "),
            })
    }

    /// The relocations' names, in registration order.
    #[must_use]
    pub fn relocation_names(&self) -> Vec<&'static str> {
        self.relocations.iter().map(|r| r.name()).collect()
    }

    /// The associations' names, in registration order.
    #[must_use]
    pub fn association_names(&self) -> Vec<&'static str> {
        self.associations.iter().map(|a| a.name()).collect()
    }
}
