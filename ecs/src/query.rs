//! Queries: iterating every entity that has a set of components.
//!
//! The world caches one entry per query type (its fetch and filter): the resolved ids, the
//! [`Access`] (checked for aliasing once, when the entry is made) and the list of matching
//! archetypes. Archetypes are never removed, so keeping the list current means testing only the
//! archetypes created since the last use. Iteration walks the matched archetypes and, inside
//! each, the rows, handing out items built from raw column pointers ([`Fetch`]).
//!
//! `World::query` takes the world mutably and may hand out `&mut T`; `World::query_ref` takes
//! it shared and only accepts read-only fetches. Both borrow the world for as long as their
//! items live, which is what makes the raw pointers sound.

use std::any::{type_name, Any, TypeId};
use std::borrow::Cow;
use std::marker::PhantomData;

use crate::access::Access;
use crate::archetype::Archetype;
use crate::component::Components;
use crate::entity::Entity;
use crate::fast_hash::FastMap;
use crate::fetch::{Fetch, ReadOnlyFetch};
use crate::filter::Filter;
use crate::world::World;

/// One cached query: its state, access, and each matched archetype with the columns the fetch
/// found there (a `Vec<(u32, Q::Columns)>`, typed by the query).
struct CachedQuery {
    state: Box<dyn Any + Send + Sync>,
    access: Access,
    matched: Box<dyn Any + Send + Sync>,
    seen: usize,
}

/// A matched archetype and where the fetch's columns are in it.
type Matched<Q> = (u32, <Q as Fetch>::Columns);

/// The world's query cache.
#[derive(Default)]
pub(crate) struct QueryCache {
    index: FastMap<TypeId, usize>,
    entries: Vec<CachedQuery>,
}

impl QueryCache {
    /// The entry for `Q` filtered by `F`, made on first use and brought up to date.
    fn entry<Q: Fetch, F: Filter>(
        &mut self,
        components: &mut Components,
        archetypes: &[Archetype],
    ) -> (&[Matched<Q>], &Access, Q::State) {
        let key = TypeId::of::<(Q::Key, F)>();
        let index = match self.index.get(&key) {
            Some(&index) => index,
            None => {
                let state = Q::init(components);
                let mut access = Access::default();
                Q::access(state, &mut access);
                F::init(components, &mut access);
                access.assert_no_conflict(type_name::<Q>(), components);
                self.entries.push(CachedQuery {
                    state: Box::new(state),
                    access,
                    matched: Box::new(Vec::<Matched<Q>>::new()),
                    seen: 0,
                });
                self.index.insert(key, self.entries.len() - 1);
                self.entries.len() - 1
            }
        };
        let entry = &mut self.entries[index];
        let state = *entry
            .state
            .downcast_ref::<Q::State>()
            .expect("query cache entry holds its own state");
        let matched = entry
            .matched
            .downcast_mut::<Vec<Matched<Q>>>()
            .expect("query cache entry holds its own matches");
        for (i, archetype) in archetypes.iter().enumerate().skip(entry.seen) {
            if entry.access.matches(archetype.set()) {
                matched.push((i as u32, Q::columns(state, archetype)));
            }
        }
        entry.seen = archetypes.len();
        (matched, &entry.access, state)
    }

    /// The matched archetypes of an up-to-date entry, without touching the cache.
    fn current<Q: Fetch, F: Filter>(&self, archetypes: usize) -> Option<&[Matched<Q>]> {
        let entry = &self.entries[*self.index.get(&TypeId::of::<(Q::Key, F)>())?];
        let matched = entry.matched.downcast_ref::<Vec<Matched<Q>>>()?;
        (entry.seen == archetypes).then_some(&matched[..])
    }
}

/// How an iterator takes base pointers: from an exclusive or a shared world borrow.
pub trait BorrowMode<Q: Fetch> {
    /// Base pointers for archetype `archetype`.
    ///
    /// # Safety
    /// `archetype` points to a live archetype borrowed as the mode says for the iterator's life.
    unsafe fn base(columns: Q::Columns, archetype: *mut Archetype) -> Q::Ptr;
}

/// Iteration over an exclusively borrowed world (may hand out `&mut T`).
pub struct Exclusive;
/// Iteration over a shared world (read-only fetches only).
pub struct Shared;

impl<Q: Fetch> BorrowMode<Q> for Exclusive {
    #[inline]
    unsafe fn base(columns: Q::Columns, archetype: *mut Archetype) -> Q::Ptr {
        debug_assert!(!archetype.is_null());
        // SAFETY: the caller guarantees the archetype is live and exclusively borrowed.
        Q::base(columns, unsafe { &mut *archetype })
    }
}

impl<Q: ReadOnlyFetch> BorrowMode<Q> for Shared {
    #[inline]
    unsafe fn base(columns: Q::Columns, archetype: *mut Archetype) -> Q::Ptr {
        debug_assert!(!archetype.is_null());
        // SAFETY: the caller guarantees the archetype is live; only a shared borrow is made.
        Q::base_shared(columns, unsafe { &*archetype })
    }
}

/// An iterator over the items of a query.
pub struct QueryIter<'w, Q: Fetch, M: BorrowMode<Q> = Exclusive> {
    archetypes: *mut Archetype,
    archetype_count: usize,
    matched: Cow<'w, [Matched<Q>]>,
    next_archetype: usize,
    ptr: Q::Ptr,
    row: usize,
    len: usize,
    _world: PhantomData<(&'w mut World, M)>,
}

impl<'w, Q: Fetch, M: BorrowMode<Q>> QueryIter<'w, Q, M> {
    fn new(archetypes: *mut Archetype, count: usize, matched: Cow<'w, [Matched<Q>]>) -> Self {
        Self {
            archetypes,
            archetype_count: count,
            matched,
            next_archetype: 0,
            ptr: Q::dangling(),
            row: 0,
            len: 0,
            _world: PhantomData,
        }
    }

    fn empty() -> Self {
        Self::new(std::ptr::null_mut(), 0, Cow::Borrowed(&[]))
    }

    fn rows_left(&self) -> usize {
        let later: usize = self.matched[self.next_archetype..]
            .iter()
            // SAFETY: matched indices are below `archetype_count`, and the archetypes are live
            // for `'w`; only the length is read.
            .map(|&(i, _)| unsafe { (*self.archetypes.add(i as usize)).len() })
            .sum();
        later + (self.len - self.row)
    }
}

impl<'w, Q: Fetch, M: BorrowMode<Q>> Iterator for QueryIter<'w, Q, M> {
    type Item = Q::Item<'w>;

    #[inline]
    fn next(&mut self) -> Option<Self::Item> {
        loop {
            if self.row < self.len {
                let row = self.row;
                self.row += 1;
                // SAFETY: `ptr` was taken from the current archetype, which the iterator borrows
                // for `'w` and which cannot be resized while that borrow lives; `row < len`; each
                // row is yielded once.
                return Some(unsafe { Q::get(self.ptr, row) });
            }
            let &(index, columns) = self.matched.get(self.next_archetype)?;
            self.next_archetype += 1;
            debug_assert!((index as usize) < self.archetype_count);
            // SAFETY: `index` is a valid archetype index (the cache only records existing ones),
            // so the pointer is in bounds of the borrowed archetype slice.
            let archetype = unsafe { self.archetypes.add(index as usize) };
            // SAFETY: the archetype is live and borrowed as `M` says for `'w`.
            self.ptr = unsafe { M::base(columns, archetype) };
            // SAFETY: as above; only the length is read.
            self.len = unsafe { (*archetype).len() };
            self.row = 0;
        }
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let n = self.rows_left();
        (n, Some(n))
    }
}

impl<Q: Fetch, M: BorrowMode<Q>> ExactSizeIterator for QueryIter<'_, Q, M> {}

impl World {
    /// Iterates every entity that has what `Q` fetches.
    ///
    /// Panics when `Q` borrows one component mutably twice, or mutably and shared (e.g.
    /// `(&mut A, &A)`), and, inside a scheduled system, when `Q` touches a component the system
    /// did not declare.
    pub fn query<Q: Fetch>(&mut self) -> QueryIter<'_, Q> {
        self.query_filtered::<Q, ()>()
    }

    /// Iterates every entity that has what `Q` fetches and passes filter `F`.
    ///
    /// Panics as [`World::query`] does.
    pub fn query_filtered<Q: Fetch, F: Filter>(&mut self) -> QueryIter<'_, Q> {
        let (components, archetypes, queries, active, _) = self.query_parts();
        let (matched, access, _) = queries.entry::<Q, F>(components, archetypes);
        if let Some(active) = active {
            active.check_query(access, type_name::<Q>(), components);
        }
        let count = archetypes.len();
        QueryIter::new(archetypes.as_mut_ptr(), count, Cow::Borrowed(matched))
    }

    /// The items `Q` fetches for one entity; `None` when it is dead or does not match.
    ///
    /// Panics as [`World::query`] does.
    pub fn query_one<Q: Fetch>(&mut self, entity: Entity) -> Option<Q::Item<'_>> {
        let location = self.location(entity)?;
        let (components, archetypes, queries, active, _) = self.query_parts();
        let (_, access, state) = queries.entry::<Q, ()>(components, archetypes);
        if let Some(active) = active {
            active.check_query(access, type_name::<Q>(), components);
        }
        let archetype = &mut archetypes[location.archetype as usize];
        if !access.matches(archetype.set()) {
            return None;
        }
        let columns = Q::columns(state, archetype);
        let ptr = Q::base(columns, archetype);
        // SAFETY: `ptr` comes from this entity's archetype, borrowed through `&mut self` for the
        // item's life; the row is the entity's row, in bounds.
        Some(unsafe { Q::get(ptr, location.row as usize) })
    }

    /// Calls `f` with the position in `entities` and the items `Q` fetches of each entity
    /// there that is alive and matches, in order, skipping the others — what
    /// [`World::query_one`] gives one entity at a time, with one cache look-up and access check
    /// for all of them and the columns found once per archetype met.
    ///
    /// Panics as [`World::query`] does.
    pub fn query_each<Q: Fetch>(
        &mut self,
        entities: &[Entity],
        mut f: impl FnMut(usize, Q::Item<'_>),
    ) {
        let (components, archetypes, queries, active, table) = self.query_parts();
        let (_, access, state) = queries.entry::<Q, ()>(components, archetypes);
        if let Some(active) = active {
            active.check_query(access, type_name::<Q>(), components);
        }
        let mut current: Option<(u32, Q::Ptr)> = None;
        for (at, &entity) in entities.iter().enumerate() {
            let Some(location) = table.location(entity) else {
                continue;
            };
            let ptr = match current {
                Some((archetype, ptr)) if archetype == location.archetype => ptr,
                _ => {
                    let archetype = &mut archetypes[location.archetype as usize];
                    if !access.matches(archetype.set()) {
                        continue;
                    }
                    let ptr = Q::base(Q::columns(state, archetype), archetype);
                    current = Some((location.archetype, ptr));
                    ptr
                }
            };
            // SAFETY: `ptr` comes from this entity's archetype, borrowed through `&mut self` for
            // the whole call and not resized during it (`f` cannot reach the world); the row is
            // the entity's row, in bounds; each item is handed to `f` and dropped before the
            // next is made, so no two live items alias a row even when an entity repeats.
            f(at, unsafe { Q::get(ptr, location.row as usize) });
        }
    }

    /// Iterates a read-only query over a shared world.
    pub fn query_ref<Q: ReadOnlyFetch>(&self) -> QueryIter<'_, Q, Shared> {
        self.query_ref_filtered::<Q, ()>()
    }

    /// Iterates a filtered read-only query over a shared world.
    ///
    /// Uses the query cache when it is current; otherwise matches archetypes afresh (the cache
    /// needs `&mut World` to grow).
    pub fn query_ref_filtered<Q: ReadOnlyFetch, F: Filter>(&self) -> QueryIter<'_, Q, Shared> {
        let (components, archetypes, queries) = self.query_parts_ref();
        if let Some(active) = self.active_access() {
            if let Some(state) = Q::lookup(components) {
                let mut access = Access::default();
                Q::access(state, &mut access);
                active.check_query(&access, type_name::<Q>(), components);
            }
        }
        let Some(state) = Q::lookup(components) else {
            return QueryIter::empty();
        };
        let matched = match queries.current::<Q, F>(archetypes.len()) {
            Some(matched) => Cow::Borrowed(matched),
            None => {
                let mut access = Access::default();
                Q::access(state, &mut access);
                if !F::lookup(components, &mut access) {
                    return QueryIter::empty();
                }
                access.assert_no_conflict(type_name::<Q>(), components);
                Cow::Owned(
                    archetypes
                        .iter()
                        .enumerate()
                        .filter(|(_, a)| access.matches(a.set()))
                        .map(|(i, a)| (i as u32, Q::columns(state, a)))
                        .collect(),
                )
            }
        };
        // The shared mode only ever makes shared references from this pointer.
        let base = archetypes.as_ptr().cast_mut();
        QueryIter::new(base, archetypes.len(), matched)
    }
}
