//! `walkedit [SCENE] [--exit-after N] [--record FILE]`: the editor window (DESIGN §13).
//!
//! # Design
//! One code path with the headless replay: the window turns winit's events into
//! [`crate::input::Event`]s ([`keys`]), collects them for the next app frame and runs
//! [`App::step`] on a fixed 1/64 s clock ([`clock`]); the shortcuts and the egui menus
//! ([`ui`]) send [`Event::Command`]s by their stable names. `--record FILE` pushes every
//! frame's events into a [`Session`], so `walkedit replay SCENE FILE` reaches the same state
//! hash that the window prints on exit. A session has one viewport (the window's first
//! size): a run resized while recording picks with the new size, which the session does not
//! say, so its replay may differ from the point of the resize on.
//!
//! Input: egui sees every winit event first; while it wants the pointer (a menu under the
//! cursor) mouse buttons do not reach the app, so clicking a menu selects nothing. Modifier
//! changes become `Key("Shift"|"Alt"|"Ctrl")` events; W/A/S/D and the arrows send one `Key`
//! per frame while held; dragging with the right button held looks around (`Walk` turns).
//!
//! Drawing: a [`WindowRenderer`] presents the app's [`App::frame_input`] through the scene
//! renderer, with egui over it, at the window's current inner size (zero while minimised:
//! nothing is drawn). Ownership: the context outlives the [`Editor`], whose renderers are
//! dropped first (the scene renderer, then the window renderer, then the window).

pub mod behavior_panel;
pub mod clock;
pub mod collect;
pub mod journal;
pub mod keys;
pub mod knapsack_panel;
pub mod minimap;
pub mod options_window;
pub mod plugins_panel;
pub mod start;
pub mod transform_dialog;
pub mod ui;
#[cfg(test)]
mod ui_harness;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Instant;

use raw_window_handle::HasDisplayHandle;
use walkedit_ecs::Entity;
use walkedit_engine::database::{load_generated, load_path, Loaded};
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::progress::Silent;
use walkedit_engine::render::{
    write_png, EguiFrame, FrameStats, FrameStatus, GpuContext, GpuOptions, OffscreenRenderer,
    PresentMode, WindowRenderer,
};
use walkedit_engine::visibility::VisibilityStats;
use walkedit_systems::components::Name;
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::{ElementState, MouseButton, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::PhysicalKey;
use winit::window::{Window, WindowId};

use crate::app::App;
use crate::input::{Button, Event};
use crate::session::Session;
use clock::StepClock;
use collect::Collector;
use ui::UiState;

/// The window's first inner size.
pub const START_SIZE: (u32, u32) = (1280, 720);

/// What `walkedit` without a subcommand was asked for.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// The scene file; the embedded `hall` when `None`.
    pub scene: Option<PathBuf>,
    /// Quit after this many app frames.
    pub exit_after: Option<u64>,
    /// Record every frame's events into this session file (saved on exit).
    pub record: Option<PathBuf>,
    /// Run-time plug-ins to load besides the scene's own and the user's plug-in folder's.
    pub plugins: Vec<PathBuf>,
    /// A shared building to join.
    pub join: Option<crate::collab::Join>,
}

/// How many app frames pass between two looks at the run-time plug-ins' files (half a second).
const RELOAD_EVERY: u64 = 32;

/// The message line for what a look at the plug-ins' files did (`None`: nothing changed).
fn reload_message(reloads: &[crate::app::Reload]) -> Option<String> {
    use crate::app::Reload;
    let texts: Vec<String> = reloads
        .iter()
        .map(|r| match r {
            Reload::Reloaded(file) => format!("reloaded {}", file.display()),
            Reload::Failed(file, why) => {
                format!(
                    "{} not reloaded (the old version runs): {why}",
                    file.display()
                )
            }
        })
        .collect();
    (!texts.is_empty()).then(|| texts.join("; "))
}

/// The last error of a plug-in whose calls failed since `seen` (each plug-in's failures when
/// last looked, updated), if one did.
fn new_plugin_error(app: &App, seen: &mut Vec<u64>) -> Option<String> {
    let plugins = &app.script_plugins().0;
    seen.resize(plugins.len(), 0);
    let mut newest = None;
    for (plugin, seen) in plugins.iter().zip(seen.iter_mut()) {
        if plugin.host.failures() > *seen {
            let status = plugin.host.status();
            *seen = status.failures;
            newest = status.last_error.or(newest);
        }
    }
    newest
}

/// Commands the window itself carries out (besides sending them to the app).
const WINDOW_COMMANDS: &[&str] = &[
    "quit",
    "help",
    "screenshot",
    "edit.options",
    "edit.transform",
    "file.open",
    "file.write_script",
    "file.load_script",
    "file.recover",
    "file.discard_journal",
    "save",
];

/// Commands the app carries out.
fn app_implements(name: &str) -> bool {
    name.starts_with("view.")
        || name.starts_with("option.")
        || name.starts_with("selection.")
        || name.starts_with("behavior.")
        || name.starts_with("knapsack.")
        || name.starts_with("structure.")
        || name == "undo"
        || name == "redo"
        || name == "delete"
}

/// Runs the window: exit 0 when closed or after `--exit-after` frames, 2 on a bad scene or
/// record path, 1 without a display or a Vulkan device.
#[must_use]
pub fn run(options: &Options) -> ExitCode {
    let loaded = match &options.scene {
        Some(path) => load_path(path, &mut Silent),
        None => load_generated(&generate(Preset::Hall, 1), &mut Silent),
    };
    let db = match loaded {
        Ok((db, _)) => db,
        Err(e) => return fail(2, &e),
    };
    for w in &db.warnings {
        eprintln!("warning: {w}");
    }
    if let Some(join) = &options.join {
        // A malformed address is bad input, said before any window opens.
        if let Err(e) = walkedit_collab::connection::ServerUrl::parse(&join.url) {
            return fail(2, &e);
        }
    }
    if let Some(record) = &options.record {
        let inputs: Vec<&Path> = options.scene.iter().map(PathBuf::as_path).collect();
        if let Err(e) = crate::atomic_write::refuse_input(record, &inputs) {
            return fail(2, &e);
        }
    }
    let no_display = "walkedit: no display to open the window on (DISPLAY and WAYLAND_DISPLAY \
                      are unset or the X server cannot be reached); without one, \
                      `walkedit replay SCENE SESSION` runs a recorded session and `walkedit \
                      render SCENE --eye X,Y,Z --out FILE.png` draws a view";
    let unset = |name: &str| std::env::var_os(name).is_none_or(|v| v.is_empty());
    if unset("DISPLAY") && unset("WAYLAND_DISPLAY") {
        // Say first whether the driver would work, so a missing driver is named too.
        if let Err(e) = GpuContext::from_env() {
            return fail(1, &e);
        }
        eprintln!("{no_display}");
        return ExitCode::from(1);
    }
    let event_loop = match EventLoop::new() {
        Ok(event_loop) => event_loop,
        Err(e) => {
            eprintln!("{no_display} ({e})");
            return ExitCode::from(1);
        }
    };
    let display = match event_loop.display_handle() {
        Ok(handle) => handle.as_raw(),
        Err(e) => {
            eprintln!("{no_display} ({e})");
            return ExitCode::from(1);
        }
    };
    let ctx = match GpuContext::with_presentation(&GpuOptions::from_env(), display) {
        Ok(ctx) => ctx,
        // A missing driver also lacks the surface extensions: name the driver first.
        Err(e) => return fail(1, &GpuContext::from_env().err().map_or(e, |driver| driver)),
    };
    println!(
        "WalkEdit {}: Vulkan device `{}` ({})",
        env!("CARGO_PKG_VERSION"),
        ctx.device_name(),
        ctx.device_type()
    );
    let mut editor = Editor::new(&ctx, db, options);
    if let Err(e) = event_loop.run_app(&mut editor) {
        editor
            .error
            .get_or_insert(format!("the event loop failed: {e}"));
    }
    let status = editor.finish(options);
    drop(editor);
    let errors = ctx.validation_errors();
    drop(ctx);
    if errors > 0 {
        eprintln!("walkedit: {errors} Vulkan validation errors (printed above)");
        return ExitCode::from(1);
    }
    status
}

/// Prints `error` and returns `status`.
fn fail(status: u8, error: &dyn std::fmt::Display) -> ExitCode {
    eprintln!("walkedit: {error}");
    ExitCode::from(status)
}

/// The running editor: the app, its window, renderers and egui, the input being collected.
struct Editor<'c> {
    ctx: &'c GpuContext,
    /// The scene until the window exists and the app is made on it.
    db: Option<Loaded>,
    app: Option<App>,
    start: crate::input::CameraPose,
    session: Option<Session>,
    exit_after: Option<u64>,
    /// Whether to record a session.
    record: bool,
    /// The `--plugin` files.
    plugins: Vec<PathBuf>,
    /// How many calls of each plug-in had failed when the message line last looked.
    plugin_failures: Vec<u64>,
    // Drop order: the scene renderer, the window renderer, egui's state, the window.
    scene: Option<OffscreenRenderer<'c>>,
    renderer: Option<WindowRenderer<'c>>,
    egui_state: Option<egui_winit::State>,
    window: Option<Arc<Window>>,
    egui_ctx: egui::Context,
    ui: UiState,
    /// The input collected for the next app frame.
    input: Collector,
    clock: StepClock,
    last_tick: Option<Instant>,
    /// Wall milliseconds of each presented frame (egui run, drawn, presented).
    frame_ms: Vec<f64>,
    last_stats: FrameStats,
    screenshot: bool,
    /// What the saves so far wrote into the scene files (`save`, Ctrl+S).
    saver: crate::save::Saver,
    error: Option<String>,
    quit: bool,
    /// The scene file (`None`: the embedded building): scripts and the journal sit beside it.
    scene_path: Option<PathBuf>,
    /// The journal of this session's unsaved gestures.
    journal: journal::Journal,
    /// A journal an unfinished session left: its text, offered for recovery.
    recovery: Option<String>,
    /// The shared building to join (`--join`), until the app is made.
    join: Option<crate::collab::Join>,
    /// The shared building joined.
    collab: Option<crate::collab::Collaboration>,
}

impl<'c> Editor<'c> {
    fn new(ctx: &'c GpuContext, db: Loaded, options: &Options) -> Self {
        let start = start::start_pose(&db);
        Self {
            ctx,
            db: Some(db),
            app: None,
            start,
            session: None,
            exit_after: options.exit_after,
            record: options.record.is_some(),
            plugins: options.plugins.clone(),
            plugin_failures: Vec::new(),
            scene: None,
            renderer: None,
            egui_state: None,
            window: None,
            egui_ctx: egui::Context::default(),
            ui: UiState::default(),
            input: Collector::default(),
            clock: StepClock::default(),
            last_tick: None,
            frame_ms: Vec::new(),
            last_stats: FrameStats::default(),
            screenshot: false,
            saver: crate::save::Saver::default(),
            error: None,
            quit: false,
            scene_path: options.scene.clone(),
            journal: journal::Journal::new(journal::journal_path(options.scene.as_deref())),
            recovery: None,
            join: options.join.clone(),
            collab: None,
        }
    }

    /// Opens the window, makes the app at its size and the renderers.
    fn open(&mut self, event_loop: &ActiveEventLoop, record: bool) -> Result<(), String> {
        let attributes = Window::default_attributes()
            .with_title("WalkEdit")
            .with_inner_size(PhysicalSize::new(START_SIZE.0, START_SIZE.1));
        let window = Arc::new(
            event_loop
                .create_window(attributes)
                .map_err(|e| format!("cannot open a window: {e}"))?,
        );
        let inner = window.inner_size();
        let viewport = (inner.width.max(1), inner.height.max(1));
        let db = self.db.take().ok_or("the scene was already taken")?;
        let user = crate::app::user_plugin_dir()
            .map(|dir| crate::app::plugins_in(&dir))
            .unwrap_or_default();
        let files = crate::app::plugin_files(&db, &self.plugins, &user);
        let app = App::builder(db, viewport, self.start)
            .bundled_plugins()
            .script_plugins(&files)?
            .build()?;
        self.scene = Some(
            OffscreenRenderer::new(self.ctx, app.db())
                .map_err(|e| format!("cannot make the scene renderer: {e}"))?,
        );
        self.renderer = Some(
            WindowRenderer::new(
                self.ctx,
                window.clone(),
                [inner.width, inner.height],
                PresentMode::Fifo,
            )
            .map_err(|e| format!("cannot make the window renderer: {e}"))?,
        );
        self.egui_state = Some(egui_winit::State::new(
            self.egui_ctx.clone(),
            egui::ViewportId::ROOT,
            &*window,
            Some(window.scale_factor() as f32),
            None,
            None,
        ));
        if record {
            self.session = Some(Session::new(viewport, self.start));
        }
        if let Some((text, chunks)) = journal::left_behind(self.journal.path()) {
            self.ui.recovery = Some(format!(
                "An unfinished session left {chunks} unsaved gestures in {}.",
                self.journal.path().display()
            ));
            self.recovery = Some(text);
        }
        let mut app = app;
        if let Some(join) = &self.join {
            self.collab = Some(crate::collab::Collaboration::start(join, &mut app)?);
        }
        self.app = Some(app);
        self.window = Some(window);
        Ok(())
    }

    /// The window's share of the script and journal commands.
    fn script_command(&mut self, name: &str) {
        let Some(app) = self.app.as_mut() else {
            return;
        };
        let script = journal::script_path(self.scene_path.as_deref());
        let message = match name {
            "file.write_script" => journal::write_script(app, &script),
            "file.load_script" => journal::load_script(app, &script),
            "file.recover" => {
                self.ui.recovery = None;
                match self.recovery.take() {
                    Some(text) => {
                        let file = self.journal.path().display().to_string();
                        match app.redo_script(&text, &file) {
                            Ok(chunks) => format!("recovered {chunks} gestures"),
                            Err(e) => format!("cannot recover: {e}"),
                        }
                    }
                    None => "nothing to recover".to_owned(),
                }
            }
            "file.discard_journal" => {
                self.ui.recovery = None;
                self.recovery = None;
                match self.journal.remove() {
                    Ok(()) => "discarded the unsaved gestures of the last session".to_owned(),
                    Err(e) => format!("cannot remove {}: {e}", self.journal.path().display()),
                }
            }
            _ => return,
        };
        self.ui.message = message;
    }

    /// Sends a command to the app and carries out the window's share of it.
    fn command(&mut self, name: &str) {
        self.input.push(Event::Command(name.to_owned()));
        self.ui.window_command(name);
        match name {
            "quit" => self.quit = true,
            "screenshot" => self.screenshot = true,
            "file.open" => {
                self.ui.message =
                    "file.open: not yet (pass the scene on the command line)".to_owned()
            }
            "file.write_script" | "file.load_script" | "file.recover" | "file.discard_journal" => {
                self.script_command(name);
            }
            "save" => self.save(),
            _ => {}
        }
        if !app_implements(name) && !WINDOW_COMMANDS.contains(&name) {
            self.ui.message = format!("{name}: not built yet (accepted and ignored)");
        }
    }

    /// Writes the edits back into the scene files ([`crate::save`]) and shows what it did.
    fn save(&mut self) {
        let Some(app) = self.app.as_ref() else {
            return;
        };
        // Stowed objects (deleted, or in the knapsack) and undone copies are not written.
        self.saver
            .options
            .new_classes
            .clone_from(&app.loaded_classes().0);
        self.ui.message = match self.saver.save_world(app.world()) {
            Ok(line) => match self.journal.saved(app) {
                Ok(()) => line,
                Err(e) => format!(
                    "{line}; cannot update {}: {e}",
                    self.journal.path().display()
                ),
            },
            Err(line) => line,
        };
    }

    /// A key press or release from winit.
    fn key(&mut self, code: PhysicalKey, state: ElementState, repeat: bool) {
        let PhysicalKey::Code(code) = code else {
            return;
        };
        let Some(name) = keys::key_name(code) else {
            return;
        };
        if let Some(command) = self.input.key(name, state == ElementState::Pressed, repeat) {
            self.command(command);
        }
    }

    /// A mouse button from winit; a press egui wants does not reach the app.
    fn button(&mut self, button: MouseButton, state: ElementState) {
        let button = match button {
            MouseButton::Left => Button::Left,
            MouseButton::Middle => Button::Middle,
            MouseButton::Right => Button::Right,
            _ => return,
        };
        let to_egui =
            self.egui_ctx.egui_wants_pointer_input() || self.egui_ctx.is_pointer_over_egui();
        self.input
            .button(button, state == ElementState::Pressed, to_egui);
    }

    /// Runs the app frames that are due; true when `--exit-after` is reached.
    fn run_due_frames(&mut self) -> bool {
        let now = Instant::now();
        let elapsed = self
            .last_tick
            .map_or(crate::app::FRAME_SECONDS.into(), |t| {
                now.duration_since(t).as_secs_f64()
            });
        self.last_tick = Some(now);
        let steps = self.clock.advance(elapsed);
        let Some(app) = self.app.as_mut() else {
            return false;
        };
        if self.exit_after.is_some_and(|n| app.frame_number() >= n) {
            return true;
        }
        for _ in 0..steps {
            let events = self.input.take_frame();
            if let Some(collab) = self.collab.as_mut() {
                if let Err(e) = collab.before_frame(app) {
                    self.error = Some(e);
                    return true;
                }
            }
            app.step(&events);
            if let Some(collab) = self.collab.as_mut() {
                collab.after_frame(app, false);
                for line in collab.take_log() {
                    eprintln!("walkedit: shared: {line}");
                    self.ui.message = line;
                }
                crate::collab::show_peers(collab, app);
            }
            if let Some(session) = self.session.as_mut() {
                session.push_frame(events);
            }
            if app.frame_number() % RELOAD_EVERY == 0 {
                if let Some(message) = reload_message(&app.reload_changed_plugins()) {
                    self.ui.message = message;
                }
            }
            if let Some(error) = new_plugin_error(app, &mut self.plugin_failures) {
                self.ui.message = format!("plug-in error (skipped): {error}");
            }
            if self.exit_after.is_some_and(|n| app.frame_number() >= n) {
                return true;
            }
        }
        if steps > 0 && self.recovery.is_none() {
            // Not while a journal waits for recovery: it would be overwritten.
            if let Err(e) = self.journal.sync(app) {
                self.ui.message = format!("cannot write {}: {e}", self.journal.path().display());
            }
        }
        false
    }

    /// The status line for the app's last frame.
    fn status_line(&self, app: &App) -> String {
        let objects = app.objects();
        let name = |o: Entity| {
            Some(objects.name(o))
                .filter(|n| !n.is_empty())
                .unwrap_or("?")
        };
        let structure = app
            .world()
            .resource::<walkedit_systems::frame::StructureEdit>();
        let hover = app
            .world()
            .resource::<walkedit_systems::frame::Hover>()
            .0
            .or(structure.hover)
            .map_or("nothing".to_owned(), |o| name(o).to_owned());
        let selection = app.selection();
        let selected =
            if let Some(piece) = structure.selected.filter(|_| selection.objects.is_empty()) {
                ui::structure_status(name(piece), structure.dragging())
            } else if selection.objects.is_empty() {
                "none".to_owned()
            } else {
                let names: Vec<&str> = selection.objects.iter().map(|&o| name(o)).collect();
                let focal = selection.focal.map_or("none", name);
                // A selected part says how to reach its whole object.
                let part = selection
                    .focal
                    .and_then(|f| objects.part(f))
                    .map_or_else(String::new, |p| {
                        format!(", a part of {}: U selects what it hangs on", name(p.owner))
                    });
                format!("{} (focal {focal}{part})", names.join(", "))
            };
        let fps = self
            .frame_ms
            .iter()
            .rev()
            .take(30)
            .copied()
            .collect::<Vec<_>>();
        let fps = if fps.is_empty() {
            0.0
        } else {
            1000.0 * fps.len() as f64 / fps.iter().sum::<f64>().max(1e-6)
        };
        let vis = app.world().resource::<VisibilityStats>();
        let drag = app.drag().manipulation().map_or(String::new(), |m| {
            let focal = app
                .world()
                .get::<Name>(m.focal())
                .map_or("?", |n| n.0.as_str());
            format!("{} | ", ui::drag_status(focal, m.group().len()))
        });
        let tool = ui::tool_status(structure.tool);
        let shared = self
            .collab
            .as_ref()
            .map_or_else(String::new, |c| format!("{} | ", c.status_line()));
        format!(
            "{shared}{drag}{tool}under cursor: {hover} | selected: {selected} | {} | {fps:.0} fps | visible: {} \
             cells, {} objects, {} triangles",
            app.pose().mode.name(),
            vis.cells_visited,
            vis.instances_visible,
            self.last_stats.triangles
        )
    }

    /// Runs egui and draws one frame at the window's current size.
    fn redraw(&mut self) -> Result<(), String> {
        let started = Instant::now();
        let (Some(window), Some(app)) = (self.window.clone(), self.app.as_ref()) else {
            return Ok(());
        };
        self.ui.status = self.status_line(app);
        self.ui.refresh(app);
        let inner = window.inner_size();
        let size = [inner.width, inner.height];
        let (Some(state), Some(renderer), Some(scene)) = (
            self.egui_state.as_mut(),
            self.renderer.as_mut(),
            self.scene.as_mut(),
        ) else {
            return Ok(());
        };
        let input = state.take_egui_input(&window);
        let mut clicked = Vec::new();
        let ui_state = &mut self.ui;
        let mut output = self.egui_ctx.run_ui(input, |ui| {
            clicked = ui::draw(ui, ui_state);
        });
        state.handle_platform_output(&window, std::mem::take(&mut output.platform_output));
        if self.screenshot {
            renderer.capture_next_frame();
        }
        let frame = EguiFrame {
            context: &self.egui_ctx,
            output,
        };
        // Classes loaded at run time (knapsack.load) get their meshes first.
        scene.learn_classes(app.db()).map_err(|e| e.to_string())?;
        // An edited structure gets its new meshes (the old ones wait for the frames in flight).
        scene.sync_structure(app.db()).map_err(|e| e.to_string())?;
        let status = renderer
            .draw_scene(
                scene,
                app.db(),
                &app.objects(),
                &app.camera(),
                &app.frame_input(),
                size,
                Some(frame),
            )
            .map_err(|e| e.to_string())?;
        if status == FrameStatus::Presented {
            self.last_stats = scene.last_frame_stats();
            self.frame_ms.push(started.elapsed().as_secs_f64() * 1000.0);
            if self.screenshot {
                self.screenshot = false;
                let path =
                    PathBuf::from(format!("walkedit-screenshot-{:06}.png", app.frame_number()));
                self.ui.message = match renderer.take_capture() {
                    Some(image) => match write_png(&path, &image) {
                        Ok(()) => format!("wrote {}", path.display()),
                        Err(e) => format!("cannot write {}: {e}", path.display()),
                    },
                    None => "screenshot: this surface cannot be captured".to_owned(),
                };
            }
        }
        for name in clicked {
            self.command(&name);
        }
        Ok(())
    }

    /// Drops the renderers and the window, saves the session and prints the figures.
    fn finish(&mut self, options: &Options) -> ExitCode {
        self.scene = None;
        self.renderer = None;
        self.egui_state = None;
        self.window = None;
        if let Some(error) = &self.error {
            eprintln!("walkedit: {error}");
            return ExitCode::from(1);
        }
        let Some(app) = self.app.as_ref() else {
            eprintln!("walkedit: the window never opened");
            return ExitCode::from(1);
        };
        if let (Some(session), Some(path)) = (&self.session, &options.record) {
            if let Err(e) = session.save(path) {
                return fail(2, &format!("cannot write {}: {e}", path.display()));
            }
            println!(
                "recorded {} frames into {}",
                session.frame_count(),
                path.display()
            );
        }
        let mut times = self.frame_ms.clone();
        times.sort_by(f64::total_cmp);
        if let Some(median) = times.get(times.len() / 2) {
            println!(
                "median frame time {median:.2} ms over {} presented frames",
                times.len()
            );
        }
        println!(
            "ran {} frames; state hash {:016x}",
            app.frame_number(),
            crate::replay::state_hash_now(app)
        );
        if let Some(app) = self.app.as_mut() {
            // What is still deleted or in the knapsack is destroyed with the session.
            app.end_session();
        }
        ExitCode::SUCCESS
    }
}

impl ApplicationHandler for Editor<'_> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.window.is_some() || self.error.is_some() {
            return;
        }
        if let Err(e) = self.open(event_loop, self.record) {
            self.error = Some(e);
            event_loop.exit();
            return;
        }
        event_loop.set_control_flow(ControlFlow::Poll);
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        if let (Some(window), Some(state)) = (self.window.as_ref(), self.egui_state.as_mut()) {
            let _ = state.on_window_event(window, &event);
        }
        match event {
            WindowEvent::CloseRequested => {
                self.quit = true;
                event_loop.exit();
            }
            WindowEvent::Resized(size) => {
                if let Some(app) = self.app.as_mut() {
                    if size.width > 0 && size.height > 0 {
                        app.set_viewport(size.width, size.height);
                    }
                }
            }
            WindowEvent::ModifiersChanged(modifiers) => {
                self.input.modifiers(keys::mods_of(modifiers.state()));
            }
            WindowEvent::KeyboardInput { event, .. }
                if !self.egui_ctx.egui_wants_keyboard_input() =>
            {
                self.key(event.physical_key, event.state, event.repeat);
            }
            WindowEvent::CursorMoved { position, .. } => {
                self.input
                    .cursor_moved(position.x as f32, position.y as f32);
            }
            WindowEvent::MouseInput { state, button, .. } => self.button(button, state),
            WindowEvent::RedrawRequested => {
                if let Err(e) = self.redraw() {
                    self.error = Some(e);
                    event_loop.exit();
                }
            }
            _ => {}
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        if self.error.is_some() {
            return;
        }
        if self.run_due_frames() || self.quit {
            event_loop.exit();
            return;
        }
        if let Some(window) = self.window.as_ref() {
            window.request_redraw();
        }
    }
}
