//! Bundles: tuples of components spawned, inserted or removed together.
//!
//! A bundle knows its component types in tuple order and can write itself into the columns of
//! an archetype. Writing row `r` of a column that already holds `r + 1` values replaces the
//! value (an insert over an existing component); otherwise it pushes. Batches push column by
//! column after one downcast per column, which is what makes `spawn_batch` fast.

use crate::column::{typed_mut, Column};
use crate::component::{Component, ComponentId, Components};

/// A tuple of distinct component types.
pub trait Bundle: Send + Sync + 'static {
    /// Appends the ids of the bundle's types, in tuple order, registering them.
    fn register(components: &mut Components, ids: &mut Vec<ComponentId>);

    /// Writes the components into `row` of the columns at `cols` (tuple order).
    fn put(self, columns: &mut [Box<dyn Column>], cols: &[usize], row: usize);

    /// Pushes every bundle of `iter` onto the columns at `cols`, calling `row_done` after each
    /// (so the caller records the entity of that row before the iterator runs again).
    fn put_batch<I: Iterator<Item = Self>, R: FnMut()>(
        iter: I,
        columns: &mut [Box<dyn Column>],
        cols: &[usize],
        row_done: R,
    ) where
        Self: Sized;

    /// Swap-removes `row` from the columns at `cols` and returns the components.
    fn take(columns: &mut [Box<dyn Column>], cols: &[usize], row: usize) -> Self
    where
        Self: Sized;
}

/// Writes `value` at `row`: replace when the row exists, push when it is the next one.
#[inline]
fn put_one<T>(column: &mut Vec<T>, row: usize, value: T) {
    if row < column.len() {
        column[row] = value;
    } else {
        debug_assert_eq!(row, column.len(), "rows are written in order");
        column.push(value);
    }
}

impl Bundle for () {
    fn register(_: &mut Components, _: &mut Vec<ComponentId>) {}
    fn put(self, _: &mut [Box<dyn Column>], _: &[usize], _: usize) {}
    fn put_batch<I: Iterator<Item = Self>, R: FnMut()>(
        iter: I,
        _: &mut [Box<dyn Column>],
        _: &[usize],
        mut row_done: R,
    ) {
        iter.for_each(|()| row_done());
    }
    fn take(_: &mut [Box<dyn Column>], _: &[usize], _: usize) -> Self {}
}

macro_rules! tuple_bundle {
    ($($t:ident $v:ident $i:tt),+) => {
        impl<$($t: Component),+> Bundle for ($($t,)+) {
            fn register(components: &mut Components, ids: &mut Vec<ComponentId>) {
                $(ids.push(components.register::<$t>());)+
            }

            fn put(self, columns: &mut [Box<dyn Column>], cols: &[usize], row: usize) {
                let [$($v),+] = columns
                    .get_disjoint_mut([$(cols[$i]),+])
                    .expect("bundle columns are distinct");
                $(put_one(typed_mut::<$t>(&mut **$v), row, self.$i);)+
            }

            fn put_batch<Iter: Iterator<Item = Self>, Done: FnMut()>(
                iter: Iter,
                columns: &mut [Box<dyn Column>],
                cols: &[usize],
                mut row_done: Done,
            ) {
                let [$($v),+] = columns
                    .get_disjoint_mut([$(cols[$i]),+])
                    .expect("bundle columns are distinct");
                $(let $v = typed_mut::<$t>(&mut **$v);)+
                let (lower, _) = iter.size_hint();
                $($v.reserve(lower);)+
                for bundle in iter {
                    $($v.push(bundle.$i);)+
                    row_done();
                }
            }

            fn take(columns: &mut [Box<dyn Column>], cols: &[usize], row: usize) -> Self {
                let [$($v),+] = columns
                    .get_disjoint_mut([$(cols[$i]),+])
                    .expect("bundle columns are distinct");
                ($(typed_mut::<$t>(&mut **$v).swap_remove(row),)+)
            }
        }
    };
}

for_each_prefix!(tuple_bundle; A a 0, B b 1, C c 2, D d 3, E e 4, F f 5, G g 6, H h 7, I i 8, J j 9);
