//! `walkedit render`: draw one view of a scene (or a generated preset) offscreen into a PNG.
//!
//! What is drawn is what the visibility system finds from the eye (portal culling, the
//! default; `--culling frustum` culls by the view frustum only); `--portals` draws the portal
//! debug view over the frame (the portals passed, the screen rectangles they were seen
//! through, the eye cell's outline). Times go to stderr: loading, the renderer's setup
//! (pipeline and geometry upload), the visibility computation and the frame (instance upload,
//! drawing and read-back; the median of `--frames` frames).

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

use walkedit_engine::database::{load_generated, load_path};
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::progress::Silent;
use walkedit_engine::render::{write_png, GpuContext, OffscreenRenderer, RenderError};
use walkedit_engine::view::{push_visibility_debug, Camera, FrameInput, OverlayLines};
use walkedit_engine::visibility::{Visibility, VisibleSet};

/// What `render` loads.
#[derive(Clone, Debug)]
pub enum Source {
    /// A scene file on disk.
    File(PathBuf),
    /// A preset generated in memory with a seed.
    Preset(Preset, u64),
}

/// A view to render and where to write it.
#[derive(Clone, Debug)]
pub struct View {
    /// The camera.
    pub camera: Camera,
    /// Width and height in pixels.
    pub size: (u32, u32),
    /// The PNG file to write.
    pub out: PathBuf,
    /// How many frames to render (the last is written; the median time is reported).
    pub frames: u32,
    /// How objects out of sight are left out.
    pub culling: Culling,
    /// Whether to draw the portal debug view.
    pub portals: bool,
}

/// How `render` leaves out what the eye cannot see.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Culling {
    /// Portal-cell visibility, then the frustum (what the editor draws).
    Portal,
    /// The view frustum only.
    Frustum,
}

/// Parses `X,Y,Z` (three numbers, metres) for `--eye`.
pub fn parse_eye(text: &str) -> Result<[f32; 3], String> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let numbers: Result<Vec<f32>, _> = parts.iter().map(|p| p.parse::<f32>()).collect();
    match numbers {
        Ok(n) if n.len() == 3 && n.iter().all(|v| v.is_finite()) => Ok([n[0], n[1], n[2]]),
        _ => Err(format!(
            "{text:?} is not X,Y,Z (three numbers, e.g. 1.5,2,1.6)"
        )),
    }
}

/// Parses `WxH` (two positive integers) for `--size`.
pub fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let bad = || format!("{text:?} is not WxH (two positive integers, e.g. 1280x720)");
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    if w == 0 || h == 0 {
        return Err(bad());
    }
    Ok((w, h))
}

/// Runs the subcommand: exit 0 on success, 2 on bad input (scene, size, a world that cannot be
/// drawn, output path), 1 when the machine cannot render (no Vulkan driver, a device error).
#[must_use]
pub fn run(source: &Source, view: &View) -> ExitCode {
    let started = Instant::now();
    let loaded = match source {
        Source::File(path) => load_path(path, &mut Silent),
        Source::Preset(preset, seed) => load_generated(&generate(*preset, *seed), &mut Silent),
    };
    let db = match loaded {
        Ok((db, _)) => db,
        Err(e) => {
            eprintln!("walkedit: {e}");
            return ExitCode::from(2);
        }
    };
    for w in &db.warnings {
        eprintln!("warning: {w}");
    }
    let load = started.elapsed();
    let ctx = match GpuContext::from_env() {
        Ok(ctx) => ctx,
        Err(e) => {
            eprintln!("walkedit: {e}");
            return ExitCode::from(1);
        }
    };
    let setup_started = Instant::now();
    let mut renderer = match OffscreenRenderer::new(&ctx, &db) {
        Ok(renderer) => renderer,
        Err(e) => {
            eprintln!("walkedit: {e}");
            let bad_input = matches!(e, RenderError::Geometry(_));
            return ExitCode::from(if bad_input { 2 } else { 1 });
        }
    };
    let visibility = Visibility::new(&db, &db.instances);
    let setup = setup_started.elapsed();
    let (width, height) = view.size;
    let aspect = width as f32 / height as f32;
    let mut set = VisibleSet::new();
    let mut times = Vec::new();
    let mut image = None;
    let mut seen = None;
    for _ in 0..view.frames.max(1) {
        let frame_started = Instant::now();
        let stats = match view.culling {
            Culling::Portal => visibility.compute(&db, &view.camera, aspect, &mut set),
            Culling::Frustum => {
                visibility.compute_frustum_only(&db, &view.camera, aspect, &mut set)
            }
        };
        let mut lines = OverlayLines::new();
        if view.portals {
            push_visibility_debug(&mut lines, &db, &set, stats.eye_cell);
        }
        let input = FrameInput {
            visible_instances: Some(&set.instances),
            visible_pieces: Some(&set.pieces),
            overlays: Some(&lines),
            ..FrameInput::default()
        };
        seen = Some(stats);
        match renderer.render_frame(&db, &db.instances, &view.camera, width, height, &input) {
            Ok(frame) => image = Some(frame),
            Err(e) => {
                eprintln!("walkedit: {e}");
                let bad_input =
                    matches!(e, RenderError::ImageSize { .. } | RenderError::Geometry(_));
                return ExitCode::from(if bad_input { 2 } else { 1 });
            }
        }
        times.push(frame_started.elapsed());
    }
    let image = image.expect("at least one frame");
    if let Err(e) = write_png(&view.out, &image) {
        eprintln!("walkedit: cannot write {}: {e}", view.out.display());
        return ExitCode::from(2);
    }
    let stats = renderer.last_frame_stats();
    let seen = seen.expect("at least one frame");
    let cell = seen
        .eye_cell
        .and_then(|c| db.cells.cells.get(c.index()))
        .map_or("no cell", |c| c.name.as_str());
    eprintln!(
        "visibility ({:?}): eye in {cell}{}; {} cells visited, {} of {} portals passed; {:.1} us",
        view.culling,
        seen.fallback
            .map_or(String::new(), |f| format!(" (fallback: {f:?})")),
        seen.cells_visited,
        seen.portals_passed,
        seen.portals_tested,
        seen.micros
    );
    eprintln!(
        "drawn: {} instances and pieces in {} draws, {} triangles; {} objects out of sight",
        stats.instances, stats.draws, stats.triangles, seen.instances_culled
    );
    report(&ctx, load, setup, &mut times, &view.out, view.size);
    ExitCode::SUCCESS
}

/// Prints where the frame went (stdout) and the times (stderr).
fn report(
    ctx: &GpuContext,
    load: Duration,
    setup: Duration,
    times: &mut [Duration],
    out: &Path,
    (width, height): (u32, u32),
) {
    let ms = |d: Duration| d.as_secs_f64() * 1000.0;
    let first = times[0];
    times.sort_unstable();
    let median = times[times.len() / 2];
    eprintln!(
        "device {}; load {:.1} ms; renderer setup {:.1} ms; frame {width}x{height}: first {:.2} ms, median {:.2} ms of {}",
        ctx.device_name(),
        ms(load),
        ms(setup),
        ms(first),
        ms(median),
        times.len()
    );
    println!("wrote {} ({width}x{height})", out.display());
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eye_and_size_parse_and_bad_ones_say_what_is_expected() {
        assert_eq!(parse_eye("1.5, -2,1.6"), Ok([1.5, -2.0, 1.6]));
        assert!(parse_eye("1,2").unwrap_err().contains("X,Y,Z"));
        assert!(parse_eye("1,2,nan").is_err());
        assert_eq!(parse_size("1280x720"), Ok((1280, 720)));
        assert!(parse_size("0x720").unwrap_err().contains("WxH"));
        assert!(parse_size("1280").is_err());
    }
}
