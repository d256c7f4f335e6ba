//! Access sets: which components a query or a system reads and writes.
//!
//! A query builds its [`Access`] once, when the world first meets it; a query that would hand
//! out two references to one column of which at least one is mutable (`(&mut A, &mut A)` or
//! `(&A, &mut A)`) is refused there with a panic naming the component. A system declares its
//! access in the schedule ([`SystemAccess`]); while it runs, the world checks every query,
//! component and resource access against that declaration and panics on an undeclared one, so
//! the schedule table printed for a reader is the truth about what each system touches.

use std::any::{type_name, TypeId};

use crate::component::{Component, ComponentId, ComponentSet, Components};

/// What one query reads, writes, requires and excludes.
#[derive(Clone, Default, Debug)]
pub struct Access {
    reads: ComponentSet,
    writes: ComponentSet,
    required: ComponentSet,
    excluded: ComponentSet,
    conflicts: Vec<ComponentId>,
}

impl Access {
    /// Records a shared borrow of `id`.
    pub fn add_read(&mut self, id: ComponentId) {
        if self.writes.contains(id) {
            self.conflicts.push(id);
        }
        self.reads.insert(id);
    }

    /// Records a mutable borrow of `id`.
    pub fn add_write(&mut self, id: ComponentId) {
        if self.writes.contains(id) || self.reads.contains(id) {
            self.conflicts.push(id);
        }
        self.writes.insert(id);
    }

    /// Only archetypes with `id` match.
    pub fn require(&mut self, id: ComponentId) {
        self.required.insert(id);
    }

    /// Only archetypes without `id` match.
    pub fn exclude(&mut self, id: ComponentId) {
        self.excluded.insert(id);
    }

    /// Whether an archetype with this component set matches.
    #[must_use]
    pub fn matches(&self, set: &ComponentSet) -> bool {
        set.is_superset(&self.required) && !set.intersects(&self.excluded)
    }

    /// Components borrowed twice where one borrow is mutable.
    #[must_use]
    pub fn conflicts(&self) -> &[ComponentId] {
        &self.conflicts
    }

    /// Components read (shared borrows).
    #[must_use]
    pub fn reads(&self) -> &ComponentSet {
        &self.reads
    }

    /// Components written (mutable borrows).
    #[must_use]
    pub fn writes(&self) -> &ComponentSet {
        &self.writes
    }

    /// Panics, naming the query and the component, when the access aliases a column.
    pub(crate) fn assert_no_conflict(&self, query: &str, components: &Components) {
        if let Some(&id) = self.conflicts.first() {
            panic!(
                "query `{query}` borrows component `{}` mutably while also borrowing it \
                 elsewhere in the same query; split it into two queries",
                components.name(id)
            );
        }
    }
}

/// One declared entry: a type, its name, and how to register it.
#[derive(Clone, Copy, Debug)]
struct Declared {
    type_id: TypeId,
    name: &'static str,
    register: Option<fn(&mut Components) -> ComponentId>,
    write: bool,
}

/// One component or resource a system declares: its type, its full type name, and whether it
/// is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Declaration {
    /// The component's or resource's type.
    pub type_id: TypeId,
    /// Its full type name ([`short_name`] shortens it).
    pub name: &'static str,
    /// Whether the system writes it (else it only reads it).
    pub write: bool,
}

/// What a system declares it reads and writes, by type.
#[derive(Clone, Default, Debug)]
pub struct SystemAccess {
    components: Vec<Declared>,
    resources: Vec<Declared>,
}

impl SystemAccess {
    /// Declares a shared read of component `T`.
    pub fn read<T: Component>(&mut self) {
        self.components
            .push(declared::<T>(Some(|c| c.register::<T>()), false));
    }

    /// Declares a write of component `T` (which includes reading it).
    pub fn write<T: Component>(&mut self) {
        self.components
            .push(declared::<T>(Some(|c| c.register::<T>()), true));
    }

    /// Declares a shared read of resource `R`.
    pub fn read_resource<R: 'static>(&mut self) {
        self.resources.push(declared::<R>(None, false));
    }

    /// Declares a write of resource `R`.
    pub fn write_resource<R: 'static>(&mut self) {
        self.resources.push(declared::<R>(None, true));
    }

    /// The resources declared, in declaration order (a resource declared twice appears twice).
    pub fn resources(&self) -> impl Iterator<Item = Declaration> + '_ {
        self.resources.iter().map(Declared::public)
    }

    /// The components declared, in declaration order.
    pub fn components(&self) -> impl Iterator<Item = Declaration> + '_ {
        self.components.iter().map(Declared::public)
    }

    /// Short names of the components and resources read (not written), in declaration order;
    /// the flag is true for resources.
    pub fn read_names(&self) -> impl Iterator<Item = (String, bool)> + '_ {
        self.names(false)
    }

    /// Short names of the components and resources written, in declaration order; the flag is
    /// true for resources.
    pub fn write_names(&self) -> impl Iterator<Item = (String, bool)> + '_ {
        self.names(true)
    }

    fn names(&self, write: bool) -> impl Iterator<Item = (String, bool)> + '_ {
        let components = self.components.iter().map(|d| (d, false));
        let resources = self.resources.iter().map(|d| (d, true));
        components
            .chain(resources)
            .filter(move |(d, _)| d.write == write)
            .map(|(d, is_resource)| (short_name(d.name), is_resource))
    }

    /// Resolves the declaration against a world's component ids.
    pub(crate) fn resolve(&self, name: &'static str, components: &mut Components) -> ActiveAccess {
        let mut active = ActiveAccess {
            system: name,
            reads: ComponentSet::default(),
            writes: ComponentSet::default(),
            resource_reads: Vec::new(),
            resource_writes: Vec::new(),
        };
        for d in &self.components {
            let id = (d.register.expect("component declarations can register"))(components);
            active.reads.insert(id);
            if d.write {
                active.writes.insert(id);
            }
        }
        for d in &self.resources {
            active.resource_reads.push(d.type_id);
            if d.write {
                active.resource_writes.push(d.type_id);
            }
        }
        active
    }
}

impl Declared {
    fn public(&self) -> Declaration {
        Declaration {
            type_id: self.type_id,
            name: self.name,
            write: self.write,
        }
    }
}

fn declared<T: 'static>(
    register: Option<fn(&mut Components) -> ComponentId>,
    write: bool,
) -> Declared {
    Declared {
        type_id: TypeId::of::<T>(),
        name: type_name::<T>(),
        register,
        write,
    }
}

/// A type name with every module path dropped (`alloc::vec::Vec<my::Pos>` → `Vec<Pos>`).
#[must_use]
pub fn short_name(full: &str) -> String {
    let mut out = String::with_capacity(full.len());
    let mut segment_start = 0;
    for (i, c) in full.char_indices() {
        if c == ':' {
            continue;
        }
        if !(c.is_alphanumeric() || c == '_') {
            out.push_str(last_segment(&full[segment_start..i]));
            out.push(c);
            segment_start = i + c.len_utf8();
        }
    }
    out.push_str(last_segment(&full[segment_start..]));
    out
}

fn last_segment(path: &str) -> &str {
    path.rsplit("::").next().unwrap_or(path)
}

/// The declared access of the running system, resolved to ids.
#[derive(Clone, Debug)]
pub(crate) struct ActiveAccess {
    pub system: &'static str,
    reads: ComponentSet,
    writes: ComponentSet,
    resource_reads: Vec<TypeId>,
    resource_writes: Vec<TypeId>,
}

impl ActiveAccess {
    /// Panics unless the query's access is within the declaration.
    pub fn check_query(&self, query: &Access, name: &str, components: &Components) {
        for id in query.writes.iter() {
            self.check_component(id, true, name, components);
        }
        for id in query.reads.iter() {
            self.check_component(id, false, name, components);
        }
    }

    /// Panics unless the component access is declared.
    pub fn check_component(
        &self,
        id: ComponentId,
        write: bool,
        what: &str,
        components: &Components,
    ) {
        let ok = if write {
            self.writes.contains(id)
        } else {
            self.reads.contains(id)
        };
        if !ok {
            panic!(
                "system `{}` {} component `{}` through `{what}` but does not declare it \
                 (add `.{}::<{}>()` to its schedule entry)",
                self.system,
                if write { "writes" } else { "reads" },
                components.name(id),
                if write { "writes" } else { "reads" },
                short_name(components.name(id)),
            );
        }
    }

    /// Panics unless the resource access is declared.
    pub fn check_resource(&self, type_id: TypeId, name: &str, write: bool) {
        let ok = if write {
            self.resource_writes.contains(&type_id)
        } else {
            self.resource_reads.contains(&type_id)
        };
        if !ok {
            panic!(
                "system `{}` {} resource `{name}` but does not declare it \
                 (add `.{}_resource::<{}>()` to its schedule entry)",
                self.system,
                if write { "writes" } else { "reads" },
                if write { "writes" } else { "reads" },
                short_name(name),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::short_name;

    #[test]
    fn short_names_drop_every_module_path() {
        assert_eq!(short_name("my::Pos"), "Pos");
        assert_eq!(
            short_name("walkedit_ecs::events::Events<schedule::WallHit>"),
            "Events<WallHit>"
        );
        assert_eq!(short_name("(a::B, &c::D)"), "(B, &D)");
    }
}
