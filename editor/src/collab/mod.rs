//! Several users in one building (`--join ws://HOST:PORT/DOC --user NAME [--token T]`): the
//! editor's side of the collaboration client ([`walkedit_collab`]).
//!
//! # Design
//! [`Collaboration`] sits between the network and the app's frames. Before a frame it pumps
//! the client and puts the peers' changes in the world's [`SharedSync`] inbox, which the
//! `shared_receive` system applies; after the frame it sends what `shared_publish` put in the
//! outbox, one Yjs transaction per committed gesture, and this user's presence.
//!
//! On the first sync it decides what the document is to this client:
//! - empty: the client seeds it with the scene as loaded — its fingerprint and every object,
//!   as `walkedit_collab::document::SharedDoc::seed` writes them, so that two clients seeding
//!   at once write the same seed;
//! - from other files: the client is refused, with the files that differ, and closes;
//! - the same building: its records enter the world (edits made before the first sync give
//!   way to the shared building).

pub mod fingerprint;

use std::collections::BTreeMap;
use std::time::Duration;

use walkedit_collab::{colour_of, Client, Peer, Presence, Status};
use walkedit_systems::frame::{
    find_all_links, shared_objects, CopyNames, PeerView, Peers, SharedChange, SharedSync,
};

use crate::app::App;

/// Where and as whom to join a shared building.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Join {
    /// `ws://HOST:PORT/DOC` or `wss://…`.
    pub url: String,
    /// The user's name (shown to the others).
    pub user: String,
    /// The token the server checks.
    pub token: Option<String>,
}

/// A client id for this connection: 32 bits (Yjs's), from the user, the process and the
/// clock, never zero.
fn client_id(user: &str) -> u32 {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let mut hasher = walkedit_ecs::StateHasher::default();
    hasher.write(user.as_bytes());
    hasher.write(&std::process::id().to_le_bytes());
    hasher.write(&nanos.to_le_bytes());
    let h = hasher.finish();
    let id = (h ^ (h >> 32)) as u32;
    // Never the seed's client id.
    id.max(2)
}

/// The editor joined to a shared building (see the module docs).
#[derive(Debug)]
pub struct Collaboration {
    client: Client,
    user: String,
    colour: [u8; 3],
    files: BTreeMap<String, String>,
    seed: Vec<SharedChange>,
    installed: bool,
    log: Vec<String>,
}

impl Collaboration {
    /// Starts joining (the socket opens in the background). The app's copy names are seeded
    /// by this client's id, so two users' copies never take one name.
    ///
    /// # Errors
    /// A malformed URL or user name.
    pub fn start(join: &Join, app: &mut App) -> Result<Self, String> {
        if join.user.is_empty() || join.user.len() > walkedit_collab::presence::MAX_USER {
            return Err(format!(
                "--user must name the user in 1 to {} bytes",
                walkedit_collab::presence::MAX_USER
            ));
        }
        let id = client_id(&join.user);
        // The scene as loaded, before any frame, every object's references found: what a
        // seed holds.
        find_all_links(app.world_mut());
        let seed = shared_objects(app.world())
            .into_iter()
            .map(|(_, name, record)| SharedChange::set(&name, record))
            .collect();
        let client = Client::join(
            &join.url,
            join.token.as_deref().unwrap_or(""),
            u64::from(id),
        )?;
        app.world_mut()
            .insert_resource(CopyNames::new(0x5eed_0000_0000 ^ u64::from(id)));
        Ok(Self {
            client,
            user: join.user.clone(),
            colour: colour_of(&join.user),
            files: fingerprint::fingerprint(app.db()),
            seed,
            installed: false,
            log: Vec::new(),
        })
    }

    /// Before a frame: handles what arrived; on the first sync decides seeding (see the
    /// module docs); queues the peers' changes for `shared_receive`.
    ///
    /// # Errors
    /// The server refused this client (a bad token), or its scene's files differ from the
    /// shared building's: the message says which.
    pub fn before_frame(&mut self, app: &mut App) -> Result<(), String> {
        let changes = self.client.pump();
        self.log.extend(self.client.session.take_log());
        if let Status::Refused(why) = self.client.status() {
            return Err(why.clone());
        }
        if !self.installed {
            if self.client.session.ever_synced() {
                // The records already hold what the first sync brought.
                self.install(app)?;
            }
            return Ok(());
        }
        if !changes.is_empty() {
            app.world_mut()
                .resource_mut::<SharedSync>()
                .inbox
                .extend(changes);
        }
        Ok(())
    }

    fn install(&mut self, app: &mut App) -> Result<(), String> {
        let doc = &self.client.session.doc;
        if doc.is_empty() {
            self.client.seed(&self.files, &self.seed)?;
            self.log
                .push("the shared building was empty: seeded it from this scene".into());
        }
        let doc = &self.client.session.doc;
        if let Some(theirs) = doc.files() {
            let differ = walkedit_collab::document::fingerprint_differences(&self.files, &theirs);
            if !differ.is_empty() {
                let why = format!(
                    "this scene's files differ from the shared building's: {}",
                    differ.join("; ")
                );
                self.client.refuse(&why);
                return Err(why);
            }
        }
        let (records, errors) = doc.records();
        for e in errors {
            self.log.push(format!("rejected a peer's record: {e}"));
        }
        let sync = SharedSync {
            inbox: records,
            ..SharedSync::default()
        };
        app.world_mut().insert_resource(sync);
        self.installed = true;
        Ok(())
    }

    /// After a frame: sends each gesture committed (one transaction each) and this user's
    /// presence; `busy` marks a headless client still playing its session.
    pub fn after_frame(&mut self, app: &mut App, busy: bool) {
        if self.installed {
            let sync = app.world_mut().resource_mut::<SharedSync>();
            let outbox = std::mem::take(&mut sync.outbox);
            let warnings = std::mem::take(&mut sync.warnings);
            self.log.extend(warnings);
            for gesture in outbox {
                self.client.gesture(&gesture);
            }
        }
        let pose = app.pose();
        let objects = app.objects();
        let selection = app
            .selected_rows()
            .into_iter()
            .filter_map(|row| objects.entity(row).map(|e| objects.name(e).to_owned()))
            .collect();
        self.client.set_presence(Presence {
            user: self.user.clone(),
            colour: self.colour,
            eye: pose.eye.to_array(),
            yaw: pose.yaw_deg,
            selection,
            busy,
        });
    }

    /// The log lines since the last call (rejected messages, lost connections, seeding).
    pub fn take_log(&mut self) -> Vec<String> {
        std::mem::take(&mut self.log)
    }

    /// The status.
    #[must_use]
    pub fn status(&self) -> &Status {
        self.client.status()
    }

    /// The status line: the status, the document, how many others are in it.
    #[must_use]
    pub fn status_line(&self) -> String {
        let others = self.peers().len();
        format!(
            "{} to {} as {} · {} other{}",
            self.status().word(),
            self.client.url().doc,
            self.user,
            others,
            if others == 1 { "" } else { "s" }
        )
    }

    /// The other users present.
    #[must_use]
    pub fn peers(&self) -> Vec<Peer> {
        self.client.peers()
    }

    /// This user's name.
    #[must_use]
    pub fn user(&self) -> &str {
        &self.user
    }

    /// Whether the first sync has happened and the shared building is in the world.
    #[must_use]
    pub fn is_installed(&self) -> bool {
        self.installed
    }

    /// Whether everything sent is acknowledged and the document caught up.
    #[must_use]
    pub fn is_settled(&self) -> bool {
        self.client.is_settled()
    }

    /// How long since a peer's change last arrived.
    #[must_use]
    pub fn quiet_for(&self) -> Duration {
        self.client.quiet_for()
    }

    /// Waits at most `timeout` for the server (a headless client between frames).
    pub fn wait(&mut self, timeout: Duration) {
        self.client.wait(timeout);
    }

    /// Asks the server for anything not yet received.
    pub fn resync(&mut self) {
        self.client.resync();
    }
}

/// Puts the peers' presences in the app's [`Peers`] resource, for the frame's overlays, the
/// window's name labels and the minimap.
pub fn show_peers(collab: &Collaboration, app: &mut App) {
    let peers = collab
        .peers()
        .into_iter()
        .map(|p| PeerView {
            user: p.presence.user,
            colour: p.presence.colour,
            eye: glam::Vec3::from_array(p.presence.eye),
            yaw_deg: p.presence.yaw,
            selection: p.presence.selection,
        })
        .collect();
    app.world_mut().insert_resource(Peers(peers));
}
