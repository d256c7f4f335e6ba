//! The state hash: a stable digest of the parts of a world that make up its observable state.
//!
//! Replays are checked frame by frame by comparing state hashes, so the hash must be the same on
//! every run, process and machine for the same world: it is FNV-1a over explicit little-endian
//! encodings (floats by their bits), walked in an order fixed by the world (entity slot order,
//! then hashed components in registration order), never by `TypeId` or hash-map order.

use crate::entity::Entity;

/// An FNV-1a 64-bit hasher over explicit byte encodings.
#[derive(Clone, Debug)]
pub struct StateHasher(u64);

impl Default for StateHasher {
    fn default() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
}

impl StateHasher {
    /// Feeds raw bytes.
    pub fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }

    /// Feeds any [`StateHash`] value.
    pub fn add<T: StateHash + ?Sized>(&mut self, value: &T) {
        value.state_hash(self);
    }

    /// The digest so far.
    #[must_use]
    pub fn finish(&self) -> u64 {
        self.0
    }
}

/// A value that contributes to the state hash with a stable encoding.
pub trait StateHash {
    /// Feeds this value's encoding to `hasher`.
    fn state_hash(&self, hasher: &mut StateHasher);
}

macro_rules! int_state_hash {
    ($($t:ty),*) => {$(
        impl StateHash for $t {
            fn state_hash(&self, hasher: &mut StateHasher) {
                hasher.write(&self.to_le_bytes());
            }
        }
    )*};
}
int_state_hash!(u8, u16, u32, u64, u128, i8, i16, i32, i64, i128);

impl StateHash for usize {
    fn state_hash(&self, hasher: &mut StateHasher) {
        (*self as u64).state_hash(hasher);
    }
}

impl StateHash for isize {
    fn state_hash(&self, hasher: &mut StateHasher) {
        (*self as i64).state_hash(hasher);
    }
}

impl<T: StateHash + ?Sized> StateHash for &T {
    fn state_hash(&self, hasher: &mut StateHasher) {
        (**self).state_hash(hasher);
    }
}

impl StateHash for f32 {
    fn state_hash(&self, hasher: &mut StateHasher) {
        self.to_bits().state_hash(hasher);
    }
}

impl StateHash for f64 {
    fn state_hash(&self, hasher: &mut StateHasher) {
        self.to_bits().state_hash(hasher);
    }
}

impl StateHash for bool {
    fn state_hash(&self, hasher: &mut StateHasher) {
        u8::from(*self).state_hash(hasher);
    }
}

impl StateHash for str {
    fn state_hash(&self, hasher: &mut StateHasher) {
        self.len().state_hash(hasher);
        hasher.write(self.as_bytes());
    }
}

impl StateHash for String {
    fn state_hash(&self, hasher: &mut StateHasher) {
        self.as_str().state_hash(hasher);
    }
}

impl StateHash for Entity {
    fn state_hash(&self, hasher: &mut StateHasher) {
        self.to_bits().state_hash(hasher);
    }
}

impl<T: StateHash> StateHash for [T] {
    fn state_hash(&self, hasher: &mut StateHasher) {
        self.len().state_hash(hasher);
        for item in self {
            item.state_hash(hasher);
        }
    }
}

impl<T: StateHash> StateHash for Vec<T> {
    fn state_hash(&self, hasher: &mut StateHasher) {
        self.as_slice().state_hash(hasher);
    }
}

impl<T: StateHash, const N: usize> StateHash for [T; N] {
    fn state_hash(&self, hasher: &mut StateHasher) {
        for item in self {
            item.state_hash(hasher);
        }
    }
}

impl<T: StateHash> StateHash for Option<T> {
    fn state_hash(&self, hasher: &mut StateHasher) {
        match self {
            None => 0u8.state_hash(hasher),
            Some(v) => {
                1u8.state_hash(hasher);
                v.state_hash(hasher);
            }
        }
    }
}

macro_rules! tuple_state_hash {
    ($($t:ident $v:ident $i:tt),+) => {
        impl<$($t: StateHash),+> StateHash for ($($t,)+) {
            fn state_hash(&self, hasher: &mut StateHasher) {
                $(self.$i.state_hash(hasher);)+
            }
        }
    };
}
for_each_prefix!(tuple_state_hash; A a 0, B b 1, C c 2, D d 3);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_fnv_vector() {
        let mut h = StateHasher::default();
        h.write(b"a");
        assert_eq!(h.finish(), 0xaf63_dc4c_8601_ec8c);
    }

    #[test]
    fn floats_hash_by_bits() {
        let digest = |v: f32| {
            let mut h = StateHasher::default();
            h.add(&v);
            h.finish()
        };
        assert_ne!(digest(0.0), digest(-0.0));
        assert_eq!(digest(1.5), digest(1.5));
    }
}
