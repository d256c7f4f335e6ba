//! Fuzzes the collaboration client's decoder: the bytes a Hocuspocus server (or anything
//! pretending to be one) sends. A session is authenticated first, then fed each input split
//! at its NUL bytes into several messages; every message is also fed whole with the document
//! name prepended, so the envelope's inner messages (sync steps, updates, awareness, auth,
//! acknowledgements) are reached. Fails on any panic that escapes the client; afterwards every
//! record the document holds must read, and every peer's presence must be valid.

#![no_main]

use libfuzzer_sys::fuzz_target;
use walkedit_collab::protocol::{Auth, Body, Frame};
use walkedit_collab::Session;

fuzz_target!(|data: &[u8]| {
    // The client catches the panics yrs raises on some malformed updates (and replaces its
    // document); libFuzzer's hook would abort on those caught panics, so it is silenced:
    // a panic that escapes the client still aborts the run.
    static QUIET: std::sync::Once = std::sync::Once::new();
    QUIET.call_once(|| std::panic::set_hook(Box::new(|_| {})));
    let mut session = Session::new("hall", "token", 7);
    let _ = session.on_open();
    let _ = session.receive(&Frame::new("hall", Body::Auth(Auth::Authenticated("read-write".into()))).encode());
    for part in data.split(|&b| b == 0) {
        let _ = session.receive(part);
        let mut framed = Vec::with_capacity(part.len() + 5);
        framed.extend_from_slice(&[4, b'h', b'a', b'l', b'l']);
        framed.extend_from_slice(part);
        let _ = session.receive(&framed);
    }
    let _ = session.take_remote_changes();
    let (records, _) = session.doc.records();
    for r in records {
        assert!(r.record.is_some_and(|o| o.pose.iter().all(|v| v.is_finite())));
    }
    for peer in session.peers() {
        assert!(peer.presence.is_valid());
    }
});
