//! Criterion benchmark of writeback (thesis §3.6–3.7) on the `hall` building: 1,000 moved
//! objects written back into the scene files. The bar: **< 1 s**.
//!
//! Setup (not measured): preset `hall` seed 1 is generated into a temporary folder (374
//! scene files, about 17,000 `instance` lines, the OBJ models), loaded with `load_path`, and
//! 1,000 instances spread evenly over the instance list (so over most of the room files) are
//! picked. Each is given a new placement: turned about its own origin and moved.
//!
//! Measured: one `write_back` with consolidation on — plan the edits, rebuild the text of
//! every affected file, read each back to check it is unchanged on disk, and replace each
//! atomically (temporary file, fsync, rename, fsync of the folder). Iterations alternate
//! between two sets of placements and pass the previous iteration's texts as
//! `written_before`, so every iteration really rewrites the same files.
//!
//! A second function, `hall_1000_moved_in_memory`, runs the same writeback through a
//! `SceneFiles` that keeps the files in memory: the planning and text rebuilding alone, so the
//! difference is the file system's share (staging, fsync, rename).
//!
//! Before measuring, one writeback is reloaded and every moved object checked at its new pose.
//!
//! Run with `cargo bench -p walkedit-engine --bench writeback`; the figures are recorded in
//! `docs/benchmarks.md`.

use std::collections::BTreeMap;
use std::hint::black_box;
use std::io;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, Criterion};
use glam::{Affine3A, Vec3};
use walkedit_engine::database::{load_path, Loaded};
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::progress::Silent;
use walkedit_engine::scene::consolidate::placements_match;
use walkedit_engine::scene::writeback::{
    write_back, write_back_with, InstanceChange, InstanceCopy, SceneFiles, WritebackOptions,
};

/// The scene's files in memory.
struct Memory(BTreeMap<PathBuf, String>);

impl SceneFiles for Memory {
    fn read(&mut self, path: &Path) -> io::Result<String> {
        self.0
            .get(path)
            .cloned()
            .ok_or_else(|| io::Error::from(io::ErrorKind::NotFound))
    }

    fn stage(&mut self, files: &[(&Path, &[u8])]) -> Result<(), (usize, io::Error)> {
        for (path, bytes) in files {
            self.0.insert(
                path.to_path_buf(),
                String::from_utf8_lossy(bytes).into_owned(),
            );
        }
        Ok(())
    }

    fn commit(&mut self, _: &Path) -> io::Result<()> {
        Ok(())
    }

    fn discard(&mut self) {}

    fn finish(&mut self) {}
}

/// Objects moved.
const MOVED: usize = 1_000;

/// The scene on disk and loaded.
fn setup() -> (PathBuf, Loaded) {
    let dir = std::env::temp_dir().join(format!("walkedit-bench-writeback-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let root = generate(Preset::Hall, 1)
        .write_to(&dir)
        .expect("hall is written to a temporary folder");
    let (db, _) = load_path(&root, &mut Silent).expect("hall loads from disk");
    (root, db)
}

/// The changes moving the picked instances; `step` picks one of two sets of placements.
fn changes(db: &Loaded, step: f32) -> Vec<InstanceChange> {
    let n = db.instances.len();
    (0..MOVED)
        .map(|k| {
            let i = &db.instances[k * n / MOVED];
            let placement = Affine3A::from_translation(Vec3::new(0.1 * step, -0.05 * step, 0.0))
                * i.placement
                * Affine3A::from_rotation_z((7.5 * step).to_radians());
            InstanceChange {
                statement: Some(i.at),
                copies: vec![InstanceCopy {
                    name: i.name.clone(),
                    class: db.classes[i.class].name.clone(),
                    placement,
                    joints: Vec::new(),
                }],
            }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let (root, db) = setup();
    let sets = [changes(&db, 1.0), changes(&db, 2.0)];

    // Check once: the written scene reloads with every moved object where it was put.
    let start = Instant::now();
    let first =
        write_back(&db.scene, &sets[0], &WritebackOptions::default()).expect("writeback succeeds");
    let once = start.elapsed();
    let (again, _) = load_path(&root, &mut Silent).expect("the written scene loads");
    assert_eq!(again.instances.len(), db.instances.len());
    for change in &sets[0] {
        let copy = &change.copies[0];
        let i = again
            .instances
            .iter()
            .find(|i| i.name == copy.name)
            .expect("the moved object is still there");
        assert!(
            placements_match(&i.placement, &copy.placement, 1e-5),
            "{}",
            copy.name
        );
    }
    println!(
        "writeback: {} objects moved, {} files written, {} statements replaced; first run {:.1} ms",
        MOVED,
        first.files_written.len(),
        first.replaced,
        once.as_secs_f64() * 1e3
    );

    let mut options = WritebackOptions {
        written_before: first.texts,
        ..WritebackOptions::default()
    };
    let mut turn = 1;
    let mut group = c.benchmark_group("writeback");
    group
        .sample_size(20)
        .warm_up_time(Duration::from_secs(2))
        .measurement_time(Duration::from_secs(10));
    group.bench_function("hall_1000_moved", |b| {
        b.iter(|| {
            let report = write_back(&db.scene, black_box(&sets[turn]), &options)
                .expect("writeback succeeds");
            assert_eq!(report.replaced, MOVED);
            options.written_before.extend(report.texts);
            turn = 1 - turn;
        });
    });
    let mut memory = Memory(
        db.scene
            .files
            .iter()
            .map(|f| f.path.clone())
            .zip(db.scene.texts.iter().cloned())
            .collect(),
    );
    let mut options = WritebackOptions::default();
    group.bench_function("hall_1000_moved_in_memory", |b| {
        b.iter(|| {
            let report = write_back_with(&db.scene, black_box(&sets[turn]), &options, &mut memory)
                .expect("writeback succeeds");
            assert_eq!(report.replaced, MOVED);
            options.written_before.extend(report.texts);
            turn = 1 - turn;
        });
    });
    group.finish();
    let _ = std::fs::remove_dir_all(root.parent().expect("the root file is in a folder"));
}

criterion_group!(benches, bench);
criterion_main!(benches);
