//! The command line (DESIGN §13): `walkedit [SCENE]` and its subcommands.
//!
//! Exit status: 0 on success; 2 on bad input, with a message naming `file:line:column`; 1 when
//! the machine cannot run the program (no Vulkan driver).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// WalkEdit: walk through large building models and furnish them by direct manipulation.
#[derive(Debug, Parser)]
#[command(name = "walkedit", version, about)]
pub struct Cli {
    /// The scene to open (a `.walk` file); the embedded default building when omitted.
    pub scene: Option<PathBuf>,
    /// A subcommand instead of opening the window.
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Load and preprocess a scene; print counts and the time of every load stage.
    Stats {
        /// The scene file.
        scene: PathBuf,
        /// Print the report as JSON.
        #[arg(long)]
        json: bool,
    },
}

/// Runs the command line; returns the exit status.
#[must_use]
pub fn run(args: &[String]) -> ExitCode {
    let cli = match Cli::try_parse_from(
        std::iter::once("walkedit".to_string()).chain(args.iter().cloned()),
    ) {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() {
                ExitCode::from(2)
            } else {
                ExitCode::SUCCESS
            };
        }
    };
    match cli.command {
        Some(Command::Stats { scene, json }) => crate::stats::run(&scene, json),
        None => crate::open_window(cli.scene.as_deref()),
    }
}
