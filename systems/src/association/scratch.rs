//! [`Scratch`]: a procedure's local storage for one manipulation (thesis §3.2.7), cleared on
//! release. Each procedure of a chain gets its own.

use std::any::Any;

/// One procedure's storage, kept from the grab to the release of a manipulation.
#[derive(Default)]
pub struct Scratch {
    value: Option<Box<dyn Any + Send + Sync>>,
    live: bool,
}

impl std::fmt::Debug for Scratch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Scratch")
            .field("used", &self.value.is_some())
            .field("live", &self.live)
            .finish()
    }
}

impl Scratch {
    /// The scratch of a manipulation, kept from frame to frame (a query's is not live).
    #[must_use]
    pub fn live() -> Self {
        Self {
            value: None,
            live: true,
        }
    }

    /// Whether this is a manipulation's scratch rather than a one-off query's.
    #[must_use]
    pub fn is_live(&self) -> bool {
        self.live
    }

    /// The stored `T`, made with `make` on first use (or when a different type was stored).
    pub fn get_or_insert_with<T: Any + Send + Sync>(&mut self, make: impl FnOnce() -> T) -> &mut T {
        if !self.value.as_ref().is_some_and(|v| v.is::<T>()) {
            self.value = Some(Box::new(make()));
        }
        self.value
            .as_mut()
            .and_then(|v| v.downcast_mut::<T>())
            .expect("the value was just stored as T")
    }

    /// The stored `T`, if one is.
    #[must_use]
    pub fn get<T: Any + Send + Sync>(&self) -> Option<&T> {
        self.value.as_ref().and_then(|v| v.downcast_ref::<T>())
    }

    /// Forgets what is stored.
    pub fn clear(&mut self) {
        self.value = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_a_value_until_cleared() {
        let mut s = Scratch::default();
        *s.get_or_insert_with(|| 1u32) += 1;
        assert_eq!(*s.get_or_insert_with(|| 7u32), 2);
        assert_eq!(s.get::<u32>(), Some(&2));
        assert_eq!(s.get::<i64>(), None);
        s.clear();
        assert_eq!(s.get::<u32>(), None);
    }
}
