//! The command line (DESIGN §13): `walkedit [SCENE]` and its subcommands.
//!
//! Exit status: 0 on success; 2 on bad input, with a message naming `file:line:column`; 1 when
//! the machine cannot run the program (no Vulkan driver).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use walkedit_engine::generate::Preset;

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
    /// Write a procedural building: `DIR/<preset>.walk` with its storeys, rooms and OBJ models.
    Generate {
        /// The preset: hall (the default building), room, corner, stack, storeys, ramp, blockworld.
        #[arg(long)]
        preset: Preset,
        /// The folder to write into (created if missing).
        #[arg(long)]
        out: PathBuf,
        /// The seed; the same seed writes the same files.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
    /// Load and preprocess a scene; print counts and the time of every load stage.
    Stats {
        /// The scene file (or use --preset for a generated building in memory).
        #[arg(required_unless_present = "preset")]
        scene: Option<PathBuf>,
        /// Generate this preset in memory and load it instead of a file (generation is timed too).
        #[arg(long, conflicts_with = "scene")]
        preset: Option<Preset>,
        /// The seed for --preset.
        #[arg(long, default_value_t = 1)]
        seed: u64,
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
        Some(Command::Generate { preset, out, seed }) => generate(preset, &out, seed),
        Some(Command::Stats {
            scene,
            preset,
            seed,
            json,
        }) => {
            let source = match (scene, preset) {
                (Some(path), _) => crate::stats::Source::File(path),
                (None, Some(preset)) => crate::stats::Source::Preset(preset, seed),
                (None, None) => unreachable!("clap requires a scene or a preset"),
            };
            crate::stats::run(&source, json)
        }
        None => crate::open_window(cli.scene.as_deref()),
    }
}

fn generate(preset: Preset, out: &std::path::Path, seed: u64) -> ExitCode {
    let generated = walkedit_engine::generate::generate(preset, seed);
    match generated.write_to(out) {
        Ok(root) => {
            println!(
                "wrote {} ({} files, {} instances)",
                root.display(),
                generated.files.len() + 2 * generated.meshes.len(),
                generated.ast.instances.len()
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("walkedit: cannot write {}: {e}", out.display());
            ExitCode::from(2)
        }
    }
}
