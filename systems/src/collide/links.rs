//! [`CollisionLinks`]: the links between pairs of objects that may collide (thesis §4.2.2,
//! fig. 24).
//!
//! WKCM hung a singly linked list of simulation links off every object, each link a member of
//! both objects' lists and holding the n×m matrix of closest features of the objects'
//! sub-polytopes. Here the links live in one table keyed by the pair `(low, high)` of object
//! indices (a `BTreeMap`, so every iteration is in ascending pair order) beside, per object,
//! the ascending list of its partners — the two lists of the thesis. A link's cache and closest
//! features are kept for the order `(low, high)`; [`CollisionLinks::cache_mut`] hands them to a
//! caller in either order ([`LinkCache`]) and turns the answers round for it.

use std::collections::BTreeMap;

use glam::Affine3A;
use walkedit_engine::physics::convex::ConvexPiece;
use walkedit_engine::physics::gjk::{object_distance, ObjectClosest, PairCache};

/// One link: the warm start and the last answer of a pair of objects, in the order
/// `(low, high)`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Link {
    /// The last witness features of every pair of pieces (low's piece, high's piece).
    pub cache: PairCache,
    /// The last closest pieces, points and features (low as A, high as B); `None` before the
    /// first query or when an object has no piece.
    pub closest: Option<ObjectClosest>,
    /// The placements (low, high) of the last query.
    pub poses: Option<(Affine3A, Affine3A)>,
}

impl Link {
    /// The distance of the last query, if any.
    #[must_use]
    pub fn distance(&self) -> Option<f32> {
        self.closest.map(|c| c.closest.distance)
    }
}

/// The links between pairs of objects (see the module docs).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CollisionLinks {
    links: BTreeMap<(usize, usize), Link>,
    partners: BTreeMap<usize, Vec<usize>>,
}

/// The pair in link order and whether the caller's order was the other one.
fn ordered(a: usize, b: usize) -> ((usize, usize), bool) {
    if a <= b {
        ((a, b), false)
    } else {
        ((b, a), true)
    }
}

/// An answer for the order (B, A) from one for (A, B); the witness stays as it was (it is the
/// link's, in the link's order).
#[must_use]
fn turned(c: ObjectClosest) -> ObjectClosest {
    let mut t = c;
    t.piece_a = c.piece_b;
    t.piece_b = c.piece_a;
    t.closest.point_a = c.closest.point_b;
    t.closest.point_b = c.closest.point_a;
    t.closest.normal = -c.closest.normal;
    t.closest.feature_a = c.closest.feature_b;
    t.closest.feature_b = c.closest.feature_a;
    t
}

impl CollisionLinks {
    /// No links.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Links `a` and `b` (either order); false when they are one object or already linked.
    pub fn link(&mut self, a: usize, b: usize) -> bool {
        if a == b {
            return false;
        }
        let (key, _) = ordered(a, b);
        if self.links.contains_key(&key) {
            return false;
        }
        self.links.insert(key, Link::default());
        for (x, y) in [(key.0, key.1), (key.1, key.0)] {
            let list = self.partners.entry(x).or_default();
            if let Err(at) = list.binary_search(&y) {
                list.insert(at, y);
            }
        }
        true
    }

    /// Removes the link of `a` and `b` (either order); false when there was none.
    pub fn unlink(&mut self, a: usize, b: usize) -> bool {
        let (key, _) = ordered(a, b);
        if self.links.remove(&key).is_none() {
            return false;
        }
        for (x, y) in [(key.0, key.1), (key.1, key.0)] {
            if let Some(list) = self.partners.get_mut(&x) {
                if let Ok(at) = list.binary_search(&y) {
                    list.remove(at);
                }
                if list.is_empty() {
                    self.partners.remove(&x);
                }
            }
        }
        true
    }

    /// Removes every link; keeps nothing.
    pub fn clear(&mut self) {
        self.links.clear();
        self.partners.clear();
    }

    /// Whether `a` and `b` are linked (either order).
    #[must_use]
    pub fn is_linked(&self, a: usize, b: usize) -> bool {
        self.links.contains_key(&ordered(a, b).0)
    }

    /// The objects linked to `a`, ascending.
    #[must_use]
    pub fn links_of(&self, a: usize) -> &[usize] {
        self.partners.get(&a).map_or(&[], Vec::as_slice)
    }

    /// The link of `a` and `b` (either order), in the link's order `(low, high)`.
    #[must_use]
    pub fn get(&self, a: usize, b: usize) -> Option<&Link> {
        self.links.get(&ordered(a, b).0)
    }

    /// The link of `a` and `b` (either order), mutable, in the link's order `(low, high)`.
    pub fn get_mut(&mut self, a: usize, b: usize) -> Option<&mut Link> {
        self.links.get_mut(&ordered(a, b).0)
    }

    /// The objects that have a link, ascending.
    pub fn objects(&self) -> impl Iterator<Item = usize> + '_ {
        self.partners.keys().copied()
    }

    /// The last distance found between `a` and `b`, if they are linked and were queried.
    #[must_use]
    pub fn distance(&self, a: usize, b: usize) -> Option<f32> {
        self.get(a, b).and_then(Link::distance)
    }

    /// The warm start of `a` and `b` for a query in the caller's order `(a, b)`.
    pub fn cache_mut(&mut self, a: usize, b: usize) -> Option<LinkCache<'_>> {
        let (key, swapped) = ordered(a, b);
        self.links
            .get_mut(&key)
            .map(|link| LinkCache { link, swapped })
    }

    /// The number of links.
    #[must_use]
    pub fn len(&self) -> usize {
        self.links.len()
    }

    /// Whether there is no link.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.links.is_empty()
    }

    /// Every link with its pair `(low, high)`, in ascending pair order.
    pub fn iter(&self) -> impl Iterator<Item = ((usize, usize), &Link)> + '_ {
        self.links.iter().map(|(k, l)| (*k, l))
    }

    /// Every link with its pair `(low, high)`, mutable, in ascending pair order.
    pub fn iter_mut(&mut self) -> impl Iterator<Item = ((usize, usize), &mut Link)> + '_ {
        self.links.iter_mut().map(|(k, l)| (*k, l))
    }

    /// Keeps the links whose pair `(low, high)` satisfies `keep`; returns how many were
    /// removed.
    pub fn retain(&mut self, mut keep: impl FnMut(usize, usize) -> bool) -> usize {
        let gone: Vec<(usize, usize)> = self
            .links
            .keys()
            .copied()
            .filter(|&(a, b)| !keep(a, b))
            .collect();
        for &(a, b) in &gone {
            self.unlink(a, b);
        }
        gone.len()
    }
}

/// A link's warm start lent for a query in the caller's order (see
/// [`CollisionLinks::cache_mut`]).
#[derive(Debug)]
pub struct LinkCache<'a> {
    link: &'a mut Link,
    swapped: bool,
}

impl LinkCache<'_> {
    /// Whether the caller's order is the reverse of the link's `(low, high)`.
    #[must_use]
    pub fn swapped(&self) -> bool {
        self.swapped
    }

    /// The pair cache itself, in the link's order `(low, high)`.
    pub fn pair_cache(&mut self) -> &mut PairCache {
        &mut self.link.cache
    }

    /// The last answer, in the caller's order.
    #[must_use]
    pub fn closest(&self) -> Option<ObjectClosest> {
        let c = self.link.closest?;
        Some(if self.swapped { turned(c) } else { c })
    }

    /// The distance between the caller's objects `a` (pieces `pieces_a` at `pose_a`) and `b`,
    /// warm-started from the link and stored in it; the answer is in the caller's order but
    /// for its witness, which stays in the link's. `None` when either has no piece.
    pub fn distance(
        &mut self,
        pieces_a: &[ConvexPiece],
        pose_a: &Affine3A,
        pieces_b: &[ConvexPiece],
        pose_b: &Affine3A,
    ) -> Option<ObjectClosest> {
        let (lo, lo_pose, hi, hi_pose) = if self.swapped {
            (pieces_b, pose_b, pieces_a, pose_a)
        } else {
            (pieces_a, pose_a, pieces_b, pose_b)
        };
        let found = object_distance(lo, lo_pose, hi, hi_pose, &mut self.link.cache);
        self.link.closest = found;
        self.link.poses = Some((*lo_pose, *hi_pose));
        self.closest()
    }
}
