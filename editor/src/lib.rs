//! walkedit: the WalkEdit program as a library, so tests drive the same app the user runs.
//!
//! The editor window, the headless replay and the full command line arrive with the editor
//! issue. Until then the program checks the one thing every later piece needs — a working
//! Vulkan driver — and says plainly what is not built yet.

pub mod progress_bar;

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
        "Not built yet: the editor window and the embedded default building (see the issues \
         for the world database, the renderer and the editor)."
    );
    Ok(report)
}

/// The command-line entry point; returns the process exit status.
#[must_use]
pub fn main_with_args(args: &[String]) -> std::process::ExitCode {
    match args.first().map(String::as_str) {
        Some("--help" | "-h") => {
            println!("usage: walkedit [SCENE]\n\nOpens the editor on SCENE, or on the embedded default building.");
            std::process::ExitCode::SUCCESS
        }
        Some("--version" | "-V") => {
            println!("walkedit {}", env!("CARGO_PKG_VERSION"));
            std::process::ExitCode::SUCCESS
        }
        _ => match startup_report() {
            Ok(report) => {
                print!("{report}");
                std::process::ExitCode::SUCCESS
            }
            Err(error) => {
                eprintln!("walkedit: {error}");
                std::process::ExitCode::from(1)
            }
        },
    }
}
