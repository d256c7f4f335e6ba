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
    /// Quit the window after this many app frames (1/64 s each).
    #[arg(long, value_name = "N")]
    pub exit_after: Option<u64>,
    /// Record every frame's events into this session file (saved on exit; replay it with
    /// `walkedit replay SCENE FILE`).
    #[arg(long, value_name = "FILE")]
    pub record: Option<PathBuf>,
    /// Load this run-time plug-in (a `.luau` file) besides the scene's own; may be repeated.
    #[arg(long = "plugin", value_name = "FILE")]
    pub plugins: Vec<PathBuf>,
    /// Edit together with others through a collaboration server.
    #[command(flatten)]
    pub join: JoinArgs,
    /// A subcommand instead of opening the window.
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// `--join URL --user NAME [--token T]`: several users in one building (`cargo xtask serve`
/// runs the server).
#[derive(Clone, Debug, Default, clap::Args)]
pub struct JoinArgs {
    /// Join the shared building at this address: ws://HOST:PORT/DOC (or wss://).
    #[arg(long, value_name = "URL", requires = "user")]
    pub join: Option<String>,
    /// With --join: the user's name, shown to the others.
    #[arg(long, value_name = "NAME", requires = "join")]
    pub user: Option<String>,
    /// With --join: the token the server checks.
    #[arg(long, value_name = "T", requires = "join")]
    pub token: Option<String>,
}

impl JoinArgs {
    /// The join, when `--join` was given.
    #[must_use]
    pub fn to_join(&self) -> Option<crate::collab::Join> {
        Some(crate::collab::Join {
            url: self.join.clone()?,
            user: self.user.clone().unwrap_or_default(),
            token: self.token.clone(),
        })
    }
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
    /// Run a recorded session headless and deterministically (docs/session-format.md).
    Replay {
        /// SCENE SESSION, or only SESSION with --preset.
        #[arg(required = true, num_args = 1..=2, value_names = ["SCENE", "SESSION"])]
        paths: Vec<PathBuf>,
        /// Generate this preset in memory as the scene instead of a file.
        #[arg(long)]
        preset: Option<Preset>,
        /// The seed for --preset.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Write the state after the last frame to this JSON file.
        #[arg(long)]
        state: Option<PathBuf>,
        /// Load this run-time plug-in (a `.luau` file) besides the scene's own; may be repeated.
        #[arg(long = "plugin", value_name = "FILE")]
        plugins: Vec<PathBuf>,
        /// Write frames as PNGs into this folder (frame-NNNNNN.png).
        #[arg(long)]
        frames: Option<PathBuf>,
        /// With --frames: write every Nth frame (1, 1 + N, ...).
        #[arg(long, default_value_t = 1)]
        every: u32,
        /// Write the state hash of every frame to this file.
        #[arg(long)]
        hashes: Option<PathBuf>,
        /// Join a shared building as a headless client (the session runs in real time).
        #[command(flatten)]
        join: JoinArgs,
        /// With --join: wait until this many other users are present before playing.
        #[arg(long, default_value_t = 0, requires = "join")]
        peers: usize,
    },
    /// Print the frame schedule as a table: every system in order, what it reads and writes,
    /// and which plug-in added it.
    Schedule {
        /// The scene file (the embedded default building when neither it nor --preset is given).
        scene: Option<PathBuf>,
        /// Generate this preset in memory and use it instead of a file.
        #[arg(long, conflicts_with = "scene")]
        preset: Option<Preset>,
        /// The seed for --preset.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
    /// Render one view of a scene offscreen into a PNG; times go to stderr.
    Render {
        /// The scene file (or use --preset for a generated building in memory).
        #[arg(required_unless_present = "preset")]
        scene: Option<PathBuf>,
        /// Generate this preset in memory and render it instead of a file.
        #[arg(long, conflicts_with = "scene")]
        preset: Option<Preset>,
        /// The seed for --preset.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// The eye in world coordinates, metres: X,Y,Z (Z up).
        #[arg(long, value_parser = crate::render::parse_eye, allow_hyphen_values = true)]
        eye: [f32; 3],
        /// Heading in degrees: 0 looks along +X, 90 along +Y.
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        yaw: f32,
        /// Elevation in degrees, positive upward.
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        pitch: f32,
        /// Vertical field of view in degrees.
        #[arg(long, default_value_t = 60.0)]
        fov: f32,
        /// The PNG file to write (replaced atomically).
        #[arg(long)]
        out: PathBuf,
        /// Image size in pixels, WxH.
        #[arg(long, value_parser = crate::render::parse_size, default_value = "1280x720")]
        size: (u32, u32),
        /// Render this many frames (the median frame time is reported).
        #[arg(long, default_value_t = 1)]
        frames: u32,
        /// How objects out of sight are left out: portal-cell visibility or the frustum only.
        #[arg(long, value_enum, default_value = "portal")]
        culling: crate::render::Culling,
        /// Draw the portal debug view: portals passed, their screen rectangles, the eye cell.
        #[arg(long)]
        portals: bool,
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
    if cli.command.is_some()
        && (cli.exit_after.is_some()
            || cli.record.is_some()
            || !cli.plugins.is_empty()
            || cli.join.join.is_some())
    {
        eprintln!(
            "walkedit: --exit-after, --record, --plugin and --join before a subcommand are \
             options of the window (replay takes its own --plugin and --join)"
        );
        return ExitCode::from(2);
    }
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
        Some(Command::Schedule {
            scene,
            preset,
            seed,
        }) => {
            let source = match (scene, preset) {
                (Some(path), _) => crate::schedule::Source::File(path),
                (None, Some(preset)) => crate::schedule::Source::Preset(preset, seed),
                (None, None) => crate::schedule::Source::Preset(Preset::Hall, 1),
            };
            crate::schedule::run(&source)
        }
        Some(Command::Render {
            scene,
            preset,
            seed,
            eye,
            yaw,
            pitch,
            fov,
            out,
            size,
            frames,
            culling,
            portals,
        }) => {
            let source = match (scene, preset) {
                (Some(path), _) => crate::render::Source::File(path),
                (None, Some(preset)) => crate::render::Source::Preset(preset, seed),
                (None, None) => unreachable!("clap requires a scene or a preset"),
            };
            let camera = walkedit_engine::view::Camera {
                eye: eye.into(),
                yaw_deg: yaw,
                pitch_deg: pitch,
                fov_y_deg: fov,
            };
            let view = crate::render::View {
                camera,
                size,
                out,
                frames,
                culling,
                portals,
            };
            crate::render::run(&source, &view)
        }
        Some(Command::Replay {
            paths,
            preset,
            seed,
            state,
            plugins,
            frames,
            every,
            hashes,
            join,
            peers,
        }) => {
            let (scene, session) = match (paths.as_slice(), preset) {
                ([scene, session], None) => (crate::replay::Source::File(scene.clone()), session),
                ([session], Some(preset)) => (crate::replay::Source::Preset(preset, seed), session),
                ([_, _], Some(_)) => {
                    eprintln!(
                        "walkedit: replay takes SCENE SESSION, or --preset P SESSION, not both"
                    );
                    return ExitCode::from(2);
                }
                _ => {
                    eprintln!("walkedit: replay takes SCENE SESSION (or --preset P SESSION)");
                    return ExitCode::from(2);
                }
            };
            crate::replay::run(&crate::replay::Replay {
                scene,
                session: session.clone(),
                state,
                plugins,
                frames,
                every,
                hashes,
                join: join.to_join(),
                peers,
            })
        }
        None => crate::window::run(&crate::window::Options {
            scene: cli.scene,
            exit_after: cli.exit_after,
            record: cli.record,
            plugins: cli.plugins,
            join: cli.join.to_join(),
        }),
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
