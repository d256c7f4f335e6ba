//! Project automation: `cargo xtask run` and `cargo xtask test`.
//!
//! Each command first sets the machine up, so the README's two commands work on a fresh
//! Debian machine: it installs the system packages WalkEdit needs when they are missing (the
//! Vulkan loader, Mesa's lavapipe driver, the validation layer, Xvfb and xdotool, and a C++
//! compiler for the Luau interpreter of the run-time plug-ins), points
//! `XDG_RUNTIME_DIR` and `MESA_SHADER_CACHE_DIR` into `target/`, and, for the tests, starts a
//! private Xvfb display when there is none. Then it hands over to cargo.

use std::env;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitCode, Stdio};

/// Debian packages the program and its tests need: at run time, and `g++` to build Luau's C++
/// sources (the run-time plug-ins' interpreter, compiled by `mlua`'s `vendored` feature).
const PACKAGES: &[&str] = &[
    "g++",
    "libvulkan1",
    "mesa-vulkan-drivers",
    "vulkan-validationlayers",
    "xvfb",
    "xdotool",
];

const USAGE: &str = "usage: cargo xtask <command> [args...]

commands:
  run [ARGS]    set up, then run the editor (`walkedit ARGS`)
  test [ARGS]   set up, then run every test of the workspace (`cargo test --workspace ARGS`)
  setup         only install what is missing and print the environment";

fn main() -> ExitCode {
    let mut args = env::args().skip(1);
    let command = args.next();
    let rest: Vec<String> = args.collect();
    let result = match command.as_deref() {
        Some("run") => setup(false).and_then(|env| run_editor(&env, &rest)),
        Some("test") => setup(true).and_then(|env| run_tests(&env, &rest)),
        Some("setup") => setup(false).map(|env| {
            for (key, value) in &env.vars {
                println!("{key}={value}");
            }
            ExitCode::SUCCESS
        }),
        Some("-h" | "--help" | "help") => {
            println!("{USAGE}");
            Ok(ExitCode::SUCCESS)
        }
        _ => {
            eprintln!("{USAGE}");
            Ok(ExitCode::from(2))
        }
    };
    result.unwrap_or_else(|message| {
        eprintln!("xtask: {message}");
        ExitCode::FAILURE
    })
}

/// The environment the editor and tests run in, and a display server started for them.
struct RunEnv {
    vars: Vec<(String, String)>,
    xvfb: Option<Child>,
}

impl Drop for RunEnv {
    fn drop(&mut self) {
        if let Some(xvfb) = &mut self.xvfb {
            let _ = xvfb.kill();
            let _ = xvfb.wait();
        }
    }
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives in the workspace")
        .to_path_buf()
}

fn cargo() -> Command {
    let mut command = Command::new(env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    command.current_dir(root());
    command
}

fn setup(want_display: bool) -> Result<RunEnv, String> {
    install_missing_packages()?;
    let target = root().join("target");
    let mut vars = Vec::new();
    if env::var_os("XDG_RUNTIME_DIR").is_none() {
        let dir = target.join("xdg-runtime");
        make_private_dir(&dir)?;
        vars.push(("XDG_RUNTIME_DIR".into(), dir.display().to_string()));
    }
    if env::var_os("MESA_SHADER_CACHE_DIR").is_none() {
        let dir = target.join("mesa-shader-cache");
        std::fs::create_dir_all(&dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        vars.push(("MESA_SHADER_CACHE_DIR".into(), dir.display().to_string()));
    }
    let mut run_env = RunEnv { vars, xvfb: None };
    if want_display && env::var_os("DISPLAY").is_none() && env::var_os("WAYLAND_DISPLAY").is_none()
    {
        let (display, child) = start_xvfb()?;
        run_env.vars.push(("DISPLAY".into(), display));
        run_env.xvfb = Some(child);
    }
    Ok(run_env)
}

fn make_private_dir(dir: &Path) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(dir, std::fs::Permissions::from_mode(0o700))
            .map_err(|e| format!("cannot restrict {}: {e}", dir.display()))?;
    }
    Ok(())
}

fn is_installed(package: &str) -> bool {
    Command::new("dpkg-query")
        .args(["-W", "-f=${Status}", package])
        .stderr(Stdio::null())
        .output()
        .is_ok_and(|out| String::from_utf8_lossy(&out.stdout).contains("install ok installed"))
}

fn install_missing_packages() -> Result<(), String> {
    if Command::new("dpkg-query")
        .arg("--version")
        .stdout(Stdio::null())
        .status()
        .is_err()
    {
        eprintln!(
            "xtask: not a Debian-based system; make sure a Vulkan loader and driver \
             (e.g. Mesa lavapipe), the Khronos validation layer and Xvfb are installed"
        );
        return Ok(());
    }
    let missing: Vec<&str> = PACKAGES
        .iter()
        .copied()
        .filter(|p| !is_installed(p))
        .collect();
    if missing.is_empty() {
        return Ok(());
    }
    let as_root = Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|out| String::from_utf8_lossy(&out.stdout).trim() == "0");
    let sudo: &[&str] = if as_root { &[] } else { &["sudo"] };
    eprintln!("xtask: installing {}", missing.join(" "));
    let apt = |args: &[&str]| -> Result<(), String> {
        let mut command = Command::new(sudo.first().copied().unwrap_or("apt-get"));
        if !sudo.is_empty() {
            command.arg("apt-get");
        }
        let status = command
            .args(args)
            .env("DEBIAN_FRONTEND", "noninteractive")
            .status()
            .map_err(|e| format!("cannot run apt-get: {e}"))?;
        if status.success() {
            Ok(())
        } else {
            Err(format!(
                "apt-get {} failed ({status}); install the packages by hand: \
                 apt-get install -y {}",
                args.first().copied().unwrap_or_default(),
                missing.join(" ")
            ))
        }
    };
    apt(&["update", "-qq"])?;
    let mut install = vec!["install", "-y", "-qq"];
    install.extend(&missing);
    apt(&install)
}

fn start_xvfb() -> Result<(String, Child), String> {
    let number = (90..200)
        .find(|n| {
            !Path::new(&format!("/tmp/.X11-unix/X{n}")).exists()
                && !Path::new(&format!("/tmp/.X{n}-lock")).exists()
        })
        .ok_or("no free X display number between :90 and :199")?;
    let display = format!(":{number}");
    let child = Command::new("Xvfb")
        .args([
            display.as_str(),
            "-screen",
            "0",
            "1280x800x24",
            "-nolisten",
            "tcp",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .map_err(|e| format!("cannot start Xvfb (apt-get install xvfb): {e}"))?;
    // Wait until the server's socket appears (at most ~5 s).
    for _ in 0..100 {
        if Path::new(&format!("/tmp/.X11-unix/X{number}")).exists() {
            return Ok((display, child));
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    Err(format!("Xvfb did not open display {display}"))
}

fn run_editor(env: &RunEnv, args: &[String]) -> Result<ExitCode, String> {
    let mut command = cargo();
    command
        .args(["run", "--quiet", "--package", "walkedit", "--"])
        .args(args);
    finish(command, env)
}

fn run_tests(env: &RunEnv, args: &[String]) -> Result<ExitCode, String> {
    let mut command = cargo();
    command.args(["test", "--workspace"]).args(args);
    finish(command, env)
}

fn finish(mut command: Command, env: &RunEnv) -> Result<ExitCode, String> {
    for (key, value) in &env.vars {
        command.env(key, value);
    }
    let status = command
        .status()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    Ok(match status.code() {
        Some(0) => ExitCode::SUCCESS,
        Some(code) => ExitCode::from(u8::try_from(code).unwrap_or(1)),
        None => ExitCode::FAILURE,
    })
}
