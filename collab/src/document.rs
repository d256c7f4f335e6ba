//! [`SharedDoc`]: the building's shared Yjs document. Its root map `objects` holds one record
//! per object by name ([`crate::record`]); its root map `scene` holds `files`, the fingerprint
//! of the scene's files (path → content hash), which every client compares with its own.
//!
//! Local gestures are written in transactions with the origin [`LOCAL`]; the keys that other
//! transactions (remote updates) change are collected by an observer and read back as
//! [`SharedChange`]s.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::sync::{Arc, Mutex};

use walkedit_systems::frame::SharedChange;
use yrs::updates::decoder::Decode;
use yrs::{Any, Doc, Map, MapRef, Observable, Origin, Out, ReadTxn, StateVector, Transact, Update};

use crate::record::{from_any, to_any};

/// The origin of this client's own transactions.
pub const LOCAL: &str = "walkedit-local";

/// The Yjs client id every seed is written as. Real clients' ids are never it.
pub const SEED_CLIENT: u64 = 1;

/// The shared document (see the module docs).
pub struct SharedDoc {
    doc: Doc,
    objects: MapRef,
    scene: MapRef,
    /// Keys of `objects` changed by remote transactions since last taken.
    remote: Arc<Mutex<BTreeSet<String>>>,
    /// yrs panicked while applying an update: the document may be half-changed, and is not
    /// to be trusted again.
    poisoned: bool,
}

impl std::fmt::Debug for SharedDoc {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SharedDoc")
            .field("client", &self.client_id())
            .finish_non_exhaustive()
    }
}

impl SharedDoc {
    /// An empty document for client `client_id` (unique per connection of a user).
    #[must_use]
    pub fn new(client_id: u64) -> Self {
        let doc = Doc::with_client_id(client_id);
        let objects = doc.get_or_insert_map("objects");
        let scene = doc.get_or_insert_map("scene");
        let remote: Arc<Mutex<BTreeSet<String>>> = Arc::default();
        let seen = Arc::clone(&remote);
        let local = Origin::from(LOCAL);
        objects.observe("walkedit", move |txn, event| {
            if txn.origin() == Some(&local) {
                return;
            }
            if let Ok(mut keys) = seen.lock() {
                keys.extend(event.keys(txn).keys().map(|k| k.to_string()));
            }
        });
        Self {
            doc,
            objects,
            scene,
            remote,
            poisoned: false,
        }
    }

    /// Whether yrs panicked applying an update (see [`Self::apply_remote`]).
    #[must_use]
    pub fn is_poisoned(&self) -> bool {
        self.poisoned
    }

    /// This client's id in the document.
    #[must_use]
    pub fn client_id(&self) -> u64 {
        self.doc.client_id().get()
    }

    /// The document's state vector (what it has seen of every client).
    #[must_use]
    pub fn state_vector(&self) -> StateVector {
        self.doc.transact().state_vector()
    }

    /// What the document has that a peer at `state` lacks, as an update.
    #[must_use]
    pub fn diff(&self, state: &StateVector) -> Vec<u8> {
        self.doc.transact().encode_diff_v1(state)
    }

    /// Applies a peer's update.
    ///
    /// # Errors
    /// An update that does not decode or apply. A malformed update must not take the editor
    /// down, and yrs 0.28.2 panics on some (an index out of bounds in `apply_delete`, found by
    /// the fuzzer): the panic is caught, and the document is then poisoned
    /// ([`Self::is_poisoned`]) — the session replaces it with a fresh one synced from the
    /// server.
    pub fn apply_remote(&mut self, update: &[u8]) -> Result<(), String> {
        let update = crate::protocol::guarded(|| Update::decode_v1(update))
            .map_err(|e| format!("bad update: {e}"))?;
        let doc = &self.doc;
        let applied = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            // A transaction dropped while yrs unwinds commits, and its commit panics again on
            // the half-applied state: a panic in a panic aborts. So the transaction is only
            // dropped (committed) when the apply returned; after a panic it is leaked with
            // the poisoned document.
            let mut txn = std::mem::ManuallyDrop::new(doc.transact_mut());
            let result = txn.apply_update(update);
            drop(std::mem::ManuallyDrop::into_inner(txn));
            result
        }));
        match applied {
            Ok(result) => result.map_err(|e| format!("bad update: {e}")),
            Err(_) => {
                self.poisoned = true;
                Err("the update made yrs panic; the document is synced again".to_owned())
            }
        }
    }

    /// The records peers changed since the last call, as changes (a removed key reads as a
    /// removal), and the records that were malformed, with why.
    pub fn take_remote_changes(&mut self) -> (Vec<SharedChange>, Vec<String>) {
        let keys = self
            .remote
            .lock()
            .map(|mut k| std::mem::take(&mut *k))
            .unwrap_or_default();
        let txn = self.doc.transact();
        let mut changes = Vec::new();
        let mut errors = Vec::new();
        for key in keys {
            let value = any_of(self.objects.get(&txn, &key));
            match from_any(&key, value.as_ref()) {
                Ok(change) => changes.push(change),
                Err(e) => errors.push(e),
            }
        }
        (changes, errors)
    }

    /// Every record of the document, as changes (in name order), and the malformed ones.
    #[must_use]
    pub fn records(&self) -> (Vec<SharedChange>, Vec<String>) {
        let txn = self.doc.transact();
        let mut entries: Vec<(String, Option<Any>)> = self
            .objects
            .iter(&txn)
            .map(|(k, v)| (k.to_owned(), any_of(Some(v))))
            .collect();
        entries.sort_by(|a, b| a.0.cmp(&b.0));
        let mut changes = Vec::new();
        let mut errors = Vec::new();
        for (key, value) in entries {
            match from_any(&key, value.as_ref()) {
                Ok(change) if change.record.is_some() => changes.push(change),
                Ok(_) => {}
                Err(e) => errors.push(e),
            }
        }
        (changes, errors)
    }

    /// How many records the document holds.
    #[must_use]
    pub fn len(&self) -> usize {
        self.objects.len(&self.doc.transact()) as usize
    }

    /// Whether the document holds no record and no fingerprint (no client seeded it yet).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0 && self.files().is_none()
    }

    /// Writes one gesture's changes in one transaction and returns its update.
    pub fn write(&mut self, changes: &[SharedChange]) -> Vec<u8> {
        let mut txn = self.doc.transact_mut_with(LOCAL);
        for change in changes {
            match to_any(change) {
                Some(value) => {
                    self.objects.insert(&mut txn, change.name.as_str(), value);
                }
                None => {
                    self.objects.remove(&mut txn, &change.name);
                }
            }
        }
        txn.encode_update_v1()
    }

    /// Seeds an empty document with the scene as loaded: its fingerprint, then `records` in
    /// name order, written as [`SEED_CLIENT`] and returned as the update to send.
    ///
    /// Two clients that find the document empty at once both seed it; because a seed is a
    /// function of the scene alone and is always written by the same client id in the same
    /// order, both seeds are the same Yjs items, which merge as one — neither overwrites an
    /// edit the other made after its own seed.
    pub fn seed(
        &mut self,
        files: &BTreeMap<String, String>,
        records: &[SharedChange],
    ) -> Result<Vec<u8>, String> {
        let seed = Doc::with_client_id(SEED_CLIENT);
        let scene = seed.get_or_insert_map("scene");
        let objects = seed.get_or_insert_map("objects");
        {
            let mut txn = seed.transact_mut();
            let map: HashMap<String, Any> = files
                .iter()
                .map(|(k, v)| (k.clone(), Any::from(v.as_str())))
                .collect();
            scene.insert(&mut txn, "files", Any::Map(Arc::new(map)));
            let mut sorted: Vec<&SharedChange> = records.iter().collect();
            sorted.sort_by(|a, b| a.name.cmp(&b.name));
            for change in sorted {
                if let Some(value) = to_any(change) {
                    objects.insert(&mut txn, change.name.as_str(), value);
                }
            }
        }
        let update = seed
            .transact()
            .encode_state_as_update_v1(&StateVector::default());
        let decoded = Update::decode_v1(&update).map_err(|e| format!("bad seed: {e}"))?;
        self.doc
            .transact_mut_with(LOCAL)
            .apply_update(decoded)
            .map_err(|e| format!("bad seed: {e}"))?;
        Ok(update)
    }

    /// The scene fingerprint the document holds (path → content hash).
    #[must_use]
    pub fn files(&self) -> Option<BTreeMap<String, String>> {
        let txn = self.doc.transact();
        let Some(Out::Any(Any::Map(map))) = self.scene.get(&txn, "files") else {
            return None;
        };
        Some(
            map.iter()
                .filter_map(|(k, v)| match v {
                    Any::String(s) => Some((k.clone(), s.to_string())),
                    _ => None,
                })
                .collect(),
        )
    }
}

/// A plain value of the map (records are `Any` maps; anything else is malformed).
fn any_of(out: Option<Out>) -> Option<Any> {
    match out? {
        Out::Any(any) => Some(any),
        _ => Some(Any::Undefined),
    }
}

/// How the scene fingerprints `ours` and `theirs` differ, one line per file; empty when they
/// are the same.
#[must_use]
pub fn fingerprint_differences(
    ours: &BTreeMap<String, String>,
    theirs: &BTreeMap<String, String>,
) -> Vec<String> {
    let mut out = Vec::new();
    for (path, hash) in theirs {
        match ours.get(path) {
            None => out.push(format!("{path}: missing here")),
            Some(h) if h != hash => out.push(format!("{path}: differs")),
            Some(_) => {}
        }
    }
    for path in ours.keys().filter(|p| !theirs.contains_key(*p)) {
        out.push(format!("{path}: not in the shared building"));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use walkedit_systems::frame::{Presence, SharedObject};

    fn cup(x: f32) -> SharedChange {
        SharedChange::set(
            "cup1",
            SharedObject {
                class: "cup".into(),
                on: vec!["desk1".into()],
                pose: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, x, 0.0, 0.75],
                presence: Presence::Placed,
                behavior: None,
                joints: Vec::new(),
            },
        )
    }

    #[test]
    fn a_gesture_reaches_a_peer_as_one_change_and_not_its_author() {
        let mut a = SharedDoc::new(1);
        let mut b = SharedDoc::new(2);
        let update = a.write(&[cup(0.5)]);
        assert!(
            a.take_remote_changes().0.is_empty(),
            "own writes are not remote"
        );
        b.apply_remote(&update).expect("applies");
        let (changes, errors) = b.take_remote_changes();
        assert!(errors.is_empty());
        assert_eq!(changes, vec![cup(0.5)]);
        assert_eq!(b.records().0, vec![cup(0.5)]);
    }

    #[test]
    fn concurrent_sets_of_one_record_converge() {
        let mut a = SharedDoc::new(1);
        let mut b = SharedDoc::new(2);
        let ua = a.write(&[cup(0.1)]);
        let ub = b.write(&[cup(0.9)]);
        a.apply_remote(&ub).expect("applies");
        b.apply_remote(&ua).expect("applies");
        assert_eq!(a.records().0, b.records().0);
    }

    #[test]
    fn two_seeds_merge_as_one_and_keep_an_edit_made_after_either() {
        let files: BTreeMap<String, String> = [("a.walk".to_owned(), "1".to_owned())].into();
        let mut a = SharedDoc::new(11);
        let mut b = SharedDoc::new(12);
        let seed_a = a.seed(&files, &[cup(0.0)]).expect("seeds");
        let seed_b = b.seed(&files, &[cup(0.0)]).expect("seeds");
        let moved = a.write(&[cup(0.5)]);
        b.apply_remote(&moved).expect("applies");
        b.apply_remote(&seed_a).expect("applies");
        a.apply_remote(&seed_b).expect("applies");
        assert_eq!(a.records().0, vec![cup(0.5)]);
        assert_eq!(b.records().0, vec![cup(0.5)]);
        assert_eq!(a.files(), Some(files));
    }

    #[test]
    fn garbage_updates_are_errors() {
        let mut a = SharedDoc::new(1);
        assert!(a.apply_remote(&[0xff, 0xff, 0xff]).is_err());
        assert!(a.apply_remote(&[]).is_err());
    }

    #[test]
    fn fingerprints_name_the_files_that_differ() {
        let ours: BTreeMap<String, String> = [("a.walk", "1"), ("b.obj", "2")]
            .map(|(k, v)| (k.into(), v.into()))
            .into();
        let theirs: BTreeMap<String, String> = [("a.walk", "1"), ("b.obj", "3"), ("c.obj", "4")]
            .map(|(k, v)| (k.into(), v.into()))
            .into();
        assert_eq!(
            fingerprint_differences(&ours, &theirs),
            vec![
                "b.obj: differs".to_owned(),
                "c.obj: missing here".to_owned()
            ]
        );
        assert!(fingerprint_differences(&ours, &ours).is_empty());
    }
}
