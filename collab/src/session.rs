//! [`Session`]: the client's side of the Hocuspocus protocol, with no network of its own —
//! bytes in, bytes out — so that it can be tested and fuzzed alone.
//!
//! On every open socket it sends its token; once the server says authenticated it sends its
//! state vector (sync step 1) and its presence. The server answers with what the client lacks
//! (step 2: the client is then *synced*) and its own state vector, which the client answers
//! with what the server lacks — the edits made while offline. Each gesture is one update; each
//! update and step 2 the client sends is acknowledged by one `SyncStatus`, so the client knows
//! when everything it sent has arrived ([`Session::unacked`]). A refused token ends the
//! session: the client closes and never retries.
//!
//! A message from the server that does not decode, is for another document, or carries a
//! malformed update, presence or record is rejected, logged ([`Session::take_log`]) and
//! otherwise ignored.

use std::collections::BTreeMap;

use walkedit_systems::frame::SharedChange;
use yrs::encoding::read::{Cursor, Read};
use yrs::sync::awareness::AwarenessUpdateEntry;
use yrs::sync::{Awareness, AwarenessUpdate, SyncMessage};
use yrs::updates::encoder::Encode;
use yrs::{ClientID, Doc};

use crate::document::SharedDoc;
use crate::presence::{Peer, Presence};
use crate::protocol::{Auth, Body, Frame};

/// Where the session stands, as the status line says it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Status {
    /// Connecting for the first time.
    Connecting,
    /// Authenticated and exchanging updates.
    Connected,
    /// The socket was lost; edits go on locally and merge when it is back.
    Reconnecting(String),
    /// The server refused us (a bad token, different scene files): no retry.
    Refused(String),
}

impl Status {
    /// The status line's word.
    #[must_use]
    pub fn word(&self) -> &'static str {
        match self {
            Self::Connecting => "connecting",
            Self::Connected => "connected",
            Self::Reconnecting(_) => "reconnecting",
            Self::Refused(_) => "offline",
        }
    }
}

/// The client's protocol state (see the module docs).
pub struct Session {
    doc_name: String,
    token: String,
    /// The shared document.
    pub doc: SharedDoc,
    awareness: Awareness,
    status: Status,
    synced: bool,
    ever_synced: bool,
    unacked: usize,
    log: Vec<String>,
    rejected: usize,
    /// The document was replaced after a poisoned update: ask for everything again.
    resync_pending: bool,
    /// How many documents were poisoned (and leaked).
    poisonings: usize,
}

/// How many poisoned documents a session survives before it gives up on the server (each is
/// leaked: see [`Session::receive`]).
const MAX_POISONINGS: usize = 8;

impl std::fmt::Debug for Session {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Session")
            .field("doc", &self.doc_name)
            .field("status", &self.status)
            .field("synced", &self.synced)
            .field("unacked", &self.unacked)
            .finish_non_exhaustive()
    }
}

impl Session {
    /// A session on document `doc_name` with `token`, as client `client_id`.
    #[must_use]
    pub fn new(doc_name: &str, token: &str, client_id: u64) -> Self {
        Self {
            doc_name: doc_name.to_owned(),
            token: token.to_owned(),
            doc: SharedDoc::new(client_id),
            awareness: Awareness::new(Doc::with_client_id(client_id)),
            status: Status::Connecting,
            synced: false,
            ever_synced: false,
            unacked: 0,
            log: Vec::new(),
            rejected: 0,
            resync_pending: false,
            poisonings: 0,
        }
    }

    /// The status.
    #[must_use]
    pub fn status(&self) -> &Status {
        &self.status
    }

    /// Whether the document has caught up with the server since the last open socket (or
    /// the last [`Self::resync`]).
    #[must_use]
    pub fn is_synced(&self) -> bool {
        self.synced
    }

    /// Whether the document was ever synced (the first sync decides seeding).
    #[must_use]
    pub fn ever_synced(&self) -> bool {
        self.ever_synced
    }

    /// How many of the updates sent on this socket the server has not acknowledged.
    #[must_use]
    pub fn unacked(&self) -> usize {
        self.unacked
    }

    /// How many messages were rejected as malformed.
    #[must_use]
    pub fn rejected(&self) -> usize {
        self.rejected
    }

    /// The log lines since the last call (rejected messages, status changes).
    pub fn take_log(&mut self) -> Vec<String> {
        std::mem::take(&mut self.log)
    }

    fn frame(&self, body: Body) -> Vec<u8> {
        Frame::new(&self.doc_name, body).encode()
    }

    /// A socket opened: the token goes first.
    pub fn on_open(&mut self) -> Vec<Vec<u8>> {
        if matches!(self.status, Status::Refused(_)) {
            return Vec::new();
        }
        self.synced = false;
        self.unacked = 0;
        vec![self.frame(Body::Auth(Auth::Token(self.token.clone())))]
    }

    /// The socket was lost.
    pub fn on_closed(&mut self, why: &str) {
        self.synced = false;
        self.unacked = 0;
        if !matches!(self.status, Status::Refused(_)) {
            if self.status == Status::Connected {
                self.log.push(format!("lost the server: {why}"));
            }
            self.status = Status::Reconnecting(why.to_owned());
        }
    }

    /// Refuses the session for good (the client closes the socket).
    pub fn refuse(&mut self, why: &str) {
        self.status = Status::Refused(why.to_owned());
        self.log.push(why.to_owned());
    }

    /// Asks the server again for what the document lacks (answered by a step 2, after which
    /// the session is synced again): how a headless client makes sure it caught up.
    pub fn resync(&mut self) -> Option<Vec<u8>> {
        if self.status != Status::Connected {
            return None;
        }
        self.synced = false;
        Some(self.frame(Body::Sync(SyncMessage::SyncStep1(self.doc.state_vector()))))
    }

    /// One message from the server; returns the replies to send.
    pub fn receive(&mut self, bytes: &[u8]) -> Vec<Vec<u8>> {
        match self.handle(bytes) {
            Ok(replies) => replies,
            Err(why) => {
                self.rejected += 1;
                self.log.push(format!(
                    "rejected a message of {} bytes: {why}",
                    bytes.len()
                ));
                Vec::new()
            }
        }
    }

    fn handle(&mut self, bytes: &[u8]) -> Result<Vec<Vec<u8>>, String> {
        if matches!(self.status, Status::Refused(_)) {
            return Ok(Vec::new());
        }
        let frame = Frame::decode(bytes).map_err(|e| e.to_string())?;
        if frame.doc != self.doc_name {
            return Err(format!("it is for document `{}`", frame.doc));
        }
        let authenticated = self.status == Status::Connected;
        match frame.body {
            Body::Auth(Auth::Authenticated(_)) => {
                self.status = Status::Connected;
                let mut out =
                    vec![self.frame(Body::Sync(SyncMessage::SyncStep1(self.doc.state_vector())))];
                out.extend(self.presence_frame());
                Ok(out)
            }
            Body::Auth(Auth::PermissionDenied(reason)) => {
                let reason = if reason.is_empty() {
                    "permission denied".to_owned()
                } else {
                    reason
                };
                self.refuse(&format!("the server refused the token: {reason}"));
                Ok(Vec::new())
            }
            Body::Auth(Auth::Token(_)) => Err("a token from the server".into()),
            // Nothing but authentication is believed before it.
            _ if !authenticated => Err("a message before authentication".into()),
            Body::Sync(m) | Body::SyncReply(m) => self.sync(m),
            Body::Awareness(update) => {
                let mut update = read_awareness(&update)?;
                let own = ClientID::new(self.doc.client_id());
                update.clients.remove(&own);
                self.awareness
                    .apply_update(update)
                    .map_err(|e| format!("bad awareness: {e}"))?;
                Ok(Vec::new())
            }
            Body::QueryAwareness => Ok(self.presence_frame().into_iter().collect()),
            Body::SyncStatus(applied) => {
                self.unacked = self.unacked.saturating_sub(1);
                if !applied {
                    self.log
                        .push("the server refused an update (read-only document)".into());
                }
                Ok(Vec::new())
            }
            Body::Stateless(_) => Ok(Vec::new()),
            Body::Close => {
                self.on_closed("the server closed the session");
                Ok(Vec::new())
            }
        }
    }

    fn sync(&mut self, message: SyncMessage) -> Result<Vec<Vec<u8>>, String> {
        match message {
            SyncMessage::SyncStep1(state) => {
                let update = self.doc.diff(&state);
                self.unacked += 1;
                Ok(vec![self.frame(Body::Sync(SyncMessage::SyncStep2(update)))])
            }
            SyncMessage::SyncStep2(update) => {
                self.apply(&update)?;
                self.synced = true;
                self.ever_synced = true;
                Ok(Vec::new())
            }
            SyncMessage::Update(update) => {
                self.apply(&update)?;
                Ok(Vec::new())
            }
        }
    }

    /// Applies a peer's update; when it poisoned the document, the document is replaced by an
    /// empty one under a new client id (a client id's clock must never restart) and a full
    /// sync is asked for: the error is returned after the request is queued.
    fn apply(&mut self, update: &[u8]) -> Result<(), String> {
        let result = self.doc.apply_remote(update);
        if self.doc.is_poisoned() {
            let id = self.doc.client_id();
            let fresh = (id.wrapping_mul(0x9e37_79b9) >> 7) % (1 << 32);
            let poisoned = std::mem::replace(&mut self.doc, SharedDoc::new(fresh.max(2)));
            // Dropping a document yrs left half-integrated walks its broken block lists and
            // corrupts the heap (the fuzzer saw `malloc(): invalid size`): it is leaked.
            std::mem::forget(poisoned);
            self.poisonings += 1;
            self.synced = false;
            if self.poisonings >= MAX_POISONINGS {
                self.refuse("the server keeps sending updates the document cannot apply");
            } else {
                self.resync_pending = true;
            }
        }
        result
    }

    /// The changes peers made since the last call (malformed records logged).
    pub fn take_remote_changes(&mut self) -> Vec<SharedChange> {
        let (changes, errors) = self.doc.take_remote_changes();
        for e in errors {
            self.rejected += 1;
            self.log.push(format!("rejected a peer's record: {e}"));
        }
        changes
    }

    /// Writes one gesture as one transaction; returns the message to send when connected
    /// (offline, the next sync carries it).
    pub fn gesture(&mut self, changes: &[SharedChange]) -> Option<Vec<u8>> {
        let update = self.doc.write(changes);
        self.send_update(update)
    }

    /// Seeds the empty document ([`SharedDoc::seed`]); returns the message to send.
    ///
    /// # Errors
    /// A seed that does not apply (it always should).
    pub fn seed(
        &mut self,
        files: &BTreeMap<String, String>,
        records: &[SharedChange],
    ) -> Result<Option<Vec<u8>>, String> {
        let update = self.doc.seed(files, records)?;
        Ok(self.send_update(update))
    }

    fn send_update(&mut self, update: Vec<u8>) -> Option<Vec<u8>> {
        if self.status != Status::Connected {
            return None;
        }
        self.unacked += 1;
        Some(self.frame(Body::Sync(SyncMessage::Update(update))))
    }

    /// Sets this user's presence; returns the message to send when connected.
    pub fn set_presence(&mut self, presence: &Presence) -> Option<Vec<u8>> {
        if self.awareness.set_local_state(presence).is_err() {
            return None;
        }
        self.presence_frame()
    }

    fn presence_frame(&self) -> Option<Vec<u8>> {
        if self.status != Status::Connected {
            return None;
        }
        let own = self.awareness.client_id();
        let update = self.awareness.update_with_clients([own]).ok()?;
        Some(self.frame(Body::Awareness(update.encode_v1())))
    }

    /// The other users present, by client id (malformed presences left out).
    #[must_use]
    pub fn peers(&self) -> Vec<Peer> {
        let own = self.awareness.client_id();
        let mut peers: Vec<Peer> = self
            .awareness
            .iter()
            .filter(|(id, _)| *id != own)
            .filter_map(|(id, state)| {
                let presence: Presence = serde_json::from_str(state.data.as_deref()?).ok()?;
                presence.is_valid().then_some(Peer {
                    client: id.get(),
                    presence,
                })
            })
            .collect();
        peers.sort_by_key(|p| p.client);
        peers
    }
}

/// The largest client id Yjs uses (53 bits, a JavaScript safe integer).
const MAX_CLIENT: u64 = (1 << 53) - 1;

/// The most users one awareness update may name.
const MAX_AWARENESS_CLIENTS: usize = 4096;

/// Reads an awareness update (a count, then each client's id, clock and JSON state), refusing
/// client ids over 53 bits and more than [`MAX_AWARENESS_CLIENTS`] entries.
pub fn read_awareness(bytes: &[u8]) -> Result<AwarenessUpdate, String> {
    let bad = |e: yrs::encoding::read::Error| format!("bad awareness: {e}");
    let mut cursor = Cursor::new(bytes);
    let count: u64 = cursor.read_var().map_err(bad)?;
    if count > MAX_AWARENESS_CLIENTS as u64 {
        return Err(format!("bad awareness: {count} clients"));
    }
    let mut update = AwarenessUpdate {
        clients: std::collections::HashMap::new(),
    };
    for _ in 0..count {
        let client: u64 = cursor.read_var().map_err(bad)?;
        let clock: u32 = cursor.read_var().map_err(bad)?;
        let json = cursor.read_string().map_err(bad)?;
        if client > MAX_CLIENT {
            return Err(format!("bad awareness: client id {client} is over 53 bits"));
        }
        update.clients.insert(
            ClientID::new(client),
            AwarenessUpdateEntry {
                clock,
                json: json.into(),
            },
        );
    }
    Ok(update)
}

#[cfg(test)]
mod tests {
    use super::*;
    use yrs::encoding::write::Write;

    fn authenticated() -> Session {
        let mut s = Session::new("hall", "t", 7);
        let _ = s.on_open();
        let _ = s.receive(
            &Frame::new("hall", Body::Auth(Auth::Authenticated("read-write".into()))).encode(),
        );
        assert_eq!(s.status(), &Status::Connected);
        s
    }

    #[test]
    fn an_awareness_naming_a_client_over_53_bits_is_rejected_not_a_crash() {
        let mut s = authenticated();
        let mut update = Vec::new();
        update.write_var(1u32);
        update.write_var(u64::MAX);
        update.write_var(1u32);
        update.write_string("{}");
        let replies = s.receive(&Frame::new("hall", Body::Awareness(update)).encode());
        assert!(replies.is_empty());
        assert_eq!(s.rejected(), 1);
        assert!(s.take_log()[0].contains("53 bits"));
    }

    #[test]
    fn nothing_but_authentication_is_believed_before_it_and_a_denial_ends_the_session() {
        let mut s = Session::new("hall", "t", 7);
        let _ = s.on_open();
        let _ = s.receive(&Frame::new("hall", Body::SyncStatus(true)).encode());
        assert_eq!(s.rejected(), 1);
        let _ = s.receive(
            &Frame::new(
                "hall",
                Body::Auth(Auth::PermissionDenied("permission-denied".into())),
            )
            .encode(),
        );
        assert!(matches!(s.status(), Status::Refused(why) if why.contains("refused the token")));
        assert!(
            s.on_open().is_empty(),
            "a refused session never sends its token again"
        );
    }

    #[test]
    fn a_step1_is_answered_with_what_the_server_lacks_and_counted_until_acknowledged() {
        let mut s = authenticated();
        let replies = s.receive(
            &Frame::new(
                "hall",
                Body::Sync(SyncMessage::SyncStep1(yrs::StateVector::default())),
            )
            .encode(),
        );
        assert_eq!(replies.len(), 1);
        assert!(matches!(
            Frame::decode(&replies[0]).map(|f| f.body),
            Ok(Body::Sync(SyncMessage::SyncStep2(_)))
        ));
        assert_eq!(s.unacked(), 1);
        let _ = s.receive(&Frame::new("hall", Body::SyncStatus(true)).encode());
        assert_eq!(s.unacked(), 0);
    }
}

#[cfg(test)]
mod hostile {
    use super::*;

    /// Feeds one fuzz input as the fuzz target does; returns the session.
    fn feed(input: &[u8]) -> Session {
        let mut s = Session::new("hall", "t", 7);
        let _ = s.on_open();
        let _ = s.receive(
            &Frame::new("hall", Body::Auth(Auth::Authenticated("read-write".into()))).encode(),
        );
        for part in input.split(|&b| b == 0) {
            let _ = s.receive(part);
            let mut framed = vec![4, b'h', b'a', b'l', b'l'];
            framed.extend_from_slice(part);
            let _ = s.receive(&framed);
        }
        s
    }

    #[test]
    fn every_committed_fuzz_seed_is_survived_and_leaves_a_working_session() {
        let dir =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../fuzz/corpus/collab_messages");
        let mut seeds: Vec<_> = std::fs::read_dir(&dir)
            .expect("the committed corpus")
            .filter_map(Result::ok)
            .map(|e| e.path())
            .filter(|p| {
                p.file_name()
                    .is_some_and(|n| n.to_string_lossy().starts_with("seed-"))
            })
            .collect();
        seeds.sort();
        assert!(seeds.len() >= 10, "{seeds:?}");
        for seed in seeds {
            let input = std::fs::read(&seed).expect("a seed");
            let mut s = feed(&input);
            assert!(
                !s.doc.is_poisoned(),
                "{}: a poisoned document is kept",
                seed.display()
            );
            let answer = s.receive(
                &Frame::new(
                    "hall",
                    Body::Sync(SyncMessage::SyncStep1(yrs::StateVector::default())),
                )
                .encode(),
            );
            // A session the input closed answers nothing until it is authenticated again.
            let expected = usize::from(s.status() == &Status::Connected);
            assert_eq!(
                answer.len(),
                expected,
                "{}: the session stops answering",
                seed.display()
            );
        }
    }
}
