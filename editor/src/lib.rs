//! walkedit: the WalkEdit program as a library, so tests drive the same app the user runs.
//!
//! The app core ([`app`]: the ECS world and the frame schedule), the input events and command
//! names ([`input`], [`commands`]), the session, state and hashes formats ([`session`]) and
//! the headless replay ([`replay`]) and the editor window ([`window`]: `walkedit [SCENE]`)
//! are built.

pub mod app;
pub mod atomic_write;
pub mod cli;
pub mod collab;
pub mod progress_bar;
pub mod render;
pub mod replay;
pub mod save;
pub mod schedule;
pub mod script;
pub mod session;
pub mod stats;
pub mod window;

pub use walkedit_systems::frame::events as input;

/// The command catalogue (`walkedit_systems::frame::commands`) and the check sessions make of
/// a command's name.
pub mod commands {
    pub use walkedit_systems::frame::check_command as check;
    pub use walkedit_systems::frame::commands::*;
}

use std::fmt::Write as _;

use walkedit_engine::render::{clear_and_read_back, GpuContext, GpuOptions, RenderError};

/// What `walkedit` prints at start-up: the Vulkan device it would use and what is missing.
///
/// Fails when no Vulkan driver or device can be used; the error says how to install one.
pub fn startup_report() -> Result<String, RenderError> {
    let context = GpuContext::new(&GpuOptions::from_env())?;
    let pixel = clear_and_read_back(&context, 1, 1, [0.0, 0.5, 1.0, 1.0])?;
    let mut report = String::new();
    let _ = writeln!(
        report,
        "WalkEdit {}: Vulkan device `{}` ({}) cleared a test image to {:?}.",
        env!("CARGO_PKG_VERSION"),
        context.device_name(),
        context.device_type(),
        pixel
    );
    let _ = writeln!(
        report,
        "`walkedit [SCENE]` opens the editor window (the default building without SCENE); \
         `walkedit stats --preset hall` loads it, `walkedit render --preset hall --eye 4.5,0.8,1.7 \
         --yaw 60 --out hall.png` draws it."
    );
    Ok(report)
}

/// The command-line entry point; returns the process exit status.
#[must_use]
pub fn main_with_args(args: &[String]) -> std::process::ExitCode {
    cli::run(args)
}
