//! `walkedit stats SCENE [--json]`: load and preprocess a scene, print counts and stage times.

use std::path::PathBuf;
use std::process::ExitCode;

use walkedit_ecs::World;
use walkedit_engine::database::{load_generated, load_path, Counts, LoadReport, Loaded, WorldDb};
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::progress::stage;

use walkedit_systems::frame::spawn_entities;

use crate::progress_bar::ProgressBar;

/// The world's entities once the database is loaded: how many, in how many archetypes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EntityCounts {
    /// Every object, structure piece, opening, elevator car and the avatar.
    pub entities: usize,
    /// The archetypes (sets of component types) they fall into.
    pub archetypes: usize,
}

/// Spawns the entities of `loaded` in a world of their own, as the app does (the `entities`
/// stage of the report); gives the scene back with the counts.
pub fn spawn_counted(loaded: Loaded) -> (Loaded, EntityCounts) {
    let Loaded { db, instances } = loaded;
    let mut world = World::new();
    world.insert_resource(db);
    spawn_entities(&mut world, instances.clone());
    let counts = EntityCounts {
        entities: world.len(),
        archetypes: world.archetype_count(),
    };
    let db = world
        .remove_resource::<WorldDb>()
        .expect("the database was inserted above");
    (Loaded { db, instances }, counts)
}

/// The report as JSON: `{"counts": {...}, "entities", "archetypes", "stages": [{"name",
/// "seconds"}], "total_seconds"}`.
#[must_use]
pub fn to_json(
    counts: &Counts,
    entities: EntityCounts,
    report: &LoadReport,
    warnings: usize,
) -> serde_json::Value {
    serde_json::json!({
        "entities": entities.entities,
        "archetypes": entities.archetypes,
        "counts": {
            "objects": counts.objects,
            "classes": counts.classes,
            "triangles": counts.triangles(),
            "object_triangles": counts.object_triangles,
            "structure_triangles": counts.structure_triangles,
            "storeys": counts.storeys,
            "cells": counts.cells,
            "portals": counts.portals,
        },
        "stages": report.stages.iter().map(|s| serde_json::json!({
            "name": s.name,
            "seconds": s.elapsed.as_secs_f64(),
        })).collect::<Vec<_>>(),
        "total_seconds": report.total_seconds(),
        "warnings": warnings,
    })
}

/// What `stats` loads.
#[derive(Clone, Debug)]
pub enum Source {
    /// A scene file on disk.
    File(PathBuf),
    /// A preset generated in memory with a seed.
    Preset(Preset, u64),
}

/// Runs the subcommand.
#[must_use]
pub fn run(source: &Source, json: bool) -> ExitCode {
    let mut bar = ProgressBar::stderr();
    let loaded = match source {
        Source::File(path) => load_path(path, &mut bar),
        Source::Preset(preset, seed) => {
            let mut times = Vec::new();
            let generated = stage(&mut bar, &mut times, "generate", |_| {
                generate(*preset, *seed)
            });
            load_generated(&generated, &mut bar).map(|(db, mut report)| {
                times.append(&mut report.stages);
                report.stages = times;
                (db, report)
            })
        }
    };
    let (db, mut report) = match loaded {
        Ok(loaded) => loaded,
        Err(e) => {
            eprintln!("walkedit: {e}");
            return ExitCode::from(2);
        }
    };
    let (db, entities) = stage(&mut bar, &mut report.stages, "entities", |_| {
        spawn_counted(db)
    });
    for w in &db.warnings {
        eprintln!("warning: {w}");
    }
    let counts = db.counts();
    if json {
        println!("{}", to_json(&counts, entities, &report, db.warnings.len()));
    } else {
        println!("objects    {:>10}", counts.objects);
        println!("classes    {:>10}", counts.classes);
        println!(
            "triangles  {:>10}  ({} objects, {} structure)",
            counts.triangles(),
            counts.object_triangles,
            counts.structure_triangles
        );
        println!("storeys    {:>10}", counts.storeys);
        println!("cells      {:>10}", counts.cells);
        println!("portals    {:>10}", counts.portals);
        println!(
            "entities   {:>10}  ({} archetypes)",
            entities.entities, entities.archetypes
        );
        for s in &report.stages {
            println!("{:<24} {:>8.3} s", s.name, s.elapsed.as_secs_f64());
        }
        println!("{:<24} {:>8.3} s", "total", report.total_seconds());
    }
    ExitCode::SUCCESS
}
