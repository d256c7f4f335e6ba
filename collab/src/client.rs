//! [`Client`]: a [`Session`] on a live [`Connection`]. The editor calls [`Client::pump`] once a
//! frame (it never blocks), hands it each committed gesture, and reads the peers' changes and
//! presences from it; a headless client waits on [`Client::wait`] between frames.

use std::time::{Duration, Instant};

use walkedit_systems::frame::SharedChange;

use crate::connection::{Connection, Event, ServerUrl};
use crate::presence::{Peer, Presence};
use crate::session::{Session, Status};

/// How often the presence is sent again when nothing changed (Yjs awareness forgets a peer
/// after 30 s of silence).
const PRESENCE_REFRESH: Duration = Duration::from_secs(10);

/// A client joined to a shared document (see the module docs).
#[derive(Debug)]
pub struct Client {
    url: ServerUrl,
    /// The protocol state.
    pub session: Session,
    connection: Option<Connection>,
    presence: Option<Presence>,
    presence_sent: Option<Instant>,
    last_remote: Instant,
}

impl Client {
    /// Starts joining `url` (`ws://HOST:PORT/DOC`) with `token`, as client `client_id`.
    ///
    /// # Errors
    /// A malformed URL.
    pub fn join(url: &str, token: &str, client_id: u64) -> Result<Self, String> {
        let url = ServerUrl::parse(url)?;
        let connection = Connection::open(&url, client_id);
        Ok(Self {
            session: Session::new(&url.doc, token, client_id),
            url,
            connection: Some(connection),
            presence: None,
            presence_sent: None,
            last_remote: Instant::now(),
        })
    }

    /// The server's address and document.
    #[must_use]
    pub fn url(&self) -> &ServerUrl {
        &self.url
    }

    /// The status.
    #[must_use]
    pub fn status(&self) -> &Status {
        self.session.status()
    }

    /// Handles what arrived and sends the replies; returns the peers' changes since the last
    /// call.
    pub fn pump(&mut self) -> Vec<SharedChange> {
        let events = self
            .connection
            .as_ref()
            .map(Connection::poll)
            .unwrap_or_default();
        for event in events {
            self.handle(event);
        }
        self.refresh_presence();
        let changes = self.session.take_remote_changes();
        if !changes.is_empty() {
            self.last_remote = Instant::now();
        }
        changes
    }

    /// Waits at most `timeout` for something to arrive and handles it (a headless client's
    /// idle wait).
    pub fn wait(&mut self, timeout: Duration) {
        if let Some(event) = self.connection.as_ref().and_then(|c| c.wait(timeout)) {
            self.handle(event);
        }
    }

    fn handle(&mut self, event: Event) {
        let replies = match event {
            Event::Open => self.session.on_open(),
            Event::Message(bytes) => self.session.receive(&bytes),
            Event::Closed(why) => {
                self.session.on_closed(&why);
                Vec::new()
            }
        };
        self.send_all(replies);
        if matches!(self.session.status(), Status::Refused(_)) {
            // Refused for good: close the socket and never retry.
            self.connection = None;
        }
    }

    fn send_all(&self, messages: impl IntoIterator<Item = Vec<u8>>) {
        if let Some(c) = &self.connection {
            for m in messages {
                c.send(m);
            }
        }
    }

    /// Sends one committed gesture as one transaction.
    pub fn gesture(&mut self, changes: &[SharedChange]) {
        let message = self.session.gesture(changes);
        self.send_all(message);
    }

    /// Seeds the empty document with the scene as loaded (see
    /// [`crate::document::SharedDoc::seed`]).
    ///
    /// # Errors
    /// A seed that does not apply.
    pub fn seed(
        &mut self,
        files: &std::collections::BTreeMap<String, String>,
        records: &[SharedChange],
    ) -> Result<(), String> {
        let message = self.session.seed(files, records)?;
        self.send_all(message);
        Ok(())
    }

    /// Sets this user's presence (sent when it changed, and every ten seconds).
    pub fn set_presence(&mut self, presence: Presence) {
        if self.presence.as_ref() == Some(&presence) {
            return;
        }
        self.presence = Some(presence);
        self.presence_sent = None;
        self.refresh_presence();
    }

    fn refresh_presence(&mut self) {
        let due = self
            .presence_sent
            .is_none_or(|at| at.elapsed() >= PRESENCE_REFRESH);
        if !due || self.session.status() != &Status::Connected {
            return;
        }
        if let Some(p) = self.presence.clone() {
            let message = self.session.set_presence(&p);
            if message.is_some() {
                self.presence_sent = Some(Instant::now());
            }
            self.send_all(message);
        }
    }

    /// Asks the server for anything the document still lacks (see [`Session::resync`]).
    pub fn resync(&mut self) {
        let message = self.session.resync();
        self.send_all(message);
    }

    /// Refuses the session for good, with why (different scene files), and closes it.
    pub fn refuse(&mut self, why: &str) {
        self.session.refuse(why);
        self.connection = None;
    }

    /// The other users present.
    #[must_use]
    pub fn peers(&self) -> Vec<Peer> {
        self.session.peers()
    }

    /// Whether the client is connected, caught up, and has everything it sent acknowledged.
    #[must_use]
    pub fn is_settled(&self) -> bool {
        self.session.status() == &Status::Connected
            && self.session.is_synced()
            && self.session.unacked() == 0
    }

    /// How long since a peer's change last arrived.
    #[must_use]
    pub fn quiet_for(&self) -> Duration {
        self.last_remote.elapsed()
    }
}
