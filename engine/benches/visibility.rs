//! Criterion benchmarks of the visibility system on the `hall` building (preset `hall`, seed
//! 1: about 17,000 objects, 408 cells, 719 portals) along the scripted walk of storey 1
//! ([`walk_path`], [`FRAMES`] cameras 0.25 m apart through the corridor and offices), for an
//! image of 1280 × 720.
//!
//! Before measuring, every frame is computed once with both methods and timed one by one; the
//! run prints the median and 95th percentile microseconds per frame, the median triangles
//! drawn with portal culling and with frustum culling alone, and the median of their ratio.
//!
//! Groups (one iteration = the whole walk; criterion's throughput is frames):
//! - `visibility/portal`: [`Visibility::compute`], the portal walk and the culling of the
//!   seen cells;
//! - `visibility/frustum_only`: [`Visibility::compute_frustum_only`], for comparison.
//!
//! Run with `cargo bench -p walkedit-engine --bench visibility`.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use walkedit_engine::database::{load_generated, Loaded};
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::progress::Silent;
use walkedit_engine::view::Camera;
use walkedit_engine::visibility::{walk_path, Visibility, VisibleSet};

/// Cameras along the walk.
const FRAMES: usize = 1200;
/// The storey walked.
const STOREY: usize = 1;
/// 1280 × 720.
const ASPECT: f32 = 1280.0 / 720.0;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn percentile(mut v: Vec<f64>, p: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let i = ((v.len() - 1) as f64 * p).round() as usize;
    v[i]
}

/// Times each frame of the walk once and prints the figures.
fn report(db: &Loaded, vis: &Visibility, path: &[Camera]) {
    let (mut portal, mut frustum) = (VisibleSet::new(), VisibleSet::new());
    // Warm the caches and the scratch storage.
    for camera in path.iter().take(50) {
        vis.compute(db, camera, ASPECT, &mut portal);
        vis.compute_frustum_only(db, camera, ASPECT, &mut frustum);
    }
    let (mut portal_us, mut frustum_us, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
    let (mut portal_tris, mut frustum_tris, mut cells) = (Vec::new(), Vec::new(), Vec::new());
    let mut fallbacks = 0;
    for camera in path {
        let t = Instant::now();
        let stats = vis.compute(db, camera, ASPECT, &mut portal);
        portal_us.push(t.elapsed().as_secs_f64() * 1e6);
        let t = Instant::now();
        vis.compute_frustum_only(db, camera, ASPECT, &mut frustum);
        frustum_us.push(t.elapsed().as_secs_f64() * 1e6);
        let (p, f) = (
            portal.triangles(db, &db.instances) as f64,
            frustum.triangles(db, &db.instances) as f64,
        );
        ratios.push(p / f.max(1.0));
        portal_tris.push(p);
        frustum_tris.push(f);
        cells.push(stats.cells_visited as f64);
        fallbacks += usize::from(stats.fallback.is_some());
    }
    let ratio = median(ratios);
    println!(
        "hall walk, storey {STOREY}, {} frames at 1280x720:\n  \
         portal:       median {:.1} us/frame, p95 {:.1} us; median {:.0} triangles, {:.0} cells; {fallbacks} fallbacks\n  \
         frustum-only: median {:.1} us/frame, p95 {:.1} us; median {:.0} triangles\n  \
         median triangle ratio portal/frustum-only {ratio:.4} (1/{:.1})",
        path.len(),
        median(portal_us.clone()),
        percentile(portal_us, 0.95),
        median(portal_tris),
        median(cells),
        median(frustum_us.clone()),
        percentile(frustum_us, 0.95),
        median(frustum_tris),
        1.0 / ratio,
    );
}

fn benches(c: &mut Criterion) {
    let (db, _) = load_generated(&generate(Preset::Hall, 1), &mut Silent).expect("hall loads");
    let vis = Visibility::new(&db, &db.instances);
    let path = walk_path(&db, STOREY, FRAMES);
    assert_eq!(path.len(), FRAMES);
    report(&db, &vis, &path);

    let mut group = c.benchmark_group("visibility");
    group.throughput(Throughput::Elements(path.len() as u64));
    group.measurement_time(Duration::from_secs(5));
    group.sample_size(20);
    let mut set = VisibleSet::new();
    group.bench_function("portal", |b| {
        b.iter(|| {
            for camera in &path {
                black_box(vis.compute(&db, camera, ASPECT, &mut set));
            }
        });
    });
    group.bench_function("frustum_only", |b| {
        b.iter(|| {
            for camera in &path {
                black_box(vis.compute_frustum_only(&db, camera, ASPECT, &mut set));
            }
        });
    });
    group.finish();
}

criterion_group!(visibility, benches);
criterion_main!(visibility);
