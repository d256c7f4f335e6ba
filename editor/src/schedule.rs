//! `walkedit schedule [SCENE] [--preset P]`: the frame schedule as a table (DESIGN §13) —
//! every system in order with what it reads and writes, plug-ins' systems included and
//! marked in an `added by` column with the plug-in that added them.
//!
//! The app is built as the window and `replay` build it (the bundled plug-ins on the scene),
//! so a plug-in system that cannot go in fails here too, with its message and status 2. With
//! neither SCENE nor `--preset` it is the schedule on the embedded default building.

use std::path::PathBuf;
use std::process::ExitCode;

use walkedit_engine::database::{load_generated, load_path};
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::progress::Silent;

use crate::app::App;
use crate::input::{CameraMode, CameraPose};

/// What `schedule` loads.
#[derive(Clone, Debug)]
pub enum Source {
    /// A scene file on disk.
    File(PathBuf),
    /// A preset generated in memory with a seed (the default building: `hall`, seed 1).
    Preset(Preset, u64),
}

/// The schedule table of the app built on `source`, or the problem.
pub fn table(source: &Source) -> Result<String, String> {
    let loaded = match source {
        Source::File(path) => load_path(path, &mut Silent),
        Source::Preset(preset, seed) => load_generated(&generate(*preset, *seed), &mut Silent),
    };
    let (db, _) = loaded.map_err(|e| e.to_string())?;
    let camera = CameraPose {
        eye: glam::Vec3::new(0.0, 0.0, 1.6),
        yaw_deg: 0.0,
        pitch_deg: 0.0,
        fov_y_deg: 60.0,
        mode: CameraMode::Fly,
    };
    let app = App::builder(db, (960, 540), camera)
        .bundled_plugins()
        .scene_plugins(&[])?
        .build()?;
    Ok(app.schedule().to_string())
}

/// Runs the subcommand: the table on stdout and status 0, or the problem and status 2.
#[must_use]
pub fn run(source: &Source) -> ExitCode {
    match table(source) {
        Ok(table) => {
            print!("{table}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("walkedit: {e}");
            ExitCode::from(2)
        }
    }
}
