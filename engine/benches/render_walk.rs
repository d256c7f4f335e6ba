//! The renderer on the `hall` building along a scripted walk at 1280 × 720 (the renderer
//! issue's targets: median ≥ 30 fps with portal culling; triangles drawn with portal culling
//! ≤ 1/10 of frustum-only culling, median over the path; visibility < 0.5 ms per frame).
//!
//! The walk is [`walk_path`] on storey 1 of `hall` (seed 1), [`FRAMES`] cameras 0.25 m apart
//! through the corridor and the offices. Each frame runs the visibility system and submits the
//! frame with its visible set, two frames in flight, as the editor will: the time between
//! consecutive submits is the frame time once the pipeline is full (a submit waits for frame
//! N − 2). Frustum-only culling renders every [`FRUSTUM_EVERY`]th camera of the same walk (its
//! frames are slow on a CPU rasteriser); its triangle counts come from every camera.
//!
//! It also counts, at every camera, the triangles the portal walk keeps with the hall's door
//! leaves as they stand and with every one open (the articulated-objects issue: closed doors
//! cull).
//!
//! Run with `cargo bench -p walkedit-engine --bench render_walk` (release; set
//! `WALKEDIT_VALIDATION=1` to render under the validation layer). It prints medians and the
//! 95th percentile; `docs/benchmarks.md` records them.

use std::time::Instant;

use walkedit_engine::database::load_generated;
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::progress::Silent;
use walkedit_engine::render::{GpuContext, OffscreenRenderer};
use walkedit_engine::view::FrameInput;
use walkedit_engine::visibility::{walk_path, Visibility, VisibleSet};

/// Cameras along the walk.
const FRAMES: usize = 400;
/// Frustum-only frames rendered: every this many cameras.
const FRUSTUM_EVERY: usize = 20;
/// The storey walked.
const STOREY: usize = 1;
/// The frame size.
const SIZE: (u32, u32) = (1280, 720);

/// The median of `v` (upper median for even lengths); 0 when empty.
fn median(v: &[f64]) -> f64 {
    percentile(v, 0.5)
}

/// The `p` quantile of `v` by nearest rank; 0 when empty.
fn percentile(v: &[f64], p: f64) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    let i = ((v.len() - 1) as f64 * p).round() as usize;
    v[i]
}

/// What one walk measured.
#[derive(Default)]
struct Walk {
    /// Milliseconds between consecutive submits (the frame time in steady state).
    frame_ms: Vec<f64>,
    /// GPU milliseconds (timestamps) of complete frames.
    gpu_ms: Vec<f64>,
    /// CPU milliseconds to build, record and submit.
    cpu_ms: Vec<f64>,
    /// Visibility microseconds.
    visibility_us: Vec<f64>,
    /// Triangles drawn.
    triangles: Vec<f64>,
}

impl Walk {
    /// One line of the report.
    fn line(&self, name: &str) -> String {
        let fps = 1000.0 / median(&self.frame_ms).max(f64::MIN_POSITIVE);
        format!(
            "{name:<13} {:>4} frames: median {:7.2} ms/frame ({fps:5.1} fps), p95 {:7.2} ms; \
             GPU {:7.2} ms; CPU {:5.2} ms; visibility {:6.1} us (p95 {:6.1}); {:>9.0} triangles",
            self.frame_ms.len(),
            median(&self.frame_ms),
            percentile(&self.frame_ms, 0.95),
            median(&self.gpu_ms),
            median(&self.cpu_ms),
            median(&self.visibility_us),
            percentile(&self.visibility_us, 0.95),
            median(&self.triangles),
        )
    }
}

fn main() {
    // `cargo bench` passes `--bench`; a filter argument that names neither walk skips it.
    let filter: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    if !filter.is_empty() && !filter.iter().any(|f| "render_walk".contains(f.as_str())) {
        return;
    }
    let (db, _) = load_generated(&generate(Preset::Hall, 1), &mut Silent).expect("hall loads");
    let ctx = GpuContext::from_env().unwrap_or_else(|e| panic!("cannot set up Vulkan: {e}"));
    let mut renderer = OffscreenRenderer::new(&ctx, &db).expect("renderer");
    let visibility = Visibility::new(&db, &db.instances);
    let path = walk_path(&db, STOREY, FRAMES);
    assert_eq!(path.len(), FRAMES, "the walk has {} cameras", path.len());
    let aspect = SIZE.0 as f32 / SIZE.1 as f32;
    let (mut set, mut frustum_set) = (VisibleSet::new(), VisibleSet::new());

    // Triangle counts of both methods at every camera.
    let mut ratios = Vec::with_capacity(FRAMES);
    let mut frustum_triangles = Vec::with_capacity(FRAMES);
    for camera in &path {
        visibility.compute(&db, camera, aspect, &mut set);
        visibility.compute_frustum_only(&db, camera, aspect, &mut frustum_set);
        let (p, f) = (
            set.triangles(&db, &db.instances) as f64,
            frustum_set.triangles(&db, &db.instances) as f64,
        );
        ratios.push(p / f.max(1.0));
        frustum_triangles.push(f);
    }

    // The same cameras with every door leaf open (none in a hall without leaves): what the
    // closed doors cull.
    let mut open_rows = db.instances.clone();
    for leaf in &db.door_leaves {
        let placement = leaf.joint.motion(90.0);
        open_rows[leaf.row].placement = placement;
        open_rows[leaf.row].bounds = db.classes[leaf.class].bounds.transformed(&placement);
    }
    let open_visibility = Visibility::new(&db, &open_rows);
    let closed = db
        .door_leaves
        .iter()
        .filter(|l| l.value_at(db.instances[l.row].placement) < 1.0)
        .count();
    let (mut with_doors, mut all_open) = (Vec::new(), Vec::new());
    for camera in &path {
        visibility.compute(&db, camera, aspect, &mut set);
        with_doors.push(set.triangles(&db, &db.instances) as f64);
        open_visibility.compute(&db, camera, aspect, &mut set);
        all_open.push(set.triangles(&db, &open_rows) as f64);
    }

    let mut walk = |every: usize, portal: bool| -> Walk {
        let mut out = Walk::default();
        let mut last: Option<Instant> = None;
        for (number, camera) in path.iter().enumerate().filter(|(i, _)| i % every == 0) {
            let stats = if portal {
                visibility.compute(&db, camera, aspect, &mut set)
            } else {
                visibility.compute_frustum_only(&db, camera, aspect, &mut set)
            };
            out.visibility_us.push(stats.micros);
            let input = FrameInput {
                visible_instances: Some(&set.instances),
                visible_pieces: Some(&set.pieces),
                ..FrameInput::default()
            };
            renderer
                .submit_frame(&db, &db.instances, camera, SIZE.0, SIZE.1, &input)
                .unwrap_or_else(|e| panic!("frame {number}: {e}"));
            let now = Instant::now();
            // The first two frames fill the pipeline.
            if let Some(before) = last.filter(|_| out.triangles.len() >= 2) {
                out.frame_ms
                    .push(now.duration_since(before).as_secs_f64() * 1000.0);
            }
            last = Some(now);
            let frame = renderer.last_frame_stats();
            out.cpu_ms.push(frame.cpu_ms);
            if let Some(gpu) = frame.gpu_ms {
                out.gpu_ms.push(gpu);
            }
            out.triangles.push(frame.triangles as f64);
        }
        renderer.wait_idle().expect("idle");
        out
    };
    // A short warm-up (shader compilation, first allocations), then the measured walks.
    let _ = walk(FRAMES / 8, true);
    let portal = walk(1, true);
    let frustum = walk(FRUSTUM_EVERY, false);
    println!(
        "render_walk: hall, storey {STOREY}, {FRAMES} cameras, {}x{} on {}",
        SIZE.0,
        SIZE.1,
        ctx.device_name()
    );
    println!("{}", portal.line("portal"));
    println!("{}", frustum.line("frustum-only"));
    println!(
        "triangles over all {FRAMES} cameras: frustum-only median {:.0}; portal/frustum-only \
         ratio median {:.4} (1/{:.1}), p95 {:.4}",
        median(&frustum_triangles),
        median(&ratios),
        1.0 / median(&ratios).max(f64::MIN_POSITIVE),
        percentile(&ratios, 0.95),
    );
    println!(
        "door leaves: {} ({closed} closed); portal triangles median {:.0} as they stand, {:.0}          with every door open (sum over the walk: {:.0} vs {:.0})",
        db.door_leaves.len(),
        median(&with_doors),
        median(&all_open),
        with_doors.iter().sum::<f64>(),
        all_open.iter().sum::<f64>(),
    );
    drop(renderer);
    assert_eq!(ctx.validation_errors(), 0, "validation errors");
}
