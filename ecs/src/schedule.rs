//! The schedule: an explicit, ordered list of named systems.
//!
//! A system is a plain function over the world. Its schedule entry names it and declares the
//! components and resources it reads and writes; the world enforces the declaration while the
//! system runs. There is no automatic ordering and no parallelism: the list is the order, which
//! is what makes a frame deterministic and easy to read. Command buffers are applied only at
//! the explicit apply points the list contains. [`Schedule`] prints itself as a table.

use std::fmt;

use crate::access::{ActiveAccess, SystemAccess};
use crate::component::Component;
use crate::error::EcsError;
use crate::events::Events;
use crate::resources::Resource;
use crate::world::World;

/// A system: a plain function over the world.
pub type SystemFn = fn(&mut World);

/// A named system with its declared access.
#[derive(Clone)]
pub struct System {
    name: &'static str,
    run: SystemFn,
    access: SystemAccess,
}

impl System {
    /// A system named `name` running `run`, declaring no access yet.
    #[must_use]
    pub fn new(name: &'static str, run: SystemFn) -> Self {
        Self {
            name,
            run,
            access: SystemAccess::default(),
        }
    }

    /// Declares that the system reads component `T`.
    #[must_use]
    pub fn reads<T: Component>(mut self) -> Self {
        self.access.read::<T>();
        self
    }

    /// Declares that the system writes (and may read) component `T`.
    #[must_use]
    pub fn writes<T: Component>(mut self) -> Self {
        self.access.write::<T>();
        self
    }

    /// Declares that the system reads resource `R`.
    #[must_use]
    pub fn reads_resource<R: Resource>(mut self) -> Self {
        self.access.read_resource::<R>();
        self
    }

    /// Declares that the system writes (and may read) resource `R`.
    #[must_use]
    pub fn writes_resource<R: Resource>(mut self) -> Self {
        self.access.write_resource::<R>();
        self
    }

    /// Declares that the system reads events of type `T`.
    #[must_use]
    pub fn reads_events<T: Resource>(self) -> Self {
        self.reads_resource::<Events<T>>()
    }

    /// Declares that the system sends events of type `T`.
    #[must_use]
    pub fn sends_events<T: Resource>(self) -> Self {
        self.writes_resource::<Events<T>>()
    }

    /// The system's name.
    #[must_use]
    pub fn name(&self) -> &'static str {
        self.name
    }

    /// The system's declared access.
    #[must_use]
    pub fn access(&self) -> &SystemAccess {
        &self.access
    }
}

#[derive(Clone)]
enum Step {
    Run(System),
    ApplyCommands,
}

/// An ordered list of systems and command apply points.
#[derive(Clone, Default)]
pub struct Schedule {
    steps: Vec<Step>,
    resolved: Option<(u64, Vec<ActiveAccess>)>,
    command_errors: Vec<EcsError>,
}

impl Schedule {
    /// An empty schedule.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends a system. Panics when the name is already taken.
    #[must_use]
    pub fn with(mut self, system: System) -> Self {
        self.add(system);
        self
    }

    /// Appends a system. Panics when the name is already taken.
    pub fn add(&mut self, system: System) {
        if self.systems().any(|s| s.name == system.name) {
            panic!("the schedule already has a system named `{}`", system.name);
        }
        self.steps.push(Step::Run(system));
        self.resolved = None;
    }

    /// Appends an apply point for the world's command buffer.
    #[must_use]
    pub fn with_apply_commands(mut self) -> Self {
        self.steps.push(Step::ApplyCommands);
        self
    }

    /// The systems in order.
    pub fn systems(&self) -> impl Iterator<Item = &System> {
        self.steps.iter().filter_map(|step| match step {
            Step::Run(system) => Some(system),
            Step::ApplyCommands => None,
        })
    }

    /// Errors of commands applied during the last run, in order.
    #[must_use]
    pub fn command_errors(&self) -> &[EcsError] {
        &self.command_errors
    }

    /// Runs one frame: swaps event buffers, then every step in order.
    pub fn run(&mut self, world: &mut World) {
        self.command_errors.clear();
        world.swap_events();
        if self
            .resolved
            .as_ref()
            .is_none_or(|(id, _)| *id != world.id())
        {
            let resolved = self
                .systems()
                .map(|s| s.access.resolve(s.name, world.components_mut()))
                .collect();
            self.resolved = Some((world.id(), resolved));
        }
        let (_, resolved) = self.resolved.as_ref().expect("resolved above");
        let mut next = resolved.iter();
        for step in &self.steps {
            match step {
                Step::Run(system) => {
                    let access = next.next().expect("one resolved access per system").clone();
                    let outer = world.set_active(Some(access));
                    (system.run)(world);
                    world.set_active(outer);
                }
                Step::ApplyCommands => {
                    let errors = world.apply_commands();
                    self.command_errors.extend(errors);
                }
            }
        }
    }
}

impl fmt::Display for Schedule {
    /// The schedule as a table: order, system, what it reads, what it writes.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let join = |names: Vec<(String, bool)>| {
            let text: Vec<String> = names
                .into_iter()
                .map(
                    |(n, is_resource)| {
                        if is_resource {
                            format!("res {n}")
                        } else {
                            n
                        }
                    },
                )
                .collect();
            if text.is_empty() {
                "-".to_string()
            } else {
                text.join(", ")
            }
        };
        let mut rows = vec![[
            "#".to_string(),
            "system".into(),
            "reads".into(),
            "writes".into(),
        ]];
        let mut order = 0;
        for step in &self.steps {
            order += 1;
            rows.push(match step {
                Step::Run(s) => [
                    order.to_string(),
                    s.name.to_string(),
                    join(s.access.read_names().collect()),
                    join(s.access.write_names().collect()),
                ],
                Step::ApplyCommands => [
                    order.to_string(),
                    "(apply commands)".into(),
                    "-".into(),
                    "-".into(),
                ],
            });
        }
        let mut widths = [0usize; 4];
        for row in &rows {
            for (w, cell) in widths.iter_mut().zip(row) {
                *w = (*w).max(cell.chars().count());
            }
        }
        for (i, row) in rows.iter().enumerate() {
            writeln!(
                f,
                "| {:>w0$} | {:w1$} | {:w2$} | {:w3$} |",
                row[0],
                row[1],
                row[2],
                row[3],
                w0 = widths[0],
                w1 = widths[1],
                w2 = widths[2],
                w3 = widths[3]
            )?;
            if i == 0 {
                writeln!(
                    f,
                    "|{}|{}|{}|{}|",
                    "-".repeat(widths[0] + 2),
                    "-".repeat(widths[1] + 2),
                    "-".repeat(widths[2] + 2),
                    "-".repeat(widths[3] + 2)
                )?;
            }
        }
        Ok(())
    }
}
