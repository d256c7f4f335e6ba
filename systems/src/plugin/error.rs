//! [`PluginError`]: why a plug-in's systems could not be installed.

use super::Point;

/// A plug-in's system or resource refused at start-up; the message names the plug-in, the
/// system (or resource) and the problem.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum PluginError {
    /// The insertion point names no system of the schedule.
    #[error("plug-in `{plugin}`: system `{system}`: unknown insertion point {point}: the schedule has no system `{}` (systems: {known})", point.anchor())]
    UnknownPoint {
        /// The plug-in.
        plugin: &'static str,
        /// Its system.
        system: &'static str,
        /// The point asked for.
        point: Point,
        /// The schedule's systems so far, in order, comma separated.
        known: String,
    },
    /// A system of that name is already in the schedule.
    #[error(
        "plug-in `{plugin}`: system `{system}`: the schedule already has a system of that name"
    )]
    DuplicateSystem {
        /// The plug-in.
        plugin: &'static str,
        /// Its system.
        system: &'static str,
    },
    /// The system writes a resource or component only the core systems may write.
    #[error("plug-in `{plugin}`: system `{system}`: writes `{resource}`, which only the core systems write (a plug-in may read it; placements go through the drag's pending placements)")]
    ReservedResource {
        /// The plug-in.
        plugin: &'static str,
        /// Its system.
        system: &'static str,
        /// The resource's short type name.
        resource: String,
    },
    /// The system declares a resource the world does not hold at start-up.
    #[error("plug-in `{plugin}`: system `{system}`: declares resource `{resource}`, which the world does not hold (insert it with `PluginSystems::insert_resource`)")]
    MissingResource {
        /// The plug-in.
        plugin: &'static str,
        /// Its system.
        system: &'static str,
        /// The resource's short type name.
        resource: String,
    },
    /// The plug-in inserts a resource the world already holds.
    #[error("plug-in `{plugin}`: inserts resource `{resource}`, which the world already holds")]
    ResourceTaken {
        /// The plug-in.
        plugin: &'static str,
        /// The resource's short type name.
        resource: String,
    },
}
