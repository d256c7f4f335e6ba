//! Generates the `hall` preset, prints how long it took and what it holds, and writes it to a
//! folder (default: a temporary one) to measure the files.
//!
//! `cargo run --release --example generate_hall [-- OUT_DIR] [SEED]`

use std::time::Instant;

use walkedit_engine::generate::{generate, invariants, Preset};

fn folder_size(dir: &std::path::Path) -> std::io::Result<(u64, usize)> {
    let mut total = (0, 0);
    for entry in std::fs::read_dir(dir)? {
        let entry = entry?;
        let meta = entry.metadata()?;
        if meta.is_dir() {
            let (b, n) = folder_size(&entry.path())?;
            total = (total.0 + b, total.1 + n);
        } else {
            total = (total.0 + meta.len(), total.1 + 1);
        }
    }
    Ok(total)
}

fn main() -> std::io::Result<()> {
    let mut args = std::env::args().skip(1);
    let out = args
        .next()
        .map_or_else(|| std::env::temp_dir().join("walkedit-hall"), Into::into);
    let seed = args.next().map_or(1, |s| s.parse().expect("a seed"));

    let runs = 5;
    let mut best = f64::INFINITY;
    let mut g = generate(Preset::Hall, seed);
    for _ in 0..runs {
        let t = Instant::now();
        g = generate(Preset::Hall, seed);
        best = best.min(t.elapsed().as_secs_f64());
    }
    let tris: usize = g
        .ast
        .instances
        .iter()
        .map(|i| g.mesh(&i.class).map_or(12, |m| m.triangle_count()))
        .sum();
    let class_tris: usize = g.meshes.iter().map(|(_, m)| m.triangle_count()).sum();
    println!(
        "generate(Hall, {seed}): best of {runs} {:.1} ms",
        best * 1e3
    );
    println!(
        "  {} storeys, {} classes ({} class triangles), {} instances, {} instance triangles, {} scene files",
        g.ast.storeys.len(),
        g.ast.classes.len(),
        class_tris,
        g.ast.instances.len(),
        tris,
        g.files.len()
    );
    for (name, m) in &g.meshes {
        println!("    {name:14} {:6} triangles", m.triangle_count());
    }
    let t = Instant::now();
    let report = invariants::check(&g).expect("invariants hold");
    println!(
        "invariants: {:.1} ms, {report:?}",
        t.elapsed().as_secs_f64() * 1e3
    );

    let _ = std::fs::remove_dir_all(&out);
    let t = Instant::now();
    let root = g.write_to(&out)?;
    let written = t.elapsed().as_secs_f64();
    let (bytes, files) = folder_size(&out)?;
    let (model_bytes, models) = folder_size(&out.join("models"))?;
    println!(
        "write_to: {:.1} ms, {files} files, {:.2} MB ({models} model files {:.2} MB, scene text {:.2} MB); root {}",
        written * 1e3,
        bytes as f64 / 1e6,
        model_bytes as f64 / 1e6,
        (bytes - model_bytes) as f64 / 1e6,
        root.display()
    );
    Ok(())
}
