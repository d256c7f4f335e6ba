//! The errors of world operations.

use std::fmt;

use crate::entity::Entity;

/// What went wrong in a world operation.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum EcsError {
    /// The entity was despawned (or never existed in this world).
    NoSuchEntity(Entity),
    /// The entity lacks a component the operation needs.
    MissingComponent {
        /// The entity.
        entity: Entity,
        /// The type name of the missing component.
        component: &'static str,
    },
}

impl fmt::Display for EcsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NoSuchEntity(e) => write!(f, "entity {e} does not exist (despawned or stale)"),
            Self::MissingComponent { entity, component } => {
                write!(f, "entity {entity} has no `{component}` component")
            }
        }
    }
}

impl std::error::Error for EcsError {}

/// What went wrong while changing a schedule's list of systems.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ScheduleError {
    /// The schedule already has a system with this name.
    DuplicateSystem(&'static str),
    /// No system of the schedule has this name (an insertion point that does not exist).
    UnknownSystem {
        /// The name asked for.
        name: String,
        /// The schedule's systems, in order, comma separated.
        known: String,
    },
}

impl fmt::Display for ScheduleError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::DuplicateSystem(name) => {
                write!(f, "the schedule already has a system named `{name}`")
            }
            Self::UnknownSystem { name, known } => {
                write!(
                    f,
                    "the schedule has no system named `{name}` (systems: {known})"
                )
            }
        }
    }
}

impl std::error::Error for ScheduleError {}
