//! Hocuspocus's message envelope: every WebSocket message is the document's name (a
//! varString), the message type (a varUint) and its payload. Only the inner y-sync messages
//! (step 1, step 2, update) come from `yrs`; the envelope and the authentication messages are
//! Hocuspocus's own (yrs's `Message::Auth` uses y-websocket's codes, which read Hocuspocus's
//! permission-denied as granted).
//!
//! Decoding never panics and never trusts a length: a message longer than [`MAX_MESSAGE`],
//! truncated, or of an unknown type is a [`ProtocolError`].

use yrs::encoding::read::{Cursor, Read};
use yrs::encoding::write::Write;
use yrs::sync::SyncMessage;
use yrs::updates::decoder::Decode;
use yrs::updates::encoder::Encode;

/// The largest message accepted from the server (bytes): a whole `hall` document is about a
/// megabyte.
pub const MAX_MESSAGE: usize = 16 << 20;

/// Message types of the envelope.
mod kind {
    pub const SYNC: u8 = 0;
    pub const AWARENESS: u8 = 1;
    pub const AUTH: u8 = 2;
    pub const QUERY_AWARENESS: u8 = 3;
    pub const SYNC_REPLY: u8 = 4;
    pub const STATELESS: u8 = 5;
    pub const CLOSE: u8 = 7;
    pub const SYNC_STATUS: u8 = 8;
}

/// Authentication sub-types.
mod auth {
    pub const TOKEN: u8 = 0;
    pub const PERMISSION_DENIED: u8 = 1;
    pub const AUTHENTICATED: u8 = 2;
}

/// An authentication message.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Auth {
    /// The client's token.
    Token(String),
    /// The server refused the token, with its reason.
    PermissionDenied(String),
    /// The server accepted it, with the scope (`read-write` or `readonly`).
    Authenticated(String),
}

/// What a message carries.
#[derive(Clone, Debug, PartialEq)]
pub enum Body {
    /// A y-sync message (step 1, step 2 or an update).
    Sync(SyncMessage),
    /// A y-sync message answering one of ours (the server's step 1 after our step 1).
    SyncReply(SyncMessage),
    /// An awareness update (encoded y-protocols awareness).
    Awareness(Vec<u8>),
    /// Authentication.
    Auth(Auth),
    /// A request for everyone's awareness.
    QueryAwareness,
    /// An application message outside the document.
    Stateless(String),
    /// The connection is being closed.
    Close,
    /// The server applied (`true`) or refused (`false`, read-only) one of our updates.
    SyncStatus(bool),
}

/// One message of the envelope.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// The document's name.
    pub doc: String,
    /// What it carries.
    pub body: Body,
}

/// Why a message could not be read.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ProtocolError {
    /// Longer than [`MAX_MESSAGE`].
    #[error("message of {0} bytes is over the {MAX_MESSAGE}-byte limit")]
    TooLarge(usize),
    /// Truncated or malformed.
    #[error("malformed message: {0}")]
    Malformed(String),
    /// An unknown message or sub-message type.
    #[error("unknown message type {0}")]
    UnknownType(u64),
}

/// Runs a `yrs` decoder on a peer's bytes. yrs debug-asserts that a client id fits 53 bits
/// (`ClientID::new`), and a peer may send any number, so a debug build would panic on it:
/// such a panic is this message's error, never the editor's crash.
pub fn guarded<T>(
    decode: impl FnOnce() -> Result<T, yrs::encoding::read::Error>,
) -> Result<T, ProtocolError> {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(decode)) {
        Ok(result) => result.map_err(ProtocolError::from),
        Err(_) => Err(ProtocolError::Malformed(
            "a client id over 53 bits, or another value yrs refuses".into(),
        )),
    }
}

impl From<yrs::encoding::read::Error> for ProtocolError {
    fn from(e: yrs::encoding::read::Error) -> Self {
        Self::Malformed(e.to_string())
    }
}

impl Frame {
    /// A message for document `doc`.
    #[must_use]
    pub fn new(doc: &str, body: Body) -> Self {
        Self {
            doc: doc.to_owned(),
            body,
        }
    }

    /// The message's bytes.
    #[must_use]
    pub fn encode(&self) -> Vec<u8> {
        let mut out = Vec::new();
        out.write_string(&self.doc);
        match &self.body {
            Body::Sync(m) | Body::SyncReply(m) => {
                out.write_var(if matches!(self.body, Body::Sync(_)) {
                    kind::SYNC
                } else {
                    kind::SYNC_REPLY
                });
                out.extend_from_slice(&m.encode_v1());
            }
            Body::Awareness(update) => {
                out.write_var(kind::AWARENESS);
                out.write_buf(update);
            }
            Body::Auth(a) => {
                out.write_var(kind::AUTH);
                let (sub, text) = match a {
                    Auth::Token(t) => (auth::TOKEN, t),
                    Auth::PermissionDenied(t) => (auth::PERMISSION_DENIED, t),
                    Auth::Authenticated(t) => (auth::AUTHENTICATED, t),
                };
                out.write_var(sub);
                out.write_string(text);
            }
            Body::QueryAwareness => out.write_var(kind::QUERY_AWARENESS),
            Body::Stateless(text) => {
                out.write_var(kind::STATELESS);
                out.write_string(text);
            }
            Body::Close => out.write_var(kind::CLOSE),
            Body::SyncStatus(ok) => {
                out.write_var(kind::SYNC_STATUS);
                out.write_var(u8::from(*ok));
            }
        }
        out
    }

    /// Reads a message.
    ///
    /// # Errors
    /// A message over [`MAX_MESSAGE`], truncated, malformed or of an unknown type.
    pub fn decode(bytes: &[u8]) -> Result<Self, ProtocolError> {
        if bytes.len() > MAX_MESSAGE {
            return Err(ProtocolError::TooLarge(bytes.len()));
        }
        let mut cursor = Cursor::new(bytes);
        let doc = cursor.read_string()?.to_owned();
        let kind: u64 = cursor.read_var()?;
        let rest = &bytes[cursor.next..];
        let body = match u8::try_from(kind).unwrap_or(u8::MAX) {
            kind::SYNC => Body::Sync(guarded(|| SyncMessage::decode_v1(rest))?),
            kind::SYNC_REPLY => Body::SyncReply(guarded(|| SyncMessage::decode_v1(rest))?),
            kind::AWARENESS => Body::Awareness(cursor.read_buf()?.to_vec()),
            kind::AUTH => {
                let sub: u64 = cursor.read_var()?;
                let text = cursor.read_string()?.to_owned();
                Body::Auth(match u8::try_from(sub).unwrap_or(u8::MAX) {
                    auth::TOKEN => Auth::Token(text),
                    auth::PERMISSION_DENIED => Auth::PermissionDenied(text),
                    auth::AUTHENTICATED => Auth::Authenticated(text),
                    _ => return Err(ProtocolError::UnknownType(sub)),
                })
            }
            kind::QUERY_AWARENESS => Body::QueryAwareness,
            kind::STATELESS => Body::Stateless(cursor.read_string()?.to_owned()),
            kind::CLOSE => Body::Close,
            kind::SYNC_STATUS => Body::SyncStatus(cursor.read_var::<u64>()? != 0),
            _ => return Err(ProtocolError::UnknownType(kind)),
        };
        Ok(Self { doc, body })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use yrs::StateVector;

    #[test]
    fn every_message_reads_back_as_written() {
        let frames = [
            Body::Sync(SyncMessage::SyncStep1(StateVector::default())),
            Body::SyncReply(SyncMessage::SyncStep2(vec![0, 0])),
            Body::Sync(SyncMessage::Update(vec![1, 2, 3])),
            Body::Awareness(vec![9, 8]),
            Body::Auth(Auth::Token("t".into())),
            Body::Auth(Auth::PermissionDenied("no".into())),
            Body::Auth(Auth::Authenticated("read-write".into())),
            Body::QueryAwareness,
            Body::Stateless("hi".into()),
            Body::Close,
            Body::SyncStatus(true),
            Body::SyncStatus(false),
        ];
        for body in frames {
            let frame = Frame::new("hall", body);
            assert_eq!(Frame::decode(&frame.encode()), Ok(frame));
        }
    }

    #[test]
    fn truncated_and_unknown_messages_are_errors() {
        let bytes = Frame::new("hall", Body::Auth(Auth::Token("secret".into()))).encode();
        for end in 0..bytes.len() {
            assert!(
                Frame::decode(&bytes[..end]).is_err(),
                "prefix of {end} bytes"
            );
        }
        let mut unknown = Vec::new();
        unknown.write_string("hall");
        unknown.write_var(42u8);
        assert_eq!(Frame::decode(&unknown), Err(ProtocolError::UnknownType(42)));
        assert!(matches!(
            Frame::decode(&vec![0; MAX_MESSAGE + 1]),
            Err(ProtocolError::TooLarge(_))
        ));
    }
}
