//! `walkedit replay SCENE SESSION [--state OUT.json] [--frames DIR] [--every N] [--hashes
//! OUT.txt]`: runs a recorded session headless and deterministically (DESIGN §13).
//!
//! The session is read and checked first — a malformed one, or one naming an unknown event or
//! command, fails before the scene is loaded or any frame runs, with its file, line and column
//! and exit status 2. Then the scene is loaded and the app ([`crate::app::App`]) runs the
//! session's frames one fixed step each, exactly as the window would. After every frame the
//! state hash (the hash of [`StateDoc`]: every object's pose and name, the avatar and the
//! selection) goes to `--hashes`; every `--every`th frame is rendered offscreen into
//! `--frames DIR/frame-NNNNNN.png`; after the last frame the state goes to `--state`. Outputs
//! are written atomically and never over the scene or the session file; nothing is written
//! when the input is bad.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

use walkedit_engine::database::{load_generated, load_path};
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::progress::Silent;
use walkedit_engine::render::{write_png, GpuContext, OffscreenRenderer};

use crate::app::App;
use crate::atomic_write::refuse_input;
use crate::collab::{Collaboration, Join};
use crate::session::hashes::{self, FrameHash};
use crate::session::state::{state_hash_stowed, state_stowed, AvatarState, StateDoc, WarningState};
use crate::session::Session;

/// What `replay` loads.
#[derive(Clone, Debug)]
pub enum Source {
    /// A scene file on disk.
    File(PathBuf),
    /// A preset generated in memory with a seed.
    Preset(Preset, u64),
}

/// The replay's inputs and outputs.
#[derive(Clone, Debug)]
pub struct Replay {
    /// The scene.
    pub scene: Source,
    /// The session file.
    pub session: PathBuf,
    /// Where to write the state after the last frame.
    pub state: Option<PathBuf>,
    /// Run-time plug-ins to load besides the scene's own `plugin` statements.
    pub plugins: Vec<PathBuf>,
    /// Where to write frames as PNGs.
    pub frames: Option<PathBuf>,
    /// Write every this many frames (frames 1, 1 + N, 1 + 2N, ...).
    pub every: u32,
    /// Where to write the state hash of every frame.
    pub hashes: Option<PathBuf>,
    /// A shared building to join as a headless client.
    pub join: Option<Join>,
    /// With `join`: how many other users to wait for before playing.
    pub peers: usize,
}

/// How long a joined replay waits for its first sync, its peers, and at the end for everyone
/// to finish and converge.
const JOIN_PATIENCE: Duration = Duration::from_secs(120);

/// How long a joined replay must hear nothing from its peers, at the end, before it makes
/// sure it caught up.
const QUIET: Duration = Duration::from_millis(300);

/// The avatar as the state writes it.
fn avatar_of(app: &App) -> AvatarState {
    let pose = app.pose();
    AvatarState {
        eye: pose.eye,
        mode: pose.mode,
    }
}

/// The state after `app`'s last frame, with the checks' warnings.
#[must_use]
pub fn state_now(app: &App) -> StateDoc {
    let (objects, links, stowed) = (app.objects(), app.links(), app.stowed());
    let mut doc = state_stowed(
        &objects,
        app.frame_number(),
        avatar_of(app),
        &app.selected_rows(),
        &|object| {
            links
                .entity(object)
                .map_or_else(Vec::new, |e| links.names(e))
        },
        &|object| stowed.exists(object).then(|| stowed.is_stowed(object)),
    );
    doc.warnings = app
        .warnings()
        .all()
        .iter()
        .map(|w| WarningState {
            object: w.object.clone(),
            message: w.message.clone(),
        })
        .collect();
    doc
}

/// The hash of [`state_now`] without building the document (after every frame).
#[must_use]
pub fn state_hash_now(app: &App) -> u64 {
    let (objects, links, stowed) = (app.objects(), app.links(), app.stowed());
    state_hash_stowed(
        &objects,
        avatar_of(app),
        &app.selected_rows(),
        &|object| {
            links
                .entity(object)
                .map_or_else(Vec::new, |e| links.names(e))
        },
        &|object| stowed.exists(object).then(|| stowed.is_stowed(object)),
    )
}

/// Plays the replay (see the module docs) and returns what it leaves, or why it failed.
///
/// # Errors
/// Bad input (status 2), no Vulkan driver for `--frames`, or a joined replay that cannot
/// converge (status 1).
pub fn play(replay: &Replay) -> Result<Played, Failure> {
    let session = match Session::load(&replay.session) {
        Ok(session) => session,
        Err(e) => return Err(failure(2, &e)),
    };
    let mut inputs: Vec<&Path> = vec![&replay.session];
    if let Source::File(path) = &replay.scene {
        inputs.push(path);
    }
    for output in [&replay.state, &replay.hashes].into_iter().flatten() {
        if let Err(e) = refuse_input(output, &inputs) {
            return Err(failure(2, &e));
        }
    }
    if replay.every == 0 {
        return Err(failure(2, &"--every must be at least 1"));
    }
    let loaded = match &replay.scene {
        Source::File(path) => load_path(path, &mut Silent),
        Source::Preset(preset, seed) => load_generated(&generate(*preset, *seed), &mut Silent),
    };
    let db = match loaded {
        Ok((db, _)) => db,
        Err(e) => return Err(failure(2, &e)),
    };
    for w in &db.warnings {
        eprintln!("warning: {w}");
    }
    if let Some(dir) = &replay.frames {
        if let Err(e) = std::fs::create_dir_all(dir) {
            return Err(failure(2, &format!("cannot create {}: {e}", dir.display())));
        }
    }
    let ctx = match replay.frames.as_ref().map(|_| GpuContext::from_env()) {
        None => None,
        Some(Ok(ctx)) => Some(ctx),
        Some(Err(e)) => return Err(failure(1, &e)),
    };
    let (width, height) = session.viewport;
    let mut app = match App::builder(db, session.viewport, session.camera)
        .bundled_plugins()
        .scene_plugins(&replay.plugins)
        .and_then(crate::app::AppBuilder::build)
    {
        Ok(app) => app,
        Err(e) => return Err(failure(2, &e)),
    };
    let mut renderer = match &ctx {
        None => None,
        Some(ctx) => match OffscreenRenderer::new(ctx, app.db()) {
            Ok(renderer) => Some(renderer),
            Err(e) => return Err(failure(1, &e)),
        },
    };
    let mut collab = match &replay.join {
        None => None,
        Some(join) => match Collaboration::start(join, &mut app)
            .and_then(|c| joined(c, &mut app, replay.peers))
        {
            Ok(c) => Some(c),
            Err(e) => return Err(failure(2, &e)),
        },
    };
    let mut frame_hashes = Vec::new();
    let mut saver = crate::save::Saver::default();
    for (index, events) in session.frames_expanded().enumerate() {
        let started = Instant::now();
        if let Some(c) = collab.as_mut() {
            if let Err(e) = c.before_frame(&mut app) {
                return Err(failure(2, &e));
            }
        }
        app.step(events);
        if let Some(c) = collab.as_mut() {
            c.after_frame(&mut app, true);
            say(c);
            // A joined replay runs in real time, so that its gestures meet its peers'.
            let frame = Duration::from_secs_f32(walkedit_systems::frame::FRAME_SECONDS);
            while started.elapsed() < frame {
                c.wait(frame.saturating_sub(started.elapsed()));
            }
        }
        if events
            .iter()
            .any(|e| matches!(e, crate::input::Event::Command(c) if c == "save"))
        {
            // `save` writes the edits back into the scene's files, as Ctrl+S does.
            saver
                .options
                .new_classes
                .clone_from(&app.loaded_classes().0);
            match saver.save_world(app.world()) {
                Ok(line) => eprintln!("walkedit: frame {}: {line}", app.frame_number()),
                Err(line) => eprintln!("walkedit: frame {}: save: {line}", app.frame_number()),
            }
        }
        let frame = app.frame_number();
        if replay.hashes.is_some() {
            frame_hashes.push(FrameHash {
                frame,
                hash: state_hash_now(&app),
            });
        }
        if let (Some(renderer), Some(dir)) = (renderer.as_mut(), &replay.frames) {
            if index % replay.every as usize == 0 {
                // Classes loaded at run time (knapsack.load) get their meshes first.
                if let Err(e) = renderer.learn_classes(app.db()) {
                    return Err(failure(1, &e));
                }
                // An edited structure gets its new meshes.
                if let Err(e) = renderer.sync_structure(app.db()) {
                    return Err(failure(1, &e));
                }
                let image = match renderer.render_frame(
                    app.db(),
                    &app.objects(),
                    &app.camera(),
                    width,
                    height,
                    &app.frame_input(),
                ) {
                    Ok(image) => image,
                    Err(e) => return Err(failure(1, &e)),
                };
                let path = dir.join(format!("frame-{frame:06}.png"));
                if let Err(e) = write_png(&path, &image) {
                    return Err(failure(2, &format!("cannot write {}: {e}", path.display())));
                }
            }
        }
    }
    drop(renderer);
    if let Some(c) = collab.as_mut() {
        if let Err(e) = converge(c, &mut app) {
            return Err(failure(1, &e));
        }
    }
    let mut state = state_now(&app);
    if let Some(c) = &collab {
        state.shared_hash = Some(state.shared_hash());
        state.peers = c
            .peers()
            .into_iter()
            .map(|p| crate::session::state::PeerState {
                user: p.presence.user,
                eye: glam::Vec3::from_array(p.presence.eye),
            })
            .collect();
    }
    Ok(Played {
        app,
        state,
        frame_hashes,
    })
}

/// What a replay leaves: the app after its last frame, its state, and every frame's hash
/// (when `--hashes` asked for them).
pub struct Played {
    /// The app.
    pub app: App,
    /// The state after the last frame (with `shared_hash` and `peers` when joined).
    pub state: StateDoc,
    /// The hash after every frame.
    pub frame_hashes: Vec<FrameHash>,
}

/// Why a replay failed: the exit status (2 bad input, 1 the machine or the server) and the
/// message.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Failure(pub u8, pub String);

/// A [`Failure`] with `status`.
fn failure(status: u8, error: &dyn std::fmt::Display) -> Failure {
    Failure(status, error.to_string())
}

/// Runs the replay: exit 0 on success, 2 on bad input (session, scene, output paths), 1 when
/// the machine cannot render the asked-for frames (no Vulkan driver, a device error) or a
/// joined replay cannot converge.
#[must_use]
pub fn run(replay: &Replay) -> ExitCode {
    let Played {
        mut app,
        state,
        frame_hashes,
    } = match play(replay) {
        Ok(played) => played,
        Err(Failure(status, e)) => return fail(status, &e),
    };
    if let Some(path) = &replay.hashes {
        if let Err(e) = hashes::save(path, &frame_hashes) {
            return fail(2, &format!("cannot write {}: {e}", path.display()));
        }
    }
    if let Some(path) = &replay.state {
        if let Err(e) = state.save(path) {
            return fail(2, &format!("cannot write {}: {e}", path.display()));
        }
    }
    println!(
        "replayed {} frames; state hash {:016x}",
        app.frame_number(),
        state.hash
    );
    // The state names what was stowed; then the session ends and destroys it.
    app.end_session();
    ExitCode::SUCCESS
}

/// Prints the collaboration's log lines.
fn say(c: &mut Collaboration) {
    for line in c.take_log() {
        eprintln!("walkedit: shared: {line}");
    }
}

/// Waits until the shared building is in the world and `peers` other users are present;
/// frames run meanwhile (without events), so the first sync enters the world.
fn joined(mut c: Collaboration, app: &mut App, peers: usize) -> Result<Collaboration, String> {
    let start = Instant::now();
    loop {
        c.before_frame(app)?;
        if c.is_installed() {
            app.step(&[]);
            c.after_frame(app, true);
        }
        say(&mut c);
        if c.is_installed() && c.is_settled() && c.peers().len() >= peers {
            return Ok(c);
        }
        if start.elapsed() > JOIN_PATIENCE {
            return Err(format!(
                "could not join {} within {} s ({}; {} of {peers} peers present)",
                c.status_line(),
                JOIN_PATIENCE.as_secs(),
                c.status().word(),
                c.peers().len()
            ));
        }
        c.wait(Duration::from_millis(5));
    }
}

/// After the session: runs frames until everything sent is acknowledged, no peer is still
/// playing, the peers have been quiet for [`QUIET`] and a last sync brought nothing new.
fn converge(c: &mut Collaboration, app: &mut App) -> Result<(), String> {
    let start = Instant::now();
    let mut check: Option<Instant> = None;
    loop {
        c.before_frame(app)?;
        app.step(&[]);
        c.after_frame(app, false);
        say(c);
        let busy = c.peers().iter().any(|p| p.presence.busy);
        match check {
            None => {
                if c.is_settled() && !busy && c.quiet_for() >= QUIET {
                    c.resync();
                    check = Some(Instant::now());
                }
            }
            Some(at) => {
                if c.is_settled() {
                    let pending = !app
                        .world()
                        .resource::<walkedit_systems::frame::SharedSync>()
                        .inbox
                        .is_empty();
                    // Nothing arrived since the last sync was asked for: caught up.
                    if !busy && !pending && c.quiet_for() >= at.elapsed() {
                        return Ok(());
                    }
                    check = None;
                }
            }
        }
        if start.elapsed() > JOIN_PATIENCE {
            return Err(format!(
                "the shared building did not settle within {} s ({})",
                JOIN_PATIENCE.as_secs(),
                c.status_line()
            ));
        }
        c.wait(Duration::from_millis(5));
    }
}

/// Prints `error` and returns `status`.
fn fail(status: u8, error: &dyn std::fmt::Display) -> ExitCode {
    eprintln!("walkedit: {error}");
    ExitCode::from(status)
}
