//! [`PluginSystems`]: what a plug-in adds to the frame — systems at named points and the
//! resources they need — collected before the app is built.

use walkedit_ecs::access::short_name;
use walkedit_ecs::{Resource, System, World};

use super::Point;

/// Inserts one resource unless the world holds one of its type (then: its short name).
pub(crate) type InsertResource = Box<dyn FnOnce(&mut World) -> Result<(), String>>;

/// One plug-in's systems and resources, in the order it added them.
pub struct PluginSystems {
    plugin: &'static str,
    systems: Vec<(Point, System)>,
    resources: Vec<InsertResource>,
}

impl std::fmt::Debug for PluginSystems {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PluginSystems")
            .field("plugin", &self.plugin)
            .field(
                "systems",
                &self
                    .systems
                    .iter()
                    .map(|(p, s)| (p, s.name()))
                    .collect::<Vec<_>>(),
            )
            .field("resources", &self.resources.len())
            .finish()
    }
}

impl PluginSystems {
    /// Nothing yet, for the plug-in named `plugin`.
    #[must_use]
    pub fn new(plugin: &'static str) -> Self {
        Self {
            plugin,
            systems: Vec::new(),
            resources: Vec::new(),
        }
    }

    /// The plug-in's name.
    #[must_use]
    pub fn plugin(&self) -> &'static str {
        self.plugin
    }

    /// Adds `system` at `point`; it is marked as added by the plug-in.
    pub fn add(&mut self, point: Point, system: System) -> &mut Self {
        self.systems.push((point, system.added_by(self.plugin)));
        self
    }

    /// Adds `system` right after the system `anchor` (`"associate"`, `"sync_spatial"`, …).
    pub fn after(&mut self, anchor: &'static str, system: System) -> &mut Self {
        self.add(Point::after(anchor), system)
    }

    /// Adds `system` right before the system `anchor`.
    pub fn before(&mut self, anchor: &'static str, system: System) -> &mut Self {
        self.add(Point::before(anchor), system)
    }

    /// Inserts `value` into the world at start-up, before the systems are checked.
    pub fn insert_resource<R: Resource>(&mut self, value: R) -> &mut Self {
        self.resources.push(Box::new(move |world: &mut World| {
            if world.contains_resource::<R>() {
                return Err(short_name(std::any::type_name::<R>()));
            }
            world.insert_resource(value);
            Ok(())
        }));
        self
    }

    /// The systems added, with their points, in order.
    pub fn systems(&self) -> impl Iterator<Item = (Point, &System)> {
        self.systems.iter().map(|(p, s)| (*p, s))
    }

    /// Takes the parts apart for installing.
    pub(crate) fn into_parts(self) -> (&'static str, Vec<(Point, System)>, Vec<InsertResource>) {
        (self.plugin, self.systems, self.resources)
    }
}
