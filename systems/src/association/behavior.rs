//! [`Behavior`]: an object's relocation and ordered association chain (thesis §3.2.1);
//! [`ClassBehaviors`], the class defaults from `behave` lines; and [`BehaviorOf`], how the
//! models ask for an object's behaviour.
//!
//! In the app a [`Behavior`] is also a component: an instance that overrides its class's
//! behaviour (changed at run time by the behaviour panel or a session command,
//! [`BehaviorEdit`]) carries one on its entity, and every other object behaves as its class
//! (`crate::frame::ObjectBehaviors`).

use walkedit_ecs::Entity;
use walkedit_engine::database::WorldDb;

use crate::objects::Objects;

use super::{Registry, RegistryError};

/// The relocation an object without a `behave` line gets.
pub const DEFAULT_RELOCATION: &str = "on-horizontal";
/// The associations an object without a `behave` line gets.
pub const DEFAULT_ASSOCIATIONS: &[&str] = &["pseudo-gravity"];

/// One object's behaviour: one relocation, an ordered list of associations.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Behavior {
    /// The relocation procedure's name.
    pub relocation: String,
    /// The association procedures' names, in chain order.
    pub associations: Vec<String>,
}

impl Default for Behavior {
    fn default() -> Self {
        Self {
            relocation: DEFAULT_RELOCATION.to_owned(),
            associations: DEFAULT_ASSOCIATIONS
                .iter()
                .map(|s| (*s).to_owned())
                .collect(),
        }
    }
}

impl Behavior {
    /// Checks that every name is registered.
    pub fn check(&self, registry: &Registry) -> Result<(), RegistryError> {
        registry.find_relocation(&self.relocation)?;
        for name in &self.associations {
            registry.find_association(name)?;
        }
        Ok(())
    }
}

/// A change to one object's behaviour.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum BehaviorEdit {
    /// Use this relocation.
    SetRelocation(String),
    /// Append this association to the chain (nothing if it is there already).
    Add(String),
    /// Take this association out of the chain.
    Remove(String),
    /// Move this association to position `to` of the chain (clamped to its end).
    Move {
        /// The association.
        name: String,
        /// Its new index.
        to: usize,
    },
}

impl BehaviorEdit {
    /// Parses the argument of the session commands `behavior.relocation=<name>`,
    /// `behavior.add=<name>`, `behavior.remove=<name>` and `behavior.move=<name>,<index>`.
    pub fn parse(command: &str) -> Option<Result<Self, String>> {
        let (verb, arg) = command.strip_prefix("behavior.")?.split_once('=')?;
        Some(match verb {
            "relocation" => Ok(Self::SetRelocation(arg.to_owned())),
            "add" => Ok(Self::Add(arg.to_owned())),
            "remove" => Ok(Self::Remove(arg.to_owned())),
            "move" => match arg.split_once(',') {
                Some((name, to)) => to
                    .trim()
                    .parse()
                    .map(|to| Self::Move {
                        name: name.to_owned(),
                        to,
                    })
                    .map_err(|_| format!("{command:?}: the index {to:?} is not a whole number")),
                None => Err(format!("{command:?} is not behavior.move=<name>,<index>")),
            },
            _ => Err(format!(
                "{command:?}: behaviour commands are relocation, add, remove and move"
            )),
        })
    }

    /// Applies the change to `behavior`, checking names against `registry`.
    pub fn apply(&self, behavior: &mut Behavior, registry: &Registry) -> Result<(), RegistryError> {
        match self {
            Self::SetRelocation(name) => {
                registry.find_relocation(name)?;
                behavior.relocation.clone_from(name);
            }
            Self::Add(name) => {
                registry.find_association(name)?;
                if !behavior.associations.contains(name) {
                    behavior.associations.push(name.clone());
                }
            }
            Self::Remove(name) => behavior.associations.retain(|a| a != name),
            Self::Move { name, to } => {
                if let Some(at) = behavior.associations.iter().position(|a| a == name) {
                    let item = behavior.associations.remove(at);
                    let to = (*to).min(behavior.associations.len());
                    behavior.associations.insert(to, item);
                }
            }
        }
        Ok(())
    }
}

/// The behaviour of each object class (resource), indexed like `WorldDb::classes`: its
/// `behave` line, or [`Behavior::default`].
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ClassBehaviors(pub Vec<Behavior>);

/// Where the models get an object's behaviour.
pub trait BehaviorOf {
    /// The behaviour of object `object`.
    fn behavior_of(&self, objects: &Objects<'_>, object: Entity) -> Behavior;
}

impl ClassBehaviors {
    /// Each class gets its `behave` line, or [`Behavior::default`]; a `behave` line naming an
    /// unregistered procedure is an error naming its file, line and column.
    pub fn from_db(db: &WorldDb, registry: &Registry) -> Result<Self, String> {
        let mut per_class = Vec::with_capacity(db.classes.len());
        for class in &db.classes {
            let behavior = match &class.behavior {
                Some(def) => {
                    let b = Behavior {
                        relocation: def.relocation.clone(),
                        associations: def.associations.clone(),
                    };
                    b.check(registry)
                        .map_err(|e| format!("{}: {e}", db.scene.located(def.at)))?;
                    b
                }
                None => Behavior::default(),
            };
            per_class.push(behavior);
        }
        Ok(Self(per_class))
    }

    /// The behaviour of `class` (the default for an index out of range).
    #[must_use]
    pub fn of_class(&self, class: usize) -> Behavior {
        self.0.get(class).cloned().unwrap_or_default()
    }
}

impl BehaviorOf for ClassBehaviors {
    fn behavior_of(&self, objects: &Objects<'_>, object: Entity) -> Behavior {
        objects
            .class_index(object)
            .map(|class| self.of_class(class))
            .unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edits_parse_and_reorder_the_chain() {
        let registry = Registry::with_builtins();
        let mut b = Behavior::default();
        for command in [
            "behavior.add=anti-gravity",
            "behavior.add=anti-gravity",
            "behavior.move=anti-gravity,0",
            "behavior.relocation=on-horizontal",
        ] {
            BehaviorEdit::parse(command)
                .unwrap()
                .unwrap()
                .apply(&mut b, &registry)
                .unwrap();
        }
        assert_eq!(b.relocation, "on-horizontal");
        assert_eq!(b.associations, ["anti-gravity", "pseudo-gravity"]);
        BehaviorEdit::Remove("anti-gravity".into())
            .apply(&mut b, &registry)
            .unwrap();
        assert_eq!(b.associations, ["pseudo-gravity"]);
        assert!(BehaviorEdit::SetRelocation("teleport".into())
            .apply(&mut b, &registry)
            .is_err());
        let err = BehaviorEdit::Add("levitate".into())
            .apply(&mut b, &registry)
            .unwrap_err();
        assert!(err.to_string().contains("unknown association `levitate`"));
        assert!(BehaviorEdit::parse("behavior.move=on-wall,x")
            .unwrap()
            .is_err());
        assert!(BehaviorEdit::parse("option.grouping=off").is_none());
    }
}
