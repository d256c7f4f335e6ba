//! What a query hands out per row: `&T`, `&mut T`, `Option<&T>`, `Option<&mut T>`, `Entity`, and
//! tuples of these.
//!
//! A [`Fetch`] resolves its component ids once ([`Fetch::init`]), reports its [`Access`], takes
//! a base pointer to each column of a matching archetype ([`Fetch::base`]) and turns a row
//! index into an item ([`Fetch::get`]). The raw pointers are what let one query borrow several
//! columns of one archetype at once; soundness rests on the access check (no column is borrowed
//! mutably twice, nor mutably and shared) and on the query borrowing the world for as long as
//! its items live.

use std::marker::PhantomData;
use std::ptr::NonNull;

use crate::access::Access;
use crate::archetype::Archetype;
use crate::column::{typed, typed_mut};
use crate::component::{Component, ComponentId, Components};
use crate::entity::Entity;

/// One element of a query.
///
/// # Safety
/// An implementation must report through [`Fetch::access`] every component whose column
/// [`Fetch::base`] takes a pointer to, as a write when [`Fetch::get`] hands out `&mut`, and must
/// require (in `access`) every component whose column `base` needs. [`Fetch::get`] may only
/// dereference the pointer `base` returned at an in-bounds row.
pub unsafe trait Fetch {
    /// The item handed out for one row, borrowing the world for `'w`.
    type Item<'w>;
    /// A `'static` stand-in for the fetch type, used to key the query cache.
    type Key: 'static;
    /// Resolved component ids.
    type State: Copy + Default + Send + Sync + 'static;
    /// Where its columns are in one matching archetype (resolved once per archetype, cached).
    type Columns: Copy + Send + Sync + 'static;
    /// Base pointers into one archetype's columns.
    type Ptr: Copy;

    /// Resolves the ids, registering unknown component types.
    fn init(components: &mut Components) -> Self::State;
    /// Resolves the ids without registering; `None` when a required type is unknown.
    fn lookup(components: &Components) -> Option<Self::State>;
    /// Reports reads, writes and required components.
    fn access(state: Self::State, access: &mut Access);
    /// A pointer value that is never dereferenced (before the first archetype).
    fn dangling() -> Self::Ptr;
    /// Finds its columns in a matching archetype.
    fn columns(state: Self::State, archetype: &Archetype) -> Self::Columns;
    /// Base pointers for a matching archetype, from the columns found there.
    fn base(columns: Self::Columns, archetype: &mut Archetype) -> Self::Ptr;
    /// The item at `row`.
    ///
    /// # Safety
    /// `ptr` came from [`Fetch::base`] of an archetype that is still borrowed by the caller for
    /// `'w` and not resized since; `row` is below that archetype's length; no other live item
    /// aliases the same row mutably.
    unsafe fn get<'w>(ptr: Self::Ptr, row: usize) -> Self::Item<'w>;
}

/// A fetch that only reads, so it can run on a shared world.
///
/// # Safety
/// [`ReadOnlyFetch::base_shared`] must return what [`Fetch::base`] would, and [`Fetch::get`]
/// must never write through it.
pub unsafe trait ReadOnlyFetch: Fetch {
    /// Base pointers for a matching archetype, from a shared borrow.
    fn base_shared(columns: Self::Columns, archetype: &Archetype) -> Self::Ptr;
}

/// A pointer to the first row of a column, carrying the column's length in debug builds so
/// that every row access checks its bound there.
pub struct ColumnPtr<T> {
    base: NonNull<T>,
    #[cfg(debug_assertions)]
    len: usize,
}

impl<T> Clone for ColumnPtr<T> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<T> Copy for ColumnPtr<T> {}

impl<T> ColumnPtr<T> {
    fn dangling() -> Self {
        Self::from_slice(&[])
    }

    fn from_slice(column: &[T]) -> Self {
        Self {
            base: NonNull::from(column).cast(),
            #[cfg(debug_assertions)]
            len: column.len(),
        }
    }

    fn from_mut_slice(column: &mut [T]) -> Self {
        Self {
            #[cfg(debug_assertions)]
            len: column.len(),
            base: NonNull::from(column).cast(),
        }
    }

    /// The pointer to `row`.
    ///
    /// # Safety
    /// `row` is below the length of the column this pointer was taken from, and that column
    /// is still borrowed and has not been resized since.
    #[inline(always)]
    unsafe fn at(self, row: usize) -> NonNull<T> {
        #[cfg(debug_assertions)]
        debug_assert!(row < self.len, "row {row} out of a column of {}", self.len);
        // SAFETY: the caller guarantees `row` is in bounds of the column, so the offset stays
        // inside its allocation.
        unsafe { self.base.add(row) }
    }
}

/// Cache key for `&T`.
pub struct Read<T>(PhantomData<T>);
/// Cache key for `&mut T`.
pub struct Write<T>(PhantomData<T>);

fn column_of(archetype: &Archetype, id: ComponentId) -> usize {
    archetype
        .column_index(id)
        .expect("a matched archetype has every required column")
}

// SAFETY: `access` reports the one column `base` points into as a read and requires it; `get`
// only creates a shared reference at the given row.
unsafe impl<T: Component> Fetch for &T {
    type Item<'w> = &'w T;
    type Key = Read<T>;
    type State = ComponentId;
    type Columns = usize;
    type Ptr = ColumnPtr<T>;

    fn init(components: &mut Components) -> ComponentId {
        components.register::<T>()
    }
    fn lookup(components: &Components) -> Option<ComponentId> {
        components.get::<T>()
    }
    fn access(state: ComponentId, access: &mut Access) {
        access.add_read(state);
        access.require(state);
    }
    fn dangling() -> ColumnPtr<T> {
        ColumnPtr::dangling()
    }
    fn columns(state: ComponentId, archetype: &Archetype) -> usize {
        column_of(archetype, state)
    }
    fn base(column: usize, archetype: &mut Archetype) -> ColumnPtr<T> {
        Self::base_shared(column, archetype)
    }
    #[inline(always)]
    unsafe fn get<'w>(ptr: ColumnPtr<T>, row: usize) -> &'w T {
        // SAFETY: the caller guarantees `row` is in bounds of the column `ptr` points to and that
        // the column stays borrowed, unresized, for `'w`.
        unsafe { ptr.at(row).as_ref() }
    }
}

// SAFETY: `base_shared` is `base`; `get` only reads.
unsafe impl<T: Component> ReadOnlyFetch for &T {
    fn base_shared(column: usize, archetype: &Archetype) -> ColumnPtr<T> {
        ColumnPtr::from_slice(typed::<T>(archetype.column(column)))
    }
}

// SAFETY: `access` reports the one column `base` points into as a write and requires it; the
// pointer comes from a mutable borrow of the column.
unsafe impl<T: Component> Fetch for &mut T {
    type Item<'w> = &'w mut T;
    type Key = Write<T>;
    type State = ComponentId;
    type Columns = usize;
    type Ptr = ColumnPtr<T>;

    fn init(components: &mut Components) -> ComponentId {
        components.register::<T>()
    }
    fn lookup(components: &Components) -> Option<ComponentId> {
        components.get::<T>()
    }
    fn access(state: ComponentId, access: &mut Access) {
        access.add_write(state);
        access.require(state);
    }
    fn dangling() -> ColumnPtr<T> {
        ColumnPtr::dangling()
    }
    fn columns(state: ComponentId, archetype: &Archetype) -> usize {
        column_of(archetype, state)
    }
    fn base(column: usize, archetype: &mut Archetype) -> ColumnPtr<T> {
        ColumnPtr::from_mut_slice(typed_mut::<T>(archetype.column_mut(column)))
    }
    #[inline(always)]
    unsafe fn get<'w>(ptr: ColumnPtr<T>, row: usize) -> &'w mut T {
        // SAFETY: as for `&T`; the access check guarantees no other borrow of this column, and
        // each row is handed out once per iteration.
        unsafe { ptr.at(row).as_mut() }
    }
}

// SAFETY: reports a read of the optional column without requiring it; `base` yields `None` when
// the archetype lacks it.
unsafe impl<T: Component> Fetch for Option<&T> {
    type Item<'w> = Option<&'w T>;
    type Key = Option<Read<T>>;
    type State = Option<ComponentId>;
    type Columns = Option<usize>;
    type Ptr = Option<ColumnPtr<T>>;

    fn init(components: &mut Components) -> Self::State {
        Some(components.register::<T>())
    }
    fn lookup(components: &Components) -> Option<Self::State> {
        Some(components.get::<T>())
    }
    fn access(state: Self::State, access: &mut Access) {
        if let Some(id) = state {
            access.add_read(id);
        }
    }
    fn dangling() -> Self::Ptr {
        None
    }
    fn columns(state: Self::State, archetype: &Archetype) -> Option<usize> {
        archetype.column_index(state?)
    }
    fn base(column: Option<usize>, archetype: &mut Archetype) -> Self::Ptr {
        Self::base_shared(column, archetype)
    }
    #[inline(always)]
    unsafe fn get<'w>(ptr: Self::Ptr, row: usize) -> Self::Item<'w> {
        // SAFETY: as for `&T`, when the column exists.
        ptr.map(|p| unsafe { p.at(row).as_ref() })
    }
}

// SAFETY: `base_shared` is `base`; `get` only reads.
unsafe impl<T: Component> ReadOnlyFetch for Option<&T> {
    fn base_shared(column: Option<usize>, archetype: &Archetype) -> Self::Ptr {
        column.map(|index| ColumnPtr::from_slice(typed::<T>(archetype.column(index))))
    }
}

// SAFETY: reports a write of the optional column without requiring it.
unsafe impl<T: Component> Fetch for Option<&mut T> {
    type Item<'w> = Option<&'w mut T>;
    type Key = Option<Write<T>>;
    type State = Option<ComponentId>;
    type Columns = Option<usize>;
    type Ptr = Option<ColumnPtr<T>>;

    fn init(components: &mut Components) -> Self::State {
        Some(components.register::<T>())
    }
    fn lookup(components: &Components) -> Option<Self::State> {
        Some(components.get::<T>())
    }
    fn access(state: Self::State, access: &mut Access) {
        if let Some(id) = state {
            access.add_write(id);
        }
    }
    fn dangling() -> Self::Ptr {
        None
    }
    fn columns(state: Self::State, archetype: &Archetype) -> Option<usize> {
        archetype.column_index(state?)
    }
    fn base(column: Option<usize>, archetype: &mut Archetype) -> Self::Ptr {
        column.map(|index| ColumnPtr::from_mut_slice(typed_mut::<T>(archetype.column_mut(index))))
    }
    #[inline(always)]
    unsafe fn get<'w>(ptr: Self::Ptr, row: usize) -> Self::Item<'w> {
        // SAFETY: as for `&mut T`, when the column exists.
        ptr.map(|p| unsafe { p.at(row).as_mut() })
    }
}

// SAFETY: reads only the archetype's entity list, which no query can borrow mutably.
unsafe impl Fetch for Entity {
    type Item<'w> = Entity;
    type Key = Entity;
    type State = ();
    type Columns = ();
    type Ptr = ColumnPtr<Entity>;

    fn init(_: &mut Components) {}
    fn lookup(_: &Components) -> Option<()> {
        Some(())
    }
    fn access((): (), _: &mut Access) {}
    fn dangling() -> ColumnPtr<Entity> {
        ColumnPtr::dangling()
    }
    fn columns((): (), _: &Archetype) {}
    fn base((): (), archetype: &mut Archetype) -> ColumnPtr<Entity> {
        Self::base_shared((), archetype)
    }
    #[inline(always)]
    unsafe fn get<'w>(ptr: ColumnPtr<Entity>, row: usize) -> Self::Item<'w> {
        // SAFETY: the caller guarantees `row` is in bounds of the entity list.
        unsafe { *ptr.at(row).as_ptr() }
    }
}

// SAFETY: `base_shared` is `base`; `get` only reads.
unsafe impl ReadOnlyFetch for Entity {
    fn base_shared((): (), archetype: &Archetype) -> ColumnPtr<Entity> {
        ColumnPtr::from_slice(archetype.entities())
    }
}

macro_rules! tuple_fetch {
    ($($t:ident $s:ident $i:tt),+) => {
        // SAFETY: each element upholds the contract for its own columns, and `access` gathers
        // all of them, so a column shared by two elements is caught as a conflict.
        unsafe impl<$($t: Fetch),+> Fetch for ($($t,)+) {
            type Item<'w> = ($($t::Item<'w>,)+);
            type Key = ($($t::Key,)+);
            type State = ($($t::State,)+);
            type Columns = ($($t::Columns,)+);
            type Ptr = ($($t::Ptr,)+);

            fn init(components: &mut Components) -> Self::State {
                ($($t::init(components),)+)
            }
            fn lookup(components: &Components) -> Option<Self::State> {
                Some(($($t::lookup(components)?,)+))
            }
            #[allow(non_snake_case)]
            fn access(state: Self::State, access: &mut Access) {
                let ($($s,)+) = state;
                $($t::access($s, access);)+
            }
            fn dangling() -> Self::Ptr {
                ($($t::dangling(),)+)
            }
            #[allow(non_snake_case)]
            fn columns(state: Self::State, archetype: &Archetype) -> Self::Columns {
                let ($($s,)+) = state;
                ($($t::columns($s, archetype),)+)
            }
            #[allow(non_snake_case)]
            fn base(columns: Self::Columns, archetype: &mut Archetype) -> Self::Ptr {
                let ($($s,)+) = columns;
                ($($t::base($s, archetype),)+)
            }
            #[inline(always)]
            #[allow(non_snake_case)]
            unsafe fn get<'w>(ptr: Self::Ptr, row: usize) -> Self::Item<'w> {
                let ($($s,)+) = ptr;
                // SAFETY: forwarded from the caller, element by element.
                unsafe { ($($t::get($s, row),)+) }
            }
        }

        // SAFETY: every element is read-only and `base_shared` forwards element by element.
        unsafe impl<$($t: ReadOnlyFetch),+> ReadOnlyFetch for ($($t,)+) {
            #[allow(non_snake_case)]
            fn base_shared(columns: Self::Columns, archetype: &Archetype) -> Self::Ptr {
                let ($($s,)+) = columns;
                ($($t::base_shared($s, archetype),)+)
            }
        }
    };
}

for_each_prefix!(tuple_fetch; A a 0, B b 1, C c 2, D d 3, E e 4, F f 5, G g 6, H h 7);
