//! Query filters: `With<T>`, `Without<T>` and tuples of them.
//!
//! A filter only narrows which archetypes a query matches; it borrows no column.

use std::marker::PhantomData;

use crate::access::Access;
use crate::component::{Component, Components};

/// Narrows the archetypes a query matches.
pub trait Filter: 'static {
    /// Records required and excluded components, registering unknown types.
    fn init(components: &mut Components, access: &mut Access);
    /// Records them without registering; `false` when nothing can match.
    fn lookup(components: &Components, access: &mut Access) -> bool;
}

/// Matches entities that have `T`, without borrowing it.
pub struct With<T>(PhantomData<T>);

/// Matches entities that lack `T`.
pub struct Without<T>(PhantomData<T>);

impl Filter for () {
    fn init(_: &mut Components, _: &mut Access) {}
    fn lookup(_: &Components, _: &mut Access) -> bool {
        true
    }
}

impl<T: Component> Filter for With<T> {
    fn init(components: &mut Components, access: &mut Access) {
        access.require(components.register::<T>());
    }
    fn lookup(components: &Components, access: &mut Access) -> bool {
        components.get::<T>().map(|id| access.require(id)).is_some()
    }
}

impl<T: Component> Filter for Without<T> {
    fn init(components: &mut Components, access: &mut Access) {
        access.exclude(components.register::<T>());
    }
    fn lookup(components: &Components, access: &mut Access) -> bool {
        if let Some(id) = components.get::<T>() {
            access.exclude(id);
        }
        true
    }
}

macro_rules! tuple_filter {
    ($($t:ident $v:ident $i:tt),+) => {
        impl<$($t: Filter),+> Filter for ($($t,)+) {
            fn init(components: &mut Components, access: &mut Access) {
                $($t::init(components, access);)+
            }
            fn lookup(components: &Components, access: &mut Access) -> bool {
                true $(&& $t::lookup(components, access))+
            }
        }
    };
}

for_each_prefix!(tuple_filter; A a 0, B b 1, C c 2, D d 3);
