//! Type-erased component columns.
//!
//! A column is a plain `Vec<T>` behind the object-safe [`Column`] trait, so an archetype can hold
//! columns of types it does not know statically. Moving a row between archetypes and dropping a
//! row go through the trait; typed access downcasts the column once and works on the `Vec`.

use std::any::Any;

/// A `Vec<T>` of one component type, seen without its type.
pub trait Column: Any + Send + Sync {
    /// Number of rows.
    fn len(&self) -> usize;
    /// Whether the column has no rows.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Removes `row` by swapping the last row into it, dropping the value.
    fn swap_remove_drop(&mut self, row: usize);
    /// Removes `row` by swapping the last row into it and pushes the value onto `dst`.
    ///
    /// Panics when `dst` holds another component type.
    fn swap_remove_into(&mut self, row: usize, dst: &mut dyn Column);
    /// Reserves room for `additional` rows.
    fn reserve(&mut self, additional: usize);
    /// The column as `Any`, for downcasting to `Vec<T>`.
    fn as_any(&self) -> &dyn Any;
    /// The column as mutable `Any`, for downcasting to `Vec<T>`.
    fn as_any_mut(&mut self) -> &mut dyn Any;
}

impl<T: Send + Sync + 'static> Column for Vec<T> {
    fn len(&self) -> usize {
        Vec::len(self)
    }

    fn swap_remove_drop(&mut self, row: usize) {
        self.swap_remove(row);
    }

    fn swap_remove_into(&mut self, row: usize, dst: &mut dyn Column) {
        let value = self.swap_remove(row);
        typed_mut::<T>(dst).push(value);
    }

    fn reserve(&mut self, additional: usize) {
        Vec::reserve(self, additional);
    }

    fn as_any(&self) -> &dyn Any {
        self
    }

    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
}

/// The column as `Vec<T>`; panics when it holds another type (an internal invariant).
pub(crate) fn typed<T: 'static>(column: &dyn Column) -> &Vec<T> {
    column
        .as_any()
        .downcast_ref::<Vec<T>>()
        .expect("column holds another component type")
}

/// The column as `&mut Vec<T>`; panics when it holds another type (an internal invariant).
pub(crate) fn typed_mut<T: 'static>(column: &mut dyn Column) -> &mut Vec<T> {
    column
        .as_any_mut()
        .downcast_mut::<Vec<T>>()
        .expect("column holds another component type")
}
