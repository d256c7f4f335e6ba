//! A winit window on the machine's Vulkan device (lavapipe under Xvfb on CI): frames with an
//! egui window presented through the swapchain, a resize, a minimised (zero-size) window.
//!
//! Needs an X server: run under Xvfb (`Xvfb :94 -screen 0 1280x1024x24 &` and `DISPLAY=:94`).
//! Without `DISPLAY` the test fails saying so; it never skips. winit allows one event loop per
//! process, so everything happens in one test. Validation (on in debug builds where installed)
//! must report no error, also while the renderer and the context are destroyed.

use std::sync::Arc;

use raw_window_handle::HasDisplayHandle;
use walkedit_engine::render::{
    clear_and_read_back, validation_layer_available, EguiFrame, FrameStatus, GpuContext,
    GpuOptions, PresentMode, WindowRenderer,
};
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::platform::x11::EventLoopBuilderExtX11;
use winit::window::{Window, WindowId};

/// Frames presented at each size.
const FRAMES: u32 = 10;

/// The window's first size and the size it is resized to.
const FIRST: [u32; 2] = [320, 240];
const SECOND: [u32; 2] = [400, 300];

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
    /// Wall time of the frames at the second size (egui run, drawn, presented), seconds.
    second_size_seconds: f64,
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
    egui_ctx: egui::Context,
    egui_state: Option<egui_winit::State>,
    phase: Phase,
    iterations: u32,
    log: Log,
}

impl<'c> Harness<'c> {
    fn new(ctx: &'c GpuContext, plain: &'c GpuContext) -> Self {
        Self {
            ctx,
            plain,
            window: None,
            renderer: None,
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

    /// Runs egui for one frame and draws it for a window of `size`.
    fn frame(&mut self, size: [u32; 2]) -> Result<FrameStatus, String> {
        let (Some(window), Some(renderer), Some(state)) = (
            self.window.as_ref(),
            self.renderer.as_mut(),
            self.egui_state.as_mut(),
        ) else {
            return Err("no window yet".to_owned());
        };
        let input = state.take_egui_input(window);
        let mut output = self.egui_ctx.run_ui(input, |ui| {
            egui::Window::new("WalkEdit").show(ui.ctx(), |ui| {
                ui.label("Furnish the building");
                let _ = ui.button("Undo");
            });
        });
        state.handle_platform_output(window, std::mem::take(&mut output.platform_output));
        renderer
            .draw_frame(
                size,
                Some(EguiFrame {
                    context: &self.egui_ctx,
                    output,
                }),
            )
            .map_err(|e| e.to_string())
    }

    /// One step of the script.
    fn step(&mut self) -> Result<(), String> {
        let window = self.window.clone().ok_or("no window")?;
        let inner = window.inner_size();
        let size = [inner.width, inner.height];
        match self.phase {
            Phase::First => {
                if self.frame(size)? == FrameStatus::Presented {
                    self.log.presented[0] += 1;
                    self.log.first_extent = self.renderer.as_ref().and_then(|r| r.extent());
                }
                if self.log.presented[0] == FRAMES {
                    let _ = window.request_inner_size(PhysicalSize::new(SECOND[0], SECOND[1]));
                    self.phase = Phase::Resized;
                }
            }
            Phase::Resized => {
                let started = std::time::Instant::now();
                let status = self.frame(size)?;
                let extent = self.renderer.as_ref().and_then(|r| r.extent());
                if status == FrameStatus::Presented && extent != self.log.first_extent {
                    self.log.presented[1] += 1;
                    self.log.second_extent = extent;
                    self.log.second_size_seconds += started.elapsed().as_secs_f64();
                }
                if self.log.presented[1] == FRAMES {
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
        self.egui_state = None;
        self.window = None;
    }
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
    let log = std::mem::take(&mut harness.log);
    drop(harness);
    eprintln!("{log:?}");
    eprintln!(
        "{:.2} ms per frame at {}x{} (egui, draw, present; FIFO)",
        log.second_size_seconds * 1000.0 / f64::from(FRAMES.max(1)),
        SECOND[0],
        SECOND[1]
    );

    assert_eq!(log.error, None, "{log:?}");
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
    let counts = [ctx.validation_counts(), plain.validation_counts()];
    drop(ctx);
    drop(plain);
    for counts in counts {
        assert_eq!(counts.errors(), 0, "validation errors while destroying");
    }
}
