//! A winit window on the machine's Vulkan device (lavapipe under Xvfb on CI): frames of the
//! room preset with a hover box and an egui window presented through the swapchain, a
//! captured frame compared with the same frame rendered offscreen, an object deleted while
//! frames are in flight, a resize, a minimised (zero-size) window, frames without a world.
//!
//! Needs an X server: run under Xvfb (`Xvfb :94 -screen 0 1280x1024x24 &` and `DISPLAY=:94`).
//! Without `DISPLAY` the test fails saying so; it never skips. winit allows one event loop per
//! process, so everything happens in one test. Validation (on in debug builds where installed)
//! must report no error, also while the renderer and the context are destroyed.

use std::sync::Arc;

use glam::Vec3;
use raw_window_handle::HasDisplayHandle;
use walkedit_engine::database::{load_generated, Loaded};
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::progress::Silent;
use walkedit_engine::render::{
    clear_and_read_back, validation_layer_available, EguiFrame, FrameStatus, GpuContext,
    GpuOptions, Image, OffscreenRenderer, PresentMode, WindowRenderer,
};
use walkedit_engine::view::{overlays_for, Camera, FrameInput, OverlayOptions};
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::platform::x11::EventLoopBuilderExtX11;
use winit::window::{Window, WindowId};

/// Frames presented at each size.
const FRAMES: u32 = 10;

/// The window's first size and the size it is resized to.
const FIRST: [u32; 2] = [1280, 720];
const SECOND: [u32; 2] = [640, 360];

/// Event-loop iterations after which the test gives up (a resize that never arrives).
const GIVE_UP: u32 = 3000;

/// Where the harness is in the script.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Phase {
    /// Presenting the first frames.
    First,
    /// Asked for the new size; presenting until the swapchain has it.
    Resized,
    /// Asked the window manager to minimise; waiting for a zero size for a few iterations.
    Minimising(u32),
    /// Drawing until a frame is presented again.
    Restoring,
    /// A second renderer asking for MAILBOX presents a few frames.
    Mailbox,
    /// Finished (or failed): everything is dropped and the loop exits.
    Done,
}

/// What the test checks afterwards.
#[derive(Debug, Default)]
struct Log {
    /// The swapchain extent during the first frames.
    first_extent: Option<[u32; 2]>,
    /// The swapchain extent after the resize.
    second_extent: Option<[u32; 2]>,
    /// Frames presented at the first and the second size.
    presented: [u32; 2],
    /// Wall time of each frame at the first size (egui run, scene and egui drawn, presented),
    /// milliseconds.
    first_size_ms: Vec<f64>,
    /// Captured window frames and the same frames rendered offscreen without egui: after the
    /// first frames without and with egui, and at the second size after an object was
    /// deleted.
    captures: Vec<(Image, Image)>,
    /// Instances before and after the deletion.
    instances: [usize; 2],
    /// Whether the X server really minimised the window (zero inner size).
    minimised_by_server: bool,
    /// What drawing a zero-size window gave.
    minimised_status: Option<FrameStatus>,
    /// Whether a frame was presented after the minimised one.
    restored: bool,
    /// Swapchain recreations, frames presented in all.
    recreations: u32,
    /// Frames presented by the renderer in all.
    total_presented: u64,
    /// Present mode in use and whether the format is sRGB.
    present_mode: Option<PresentMode>,
    srgb: Option<bool>,
    /// Frames a second renderer asking for MAILBOX presented, and the mode it got.
    mailbox_presented: u32,
    mailbox_mode: Option<PresentMode>,
    /// The error of a frame whose egui texture the renderer never received.
    foreign_texture_error: Option<String>,
    /// The error of a renderer made on a context without presentation support.
    without_presentation: Option<String>,
    /// The first error, if any.
    error: Option<String>,
}

/// The winit application: one window, its renderer, egui's context and winit state.
struct Harness<'c> {
    ctx: &'c GpuContext,
    /// A context made without presentation support.
    plain: &'c GpuContext,
    window: Option<Arc<Window>>,
    renderer: Option<WindowRenderer<'c>>,
    /// The room and its scene renderer (whose frames the window presents).
    db: Loaded,
    scene: Option<OffscreenRenderer<'c>>,
    /// The eye, and the instance under the cursor (drawn lighter, with its hover box).
    camera: Camera,
    hovered: usize,
    egui_ctx: egui::Context,
    egui_state: Option<egui_winit::State>,
    phase: Phase,
    iterations: u32,
    log: Log,
}

impl<'c> Harness<'c> {
    fn new(ctx: &'c GpuContext, plain: &'c GpuContext) -> Self {
        let db = load_generated(&generate(Preset::Room, 1), &mut Silent)
            .expect("the room preset loads")
            .0;
        let scene = OffscreenRenderer::new(ctx, &db)
            .unwrap_or_else(|err| panic!("cannot make the scene renderer: {err}"));
        let hovered = db
            .instances
            .iter()
            .position(|i| i.name.contains("whiteboard"))
            .unwrap_or(0);
        Self {
            ctx,
            plain,
            window: None,
            renderer: None,
            db,
            scene: Some(scene),
            camera: Camera::new(Vec3::new(1.0, 1.0, 1.6), 30.0, -10.0),
            hovered,
            egui_ctx: egui::Context::default(),
            egui_state: None,
            phase: Phase::First,
            iterations: 0,
            log: Log::default(),
        }
    }

    fn fail(&mut self, error: String) {
        if self.log.error.is_none() {
            self.log.error = Some(error);
        }
        self.phase = Phase::Done;
    }

    /// Runs egui for one frame and draws it over the clear colour for a window of `size`.
    fn frame(&mut self, size: [u32; 2]) -> Result<FrameStatus, String> {
        self.draw(size, false, true)
    }

    /// Draws the room (with the hover box) for a window of `size`, with or without egui.
    fn scene_frame(&mut self, size: [u32; 2], ui: bool) -> Result<FrameStatus, String> {
        self.draw(size, true, ui)
    }

    /// The frame's input: the hovered object lighter, its hover box as an overlay line.
    fn overlays(&self, height: u32) -> walkedit_engine::view::OverlayLines {
        let options = OverlayOptions::new(self.camera.eye, self.camera.fov_y_deg, height);
        overlays_for(
            &self.db,
            &self.db.instances,
            Some(self.hovered),
            &[],
            None,
            &options,
        )
    }

    /// Renders the frame the window drew last offscreen (the same input and size).
    fn offscreen(&mut self, size: [u32; 2]) -> Result<Image, String> {
        let lines = self.overlays(size[1]);
        let input = FrameInput {
            hovered: Some(self.hovered as u32),
            overlays: Some(&lines),
            ..FrameInput::default()
        };
        let scene = self.scene.as_mut().ok_or("no scene renderer")?;
        scene
            .render_frame(
                &self.db,
                &self.db.instances,
                &self.camera,
                size[0],
                size[1],
                &input,
            )
            .map_err(|e| e.to_string())
    }

    /// Runs egui (when `ui`) and draws a frame for a window of `size`: the room when
    /// `world`, else the clear colour.
    fn draw(&mut self, size: [u32; 2], world: bool, ui: bool) -> Result<FrameStatus, String> {
        let lines = self.overlays(size[1].max(1));
        let (Some(window), Some(renderer), Some(state), Some(scene)) = (
            self.window.as_ref(),
            self.renderer.as_mut(),
            self.egui_state.as_mut(),
            self.scene.as_mut(),
        ) else {
            return Err("no window yet".to_owned());
        };
        if !ui {
            let input = FrameInput {
                hovered: Some(self.hovered as u32),
                overlays: Some(&lines),
                ..FrameInput::default()
            };
            return draw_world(
                renderer,
                scene,
                (&self.db, &self.camera),
                &input,
                size,
                None,
            )
            .map_err(|e| e.to_string());
        }
        let input = state.take_egui_input(window);
        let mut output = self.egui_ctx.run_ui(input, |ui| {
            egui::Window::new("WalkEdit").show(ui.ctx(), |ui| {
                ui.label("Furnish the building");
                let _ = ui.button("Undo");
            });
        });
        state.handle_platform_output(window, std::mem::take(&mut output.platform_output));
        let ui = Some(EguiFrame {
            context: &self.egui_ctx,
            output,
        });
        let drawn = if world {
            let input = FrameInput {
                hovered: Some(self.hovered as u32),
                overlays: Some(&lines),
                ..FrameInput::default()
            };
            draw_world(renderer, scene, (&self.db, &self.camera), &input, size, ui)
        } else {
            renderer.draw_frame(size, ui)
        };
        drawn.map_err(|e| e.to_string())
    }

    /// Draws one frame (with egui when `ui`) with a capture asked for, and renders it
    /// offscreen without egui.
    fn capture(&mut self, size: [u32; 2], ui: bool) -> Result<(), String> {
        self.renderer
            .as_mut()
            .ok_or("no renderer")?
            .capture_next_frame();
        let status = self.scene_frame(size, ui)?;
        if status != FrameStatus::Presented {
            return Err(format!("the captured frame was not presented: {status:?}"));
        }
        let captured = self
            .renderer
            .as_mut()
            .and_then(WindowRenderer::take_capture)
            .ok_or("nothing was captured")?;
        let offscreen = self.offscreen(size)?;
        self.log.captures.push((captured, offscreen));
        Ok(())
    }

    /// One step of the script.
    fn step(&mut self) -> Result<(), String> {
        let window = self.window.clone().ok_or("no window")?;
        let inner = window.inner_size();
        let size = [inner.width, inner.height];
        match self.phase {
            Phase::First => {
                let started = std::time::Instant::now();
                if self.scene_frame(size, true)? == FrameStatus::Presented {
                    self.log
                        .first_size_ms
                        .push(started.elapsed().as_secs_f64() * 1000.0);
                    self.log.presented[0] += 1;
                    self.log.first_extent = self.renderer.as_ref().and_then(|r| r.extent());
                }
                if self.log.presented[0] == FRAMES {
                    self.capture(size, false)?;
                    self.capture(size, true)?;
                    let _ = window.request_inner_size(PhysicalSize::new(SECOND[0], SECOND[1]));
                    self.phase = Phase::Resized;
                }
            }
            Phase::Resized => {
                let status = self.scene_frame(size, true)?;
                let extent = self.renderer.as_ref().and_then(|r| r.extent());
                if status == FrameStatus::Presented && extent != self.log.first_extent {
                    self.log.presented[1] += 1;
                    self.log.second_extent = extent;
                }
                if self.log.presented[1] == FRAMES / 2 {
                    // Delete an object other than the hovered one while the last two frames,
                    // which drew it, may still be in flight.
                    let count = self.db.instances.len();
                    let victim = (0..count).rev().find(|&i| i != self.hovered);
                    let victim = victim.ok_or("the room has one object")?;
                    self.db.instances.remove(victim);
                    if victim < self.hovered {
                        self.hovered -= 1;
                    }
                    self.log.instances = [count, self.db.instances.len()];
                }
                if self.log.presented[1] == FRAMES {
                    self.capture(size, false)?;
                    window.set_minimized(true);
                    self.phase = Phase::Minimising(0);
                }
            }
            Phase::Minimising(tries) => {
                if size[0] == 0 || size[1] == 0 {
                    self.log.minimised_by_server = true;
                    self.log.minimised_status = Some(self.frame(size)?);
                    window.set_minimized(false);
                    self.phase = Phase::Restoring;
                } else if tries >= 20 {
                    // No window manager under Xvfb: the window keeps its size. Draw the
                    // zero-size case directly, as a minimised window reports it.
                    window.set_minimized(false);
                    self.log.minimised_status = Some(self.frame([0, 0])?);
                    self.phase = Phase::Restoring;
                } else {
                    self.phase = Phase::Minimising(tries + 1);
                }
            }
            Phase::Restoring => {
                if self.frame(size)? == FrameStatus::Presented {
                    self.log.restored = true;
                    self.record_counters();
                    // One swapchain per window at a time: the first renderer goes first.
                    self.renderer = None;
                    let renderer =
                        WindowRenderer::new(self.ctx, window.clone(), size, PresentMode::Mailbox)
                            .map_err(|e| format!("cannot make a MAILBOX renderer: {e}"))?;
                    self.log.mailbox_mode = renderer.present_mode();
                    self.renderer = Some(renderer);
                    // The old egui context's font atlas was sent to the old renderer: this
                    // frame fails after acquiring an image, and the renderer must recover.
                    self.log.foreign_texture_error = self.frame(size).err();
                    // egui's textures belong to the renderer: a new one needs a fresh context
                    // (whose first frame sends the font atlas again).
                    self.egui_ctx = egui::Context::default();
                    self.egui_state = Some(egui_winit::State::new(
                        self.egui_ctx.clone(),
                        egui::ViewportId::ROOT,
                        &*window,
                        Some(window.scale_factor() as f32),
                        None,
                        None,
                    ));
                    self.phase = Phase::Mailbox;
                }
            }
            Phase::Mailbox => {
                if self.frame(size)? == FrameStatus::Presented {
                    self.log.mailbox_presented += 1;
                }
                if self.log.mailbox_presented == 3 {
                    self.phase = Phase::Done;
                }
            }
            Phase::Done => {}
        }
        Ok(())
    }

    /// Records the first renderer's counters.
    fn record_counters(&mut self) {
        if let Some(renderer) = self.renderer.as_ref() {
            self.log.recreations = renderer.recreations();
            self.log.total_presented = renderer.frames_presented();
            self.log.present_mode = renderer.present_mode();
            self.log.srgb = renderer.srgb_format();
        }
    }

    /// Drops the renderer, egui's state and the window.
    fn finish(&mut self) {
        self.renderer = None;
        self.scene = None;
        self.egui_state = None;
        self.window = None;
    }
}

/// Draws the room of `db` from `camera` with `input` through `renderer` on `scene`.
fn draw_world<'c>(
    renderer: &mut WindowRenderer<'c>,
    scene: &mut OffscreenRenderer<'c>,
    (db, camera): (&Loaded, &Camera),
    input: &FrameInput<'_>,
    size: [u32; 2],
    ui: Option<EguiFrame<'_>>,
) -> Result<FrameStatus, walkedit_engine::render::RenderError> {
    renderer.draw_scene(scene, db, &db.instances, camera, input, size, ui)
}

impl ApplicationHandler for Harness<'_> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.window.is_some() {
            return;
        }
        let attributes = Window::default_attributes()
            .with_title("WalkEdit window test")
            .with_inner_size(PhysicalSize::new(FIRST[0], FIRST[1]));
        let window = match event_loop.create_window(attributes) {
            Ok(window) => Arc::new(window),
            Err(err) => return self.fail(format!("cannot open a window: {err}")),
        };
        let inner = window.inner_size();
        self.log.without_presentation = WindowRenderer::new(
            self.plain,
            window.clone(),
            [inner.width, inner.height],
            PresentMode::Fifo,
        )
        .err()
        .map(|e| e.to_string());
        match WindowRenderer::new(
            self.ctx,
            window.clone(),
            [inner.width, inner.height],
            PresentMode::Fifo,
        ) {
            Ok(renderer) => self.renderer = Some(renderer),
            Err(err) => return self.fail(format!("cannot make the window renderer: {err}")),
        }
        self.egui_state = Some(egui_winit::State::new(
            self.egui_ctx.clone(),
            egui::ViewportId::ROOT,
            &*window,
            Some(window.scale_factor() as f32),
            None,
            None,
        ));
        self.window = Some(window);
        event_loop.set_control_flow(ControlFlow::Poll);
    }

    fn window_event(&mut self, _: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        if let (Some(window), Some(state)) = (self.window.as_ref(), self.egui_state.as_mut()) {
            let _ = state.on_window_event(window, &event);
        }
        if matches!(event, WindowEvent::CloseRequested) {
            self.fail("the window was closed".to_owned());
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        if self.phase != Phase::Done && self.window.is_some() {
            self.iterations += 1;
            if let Err(err) = self.step() {
                self.fail(err);
            } else if self.iterations > GIVE_UP {
                self.fail(format!("gave up in phase {:?}", self.phase));
            }
        }
        if self.phase == Phase::Done {
            self.finish();
            event_loop.exit();
        }
    }
}

#[test]
fn a_window_presents_resizes_and_survives_minimising() {
    if std::env::var_os("DISPLAY").is_none_or(|d| d.is_empty()) {
        panic!(
            "DISPLAY is not set: this test opens a window and needs an X server. Run it with \
             `cargo xtask test` (which starts Xvfb) or under Xvfb yourself: `Xvfb :94 -screen 0 \
             1280x1024x24 & DISPLAY=:94 cargo test -p walkedit-engine --test render_window`"
        );
    }
    let event_loop = EventLoop::builder()
        .with_any_thread(true)
        .build()
        .unwrap_or_else(|err| panic!("cannot connect to the X server (DISPLAY): {err}"));
    let display = event_loop
        .display_handle()
        .expect("the event loop's display handle")
        .as_raw();
    let ctx = GpuContext::with_presentation(&GpuOptions::from_env(), display)
        .unwrap_or_else(|err| panic!("cannot set up Vulkan for a window: {err}"));
    assert!(ctx.presentation());
    let plain = GpuContext::from_env().unwrap_or_else(|err| panic!("cannot set up Vulkan: {err}"));
    assert!(!plain.presentation());
    let mut harness = Harness::new(&ctx, &plain);
    event_loop
        .run_app(&mut harness)
        .expect("the event loop runs");
    let mut log = std::mem::take(&mut harness.log);
    drop(harness);
    let mut times = log.first_size_ms.clone();
    times.sort_by(f64::total_cmp);
    let median = times.get(times.len() / 2).copied().unwrap_or(f64::NAN);
    eprintln!(
        "median {median:.2} ms per frame over {} frames of the room at {}x{} (egui run, scene, \
         hover box and egui drawn, presented; FIFO; {} build)",
        times.len(),
        FIRST[0],
        FIRST[1],
        if cfg!(debug_assertions) {
            "debug"
        } else {
            "release"
        }
    );
    let captures = std::mem::take(&mut log.captures);
    eprintln!("{log:?}");

    assert_eq!(log.error, None, "{log:?}");
    assert_eq!(log.first_size_ms.len(), FRAMES as usize, "{log:?}");
    // What the window presented is what the scene renderer draws offscreen, byte for byte
    // (both UNORM; the swapchain's BGRA read back as RGBA).
    assert_eq!(captures.len(), 3, "{log:?}");
    let differing = |window: &Image, offscreen: &Image| {
        window
            .pixels
            .chunks_exact(4)
            .zip(offscreen.pixels.chunks_exact(4))
            .filter(|(a, b)| a != b)
            .count()
    };
    // The control: egui's window drawn over the scene changes part of the frame.
    let with_ui = differing(&captures[1].0, &captures[1].1);
    let pixels = (FIRST[0] * FIRST[1]) as usize;
    eprintln!("{with_ui} pixels differ where egui is drawn over the captured scene");
    assert!(
        with_ui > 1000 && with_ui < pixels / 2,
        "{with_ui} pixels differ with egui drawn over the scene"
    );
    for ((window, offscreen), size) in [&captures[0], &captures[2]]
        .into_iter()
        .zip([FIRST, SECOND])
    {
        assert_eq!([window.width, window.height], size);
        assert_eq!([offscreen.width, offscreen.height], size);
        let differing = differing(window, offscreen);
        assert_eq!(
            differing, 0,
            "pixels differ between the window and offscreen at {size:?}"
        );
        let clear = walkedit_engine::render::CLEAR_COLOR;
        let drawn = window
            .pixels
            .chunks_exact(4)
            .filter(|p| *p != clear)
            .count();
        assert!(
            drawn > window.pixels.len() / 8,
            "the room covers the frame: {drawn} pixels"
        );
    }
    assert_eq!(log.instances[1] + 1, log.instances[0], "{log:?}");
    assert_eq!(log.first_extent, Some(FIRST), "{log:?}");
    assert_eq!(
        log.second_extent,
        Some(SECOND),
        "the swapchain was not resized: {log:?}"
    );
    assert_eq!(log.presented, [FRAMES, FRAMES], "{log:?}");
    assert_eq!(
        log.minimised_status,
        Some(FrameStatus::Minimised),
        "{log:?}"
    );
    assert!(log.restored, "no frame after restoring: {log:?}");
    assert!(
        log.recreations >= 1,
        "the resize recreates the swapchain: {log:?}"
    );
    assert!(log.total_presented > u64::from(2 * FRAMES), "{log:?}");
    assert_eq!(log.present_mode, Some(PresentMode::Fifo));
    // The scene shader encodes sRGB itself: the swapchain must be UNORM where offered.
    assert_eq!(log.srgb, Some(false), "{log:?}");
    assert_eq!(log.mailbox_presented, 3, "{log:?}");
    let foreign = log.foreign_texture_error.as_deref().unwrap_or("no error");
    assert!(foreign.contains("Bad texture"), "{foreign}");
    assert!(log.mailbox_mode.is_some(), "{log:?}");
    let refused = log.without_presentation.as_deref().unwrap_or("accepted");
    assert!(
        refused.contains("with_presentation"),
        "a context without presentation support: {refused}"
    );

    // A presenting context still renders offscreen.
    let pixels = clear_and_read_back(&ctx, 4, 4, [1.0, 0.0, 0.0, 1.0]).expect("offscreen clear");
    assert_eq!(&pixels[..4], &[255, 0, 0, 255]);

    if cfg!(debug_assertions) && validation_layer_available().expect("listing layers") {
        assert!(
            ctx.validation_messages_counted(),
            "validation is not counting"
        );
    }
    assert_eq!(
        ctx.validation_errors(),
        0,
        "validation errors (printed above as [vulkan ERROR ...])"
    );
    assert_eq!(
        plain.validation_errors(),
        0,
        "validation errors on the plain context"
    );
    assert_eq!(
        ctx.live_allocations(),
        0,
        "allocations left after the renderers went"
    );
    let counts = [ctx.validation_counts(), plain.validation_counts()];
    drop(ctx);
    drop(plain);
    for counts in counts {
        assert_eq!(counts.errors(), 0, "validation errors while destroying");
    }
}
