//! WalkEdit's collaboration client (thesis §5.3: "multiple users located at their individual
//! workstations … interact in real time with one and the same building"), on an existing
//! engine rather than a server of our own: the building's objects live in a Yjs document
//! ([`yrs`]), synchronised through a Hocuspocus server (`server/`), with Yjs awareness for
//! presence.
//!
//! # Design
//! - [`protocol`]: Hocuspocus's message envelope, decoded without trusting a length.
//! - [`record`]: one object's record (`SharedObject`, from `walkedit-systems`) as a Yjs value,
//!   checked when read.
//! - [`document`]: the shared document — records by name, the scene's fingerprint.
//! - [`presence`]: each user's name, colour, eye and selection.
//! - [`session`]: the protocol state machine, bytes in and out, no network.
//! - [`connection`]: the WebSocket on its own thread, reconnecting with backoff.
//! - [`client`]: a session on a connection, pumped once a frame.
//!
//! The world side — which gestures become which changes, how a peer's change enters the
//! world — is the `shared_publish` and `shared_receive` systems of `walkedit-systems`. No
//! message from a peer names a file: a record names a class, an object and the names it rests
//! on, all looked up in the scene already loaded, so no peer can make a client read or write
//! a file.

pub mod client;
pub mod connection;
pub mod document;
pub mod presence;
pub mod protocol;
pub mod record;
pub mod session;

pub use client::Client;
pub use presence::{colour_of, Peer, Presence};
pub use session::{Session, Status};
