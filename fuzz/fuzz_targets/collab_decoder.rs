//! Fuzzes the collaboration client's own decoding, without the Yjs integration behind it: each
//! input, split at its NUL bytes, is read as a Hocuspocus message (`Frame::decode`), its
//! awareness payload as an awareness update (`session::read_awareness`), its update payload
//! decoded as a Yjs update (not integrated), and each part also as JSON turned into a record
//! (`record::from_any`). Fails on any panic (none may be caught here: these decoders are ours
//! or yrs's decoding, which must not panic in a build without debug assertions), and on a
//! record read with a non-finite placement or a name over the limit.

#![no_main]

use libfuzzer_sys::fuzz_target;
use walkedit_collab::protocol::{Body, Frame};
use walkedit_collab::record::{from_any, MAX_NAME};
use walkedit_collab::session::read_awareness;
use yrs::sync::SyncMessage;
use yrs::updates::decoder::Decode;

fuzz_target!(|data: &[u8]| {
    for part in data.split(|&b| b == 0) {
        if let Ok(frame) = Frame::decode(part) {
            match frame.body {
                Body::Awareness(bytes) => {
                    if let Ok(update) = read_awareness(&bytes) {
                        assert!(update.clients.keys().all(|c| c.get() < (1 << 53)));
                    }
                }
                Body::Sync(SyncMessage::Update(u) | SyncMessage::SyncStep2(u))
                | Body::SyncReply(SyncMessage::Update(u) | SyncMessage::SyncStep2(u)) => {
                    let _ = yrs::Update::decode_v1(&u);
                }
                _ => {}
            }
        }
        let text = String::from_utf8_lossy(part);
        if let Ok(any) = yrs::Any::from_json(&text) {
            if let Ok(change) = from_any("x", Some(&any)) {
                if let Some(record) = change.record {
                    assert!(record.pose.iter().all(|v| v.is_finite()));
                    assert!(record.class.len() <= MAX_NAME);
                    assert!(record.on.iter().all(|n| n.len() <= MAX_NAME));
                }
            }
        }
    }
});
