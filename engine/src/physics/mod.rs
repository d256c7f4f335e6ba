//! The physical database: convex pieces and mass properties of every class (thesis §4.2).
//!
//! The pseudo-static simulation of the thesis needs, for every object class, a shape that
//! collision detection can work on quickly — a union of convex pieces — and the mass
//! properties that the simulation's forces act through. Both are built once at load, in the
//! class's local coordinates, and carried by [`crate::database::Class`].
//!
//! [`convex`] is the piece type shared with the distance ([`gjk`]) and time-of-impact
//! ([`advance`]) code; [`hull`] builds a piece from points; [`decompose`] splits a class into
//! pieces; [`mass`] integrates volume, centre of mass and inertia; [`pieces`] puts them
//! together per class (its polyobject) and decides the fallbacks. [`contact`] finds the
//! contact points around the closest features, [`pgs`] solves the frictionless contact forces
//! and [`settle`] runs the pseudo-static simulation loop on them.

pub mod advance;
pub mod contact;
pub mod convex;
pub mod decompose;
pub mod gjk;
pub mod hull;
pub mod mass;
pub mod pgs;
pub mod pieces;
pub mod settle;
pub mod structure;
pub mod sweep;
