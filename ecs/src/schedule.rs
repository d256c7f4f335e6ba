//! The schedule: an explicit, ordered list of named systems.
//!
//! A system is a plain function over the world. Its schedule entry names it and declares the
//! components and resources it reads and writes; the world enforces the declaration while the
//! system runs. There is no automatic ordering and no parallelism: the list is the order, which
//! is what makes a frame deterministic and easy to read. Command buffers are applied only at
//! the explicit apply points the list contains. [`Schedule`] prints itself as a table.
//!
//! A host may insert systems of its own at named points of a built schedule
//! ([`Schedule::insert_after`], [`Schedule::insert_before`]): an unknown point or a name already
//! taken is a [`ScheduleError`], never a panic. A system can carry its origin
//! ([`System::added_by`], e.g. the plug-in that added it), which the table shows.

use std::fmt;
use std::sync::Arc;

use crate::access::{ActiveAccess, SystemAccess};
use crate::component::Component;
use crate::error::{EcsError, ScheduleError};
use crate::events::Events;
use crate::resources::Resource;
use crate::world::World;

/// A system: a function over the world — a plain `fn`, or a closure holding what it needs (a
/// run-time plug-in's script function).
pub type SystemFn = Arc<dyn Fn(&mut World) + Send + Sync>;

/// A named system with its declared access.
#[derive(Clone)]
pub struct System {
    name: &'static str,
    run: SystemFn,
    access: SystemAccess,
    origin: Option<&'static str>,
}

impl System {
    /// A system named `name` running `run`, declaring no access yet.
    #[must_use]
    pub fn new(name: &'static str, run: impl Fn(&mut World) + Send + Sync + 'static) -> Self {
        Self {
            name,
            run: Arc::new(run),
            access: SystemAccess::default(),
            origin: None,
        }
    }

    /// Marks the system as added by `origin` (a plug-in's name), shown in the table.
    #[must_use]
    pub fn added_by(mut self, origin: &'static str) -> Self {
        self.origin = Some(origin);
        self
    }

    /// Who added the system (`None` for the host's own systems).
    #[must_use]
    pub fn origin(&self) -> Option<&'static str> {
        self.origin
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
        if let Err(e) = self.try_add(system) {
            panic!("{e}");
        }
    }

    /// Appends a system, or refuses a name already taken.
    pub fn try_add(&mut self, system: System) -> Result<(), ScheduleError> {
        let at = self.steps.len();
        self.insert_at(at, system)
    }

    /// Inserts a system right after the system named `anchor` (before any apply point that
    /// follows it), or refuses an unknown anchor or a name already taken.
    pub fn insert_after(&mut self, anchor: &str, system: System) -> Result<(), ScheduleError> {
        let at = self.step_of(anchor)? + 1;
        self.insert_at(at, system)
    }

    /// Inserts a system right before the system named `anchor`, or refuses an unknown anchor
    /// or a name already taken.
    pub fn insert_before(&mut self, anchor: &str, system: System) -> Result<(), ScheduleError> {
        let at = self.step_of(anchor)?;
        self.insert_at(at, system)
    }

    /// Takes the system named `name` out of the schedule (a plug-in being reloaded); `None`
    /// when there is none.
    pub fn remove(&mut self, name: &str) -> Option<System> {
        let at = self.step_of(name).ok()?;
        self.resolved = None;
        match self.steps.remove(at) {
            Step::Run(system) => Some(system),
            Step::ApplyCommands => None,
        }
    }

    /// Whether the schedule has a system named `name`.
    #[must_use]
    pub fn contains(&self, name: &str) -> bool {
        self.systems().any(|s| s.name == name)
    }

    /// The index into `steps` of the system named `name`.
    fn step_of(&self, name: &str) -> Result<usize, ScheduleError> {
        self.steps
            .iter()
            .position(|step| matches!(step, Step::Run(s) if s.name == name))
            .ok_or_else(|| ScheduleError::UnknownSystem {
                name: name.to_owned(),
                known: self
                    .systems()
                    .map(|s| s.name)
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }

    /// Inserts `system` at step `at` unless its name is taken.
    fn insert_at(&mut self, at: usize, system: System) -> Result<(), ScheduleError> {
        if self.contains(system.name) {
            return Err(ScheduleError::DuplicateSystem(system.name));
        }
        self.steps.insert(at, Step::Run(system));
        self.resolved = None;
        Ok(())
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
    /// The schedule as a table: order, system, what it reads, what it writes, and — when some
    /// system has an origin ([`System::added_by`]) — a fifth column, `added by`.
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
        let with_origin = self.systems().any(|s| s.origin.is_some());
        let mut rows = vec![vec![
            "#".to_string(),
            "system".into(),
            "reads".into(),
            "writes".into(),
            "added by".into(),
        ]];
        for (index, step) in self.steps.iter().enumerate() {
            rows.push(match step {
                Step::Run(s) => vec![
                    (index + 1).to_string(),
                    s.name.to_string(),
                    join(s.access.read_names().collect()),
                    join(s.access.write_names().collect()),
                    s.origin.unwrap_or("-").to_string(),
                ],
                Step::ApplyCommands => vec![
                    (index + 1).to_string(),
                    "(apply commands)".into(),
                    "-".into(),
                    "-".into(),
                    "-".into(),
                ],
            });
        }
        let columns = if with_origin { 5 } else { 4 };
        let mut widths = [0usize; 5];
        for row in &rows {
            for (w, cell) in widths.iter_mut().zip(row) {
                *w = (*w).max(cell.chars().count());
            }
        }
        for (i, row) in rows.iter().enumerate() {
            write!(f, "|")?;
            for (c, cell) in row.iter().enumerate().take(columns) {
                if c == 0 {
                    write!(f, " {cell:>w$} |", w = widths[c])?;
                } else {
                    write!(f, " {cell:w$} |", w = widths[c])?;
                }
            }
            writeln!(f)?;
            if i == 0 {
                write!(f, "|")?;
                for w in widths.iter().take(columns) {
                    write!(f, "{}|", "-".repeat(w + 2))?;
                }
                writeln!(f)?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn nothing(_: &mut World) {}

    fn names(schedule: &Schedule) -> Vec<&'static str> {
        schedule.systems().map(System::name).collect()
    }

    fn abc() -> Schedule {
        Schedule::new()
            .with(System::new("a", nothing))
            .with(System::new("b", nothing))
            .with_apply_commands()
            .with(System::new("c", nothing))
    }

    #[test]
    fn systems_are_inserted_after_and_before_named_points() {
        let mut schedule = abc();
        schedule
            .insert_after("b", System::new("after_b", nothing))
            .unwrap();
        schedule
            .insert_before("a", System::new("first", nothing))
            .unwrap();
        schedule
            .insert_after("c", System::new("last", nothing))
            .unwrap();
        schedule.try_add(System::new("appended", nothing)).unwrap();
        assert_eq!(
            names(&schedule),
            ["first", "a", "b", "after_b", "c", "last", "appended"]
        );
        // `after_b` runs before the apply point that followed `b`.
        let table = schedule.to_string();
        let rows: Vec<&str> = table.lines().skip(2).collect();
        assert!(rows[3].contains("after_b"), "{table}");
        assert!(rows[4].contains("(apply commands)"), "{table}");
    }

    #[test]
    fn unknown_points_and_taken_names_are_errors() {
        let mut schedule = abc();
        assert_eq!(
            schedule.insert_after("nowhere", System::new("x", nothing)),
            Err(ScheduleError::UnknownSystem {
                name: "nowhere".into(),
                known: "a, b, c".into()
            })
        );
        assert_eq!(
            schedule.insert_before("a", System::new("b", nothing)),
            Err(ScheduleError::DuplicateSystem("b"))
        );
        assert_eq!(
            schedule.try_add(System::new("c", nothing)),
            Err(ScheduleError::DuplicateSystem("c"))
        );
        assert_eq!(names(&schedule), ["a", "b", "c"], "nothing was inserted");
        let message = ScheduleError::UnknownSystem {
            name: "n".into(),
            known: "a".into(),
        }
        .to_string();
        assert_eq!(message, "the schedule has no system named `n` (systems: a)");
    }

    #[test]
    fn an_inserted_system_runs_in_its_place() {
        #[derive(Default)]
        struct Trace(Vec<&'static str>);
        fn one(world: &mut World) {
            world.resource_mut::<Trace>().0.push("one");
        }
        fn two(world: &mut World) {
            world.resource_mut::<Trace>().0.push("two");
        }
        fn between(world: &mut World) {
            world.resource_mut::<Trace>().0.push("between");
        }
        let mut world = World::new();
        world.insert_resource(Trace::default());
        let mut schedule = Schedule::new()
            .with(System::new("one", one).writes_resource::<Trace>())
            .with(System::new("two", two).writes_resource::<Trace>());
        schedule.run(&mut world);
        schedule
            .insert_after(
                "one",
                System::new("between", between).writes_resource::<Trace>(),
            )
            .unwrap();
        world.resource_mut::<Trace>().0.clear();
        schedule.run(&mut world);
        assert_eq!(world.resource::<Trace>().0, ["one", "between", "two"]);
    }

    #[test]
    fn the_table_shows_who_added_a_system_only_when_someone_did() {
        let plain = abc().to_string();
        assert!(!plain.contains("added by"), "{plain}");
        let mut schedule = abc();
        schedule
            .insert_after("a", System::new("extra", nothing).added_by("my-plugin"))
            .unwrap();
        let table = schedule.to_string();
        let lines: Vec<&str> = table.lines().collect();
        assert!(lines[0].contains("added by"), "{table}");
        assert!(
            lines[3].contains(" extra ") && lines[3].contains(" my-plugin "),
            "{table}"
        );
        assert_eq!(
            lines[2].rsplit('|').nth(1).map(str::trim),
            Some("-"),
            "{table}"
        );
        let widths: Vec<usize> = lines.iter().map(|l| l.chars().count()).collect();
        assert!(widths.windows(2).all(|w| w[0] == w[1]), "{table}");
    }

    #[test]
    fn declared_resources_are_listed_with_their_types() {
        struct R;
        let system = System::new("s", nothing)
            .reads_resource::<u32>()
            .writes_resource::<R>();
        let declared: Vec<_> = system.access().resources().collect();
        assert_eq!(declared.len(), 2);
        assert_eq!(declared[0].type_id, std::any::TypeId::of::<u32>());
        assert!(!declared[0].write);
        assert!(declared[1].write && declared[1].name.ends_with("R"));
        let mut world = World::new();
        assert!(!world.contains_resource_id(declared[0].type_id));
        world.insert_resource(7u32);
        assert!(world.contains_resource_id(declared[0].type_id));
    }
}
