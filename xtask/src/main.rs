//! Project automation: `cargo xtask run`, `cargo xtask test` and `cargo xtask serve`.
//!
//! Each command first sets the machine up, so the README's two commands work on a fresh
//! Debian machine: it installs the system packages WalkEdit needs when they are missing (the
//! Vulkan loader, Mesa's lavapipe driver, the validation layer, Xvfb and xdotool, and a C++
//! compiler for the Luau interpreter of the run-time plug-ins), points
//! `XDG_RUNTIME_DIR` and `MESA_SHADER_CACHE_DIR` into `target/`, and, for the tests, starts a
//! private Xvfb display when there is none. Then it hands over to cargo. `setup` and `test`
//! also install the commands the collaboration tests run, when they are missing: Node.js and
//! npm (and Python and make, with which `npm ci` builds the server's `sqlite3` module) and
//! `redis-server`.
//!
//! `cargo xtask serve [--port P] [--redis URL] [ARGS]` runs the collaboration server,
//! `server/server.mjs` (Hocuspocus): it installs Node.js and npm when the `node` or `npm`
//! command is missing (and Python, make and g++ for `npm ci`), runs `npm ci` in `server/`
//! when `server/node_modules` is missing or older than `server/package-lock.json`, then
//! becomes `node server/server.mjs ARGS`, so the server's signals and exit status are its own.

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

/// Commands the collaboration server needs, each with the Debian package that provides it; a
/// package is installed only when its command is missing (this machine's `node` may come from
/// elsewhere, with its own `npm`, and Debian's `npm` would conflict with it). `npm ci` builds
/// the `sqlite3` module from source (its prebuilt binary is a download), with `node-gyp`:
/// Python, make and a C++ compiler.
const SERVER_COMMANDS: &[(&str, &str)] = &[
    ("node", "nodejs"),
    ("npm", "npm"),
    ("python3", "python3"),
    ("make", "make"),
    ("g++", "g++"),
];

/// Commands only the tests need, in the same form as [`SERVER_COMMANDS`].
const TEST_COMMANDS: &[(&str, &str)] = &[("redis-server", "redis-server")];

const USAGE: &str = "usage: cargo xtask <command> [args...]

commands:
  run [ARGS]    set up, then run the editor (`walkedit ARGS`)
  test [ARGS]   set up, then run every test of the workspace (`cargo test --workspace ARGS`)
  setup         only install what is missing and print the environment
  serve [--port P] [--redis URL] [ARGS]
                run the collaboration server (`node server/server.mjs ARGS`; settings in
                server/config.json, tokens in server/tokens.txt, `TOKEN [USER]` a line;
                other flags: --config F --host H --sqlite F --tokens F --debounce MS)";

fn main() -> ExitCode {
    let mut args = env::args().skip(1);
    let command = args.next();
    let rest: Vec<String> = args.collect();
    let result = match command.as_deref() {
        Some("run") => setup(false, &[]).and_then(|env| run_editor(&env, &rest)),
        Some("test") => setup(true, &test_commands()).and_then(|env| run_tests(&env, &rest)),
        Some("serve") => serve(&rest),
        Some("setup") => setup(false, &test_commands()).map(|env| {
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

/// What the tests need besides [`PACKAGES`]: the server's commands and the tests' own.
fn test_commands() -> Vec<(&'static str, &'static str)> {
    SERVER_COMMANDS
        .iter()
        .chain(TEST_COMMANDS)
        .copied()
        .collect()
}

fn setup(want_display: bool, commands: &[(&str, &str)]) -> Result<RunEnv, String> {
    install_missing_packages(PACKAGES, commands)?;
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

/// Whether `name` is an executable file in one of `PATH`'s folders (as `command -v` finds it).
fn command_exists(name: &str) -> bool {
    let Some(path) = env::var_os("PATH") else {
        return false;
    };
    env::split_paths(&path).any(|dir| {
        let file = dir.join(name);
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            file.metadata()
                .is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
        }
        #[cfg(not(unix))]
        {
            file.is_file()
        }
    })
}

/// Installs with apt-get each of `packages` that dpkg does not list as installed, and the
/// package of each of `commands` (`(command, package)`) whose command is not on `PATH`.
fn install_missing_packages(packages: &[&str], commands: &[(&str, &str)]) -> Result<(), String> {
    let mut missing: Vec<&str> = Vec::new();
    for &(command, package) in commands {
        if !command_exists(command) && !missing.contains(&package) {
            missing.push(package);
        }
    }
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
        if !missing.is_empty() {
            eprintln!("xtask: also install: {}", missing.join(" "));
        }
        return Ok(());
    }
    for &package in packages {
        if !missing.contains(&package) && !is_installed(package) {
            missing.push(package);
        }
    }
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

/// `cargo xtask serve ARGS`: Node.js and the server's modules, then `node server/server.mjs ARGS`.
fn serve(args: &[String]) -> Result<ExitCode, String> {
    install_missing_packages(&[], SERVER_COMMANDS)?;
    let server = root().join("server");
    if modules_stale(&server) {
        eprintln!("xtask: installing the collaboration server's modules (npm ci in server/)");
        let status = Command::new("npm")
            .args(["ci", "--no-audit", "--no-fund"])
            .current_dir(&server)
            .status()
            .map_err(|e| format!("cannot run npm (apt-get install nodejs npm): {e}"))?;
        if !status.success() {
            return Err(format!("npm ci in {} failed ({status})", server.display()));
        }
    }
    let tokens = server.join("tokens.txt");
    let own_tokens = args
        .iter()
        .any(|a| a == "--tokens" || a.starts_with("--tokens=") || a == "--config");
    if !own_tokens && !tokens.exists() {
        let token = new_token()?;
        std::fs::write(
            &tokens,
            format!(
                "# TOKEN [USER], one a line (written by cargo xtask serve)\n{token} walkedit\n"
            ),
        )
        .map_err(|e| format!("cannot write {}: {e}", tokens.display()))?;
        eprintln!(
            "xtask: wrote {} with one token; join with --token {token}",
            tokens.display()
        );
    }
    let mut command = Command::new("node");
    command.arg(server.join("server.mjs")).args(args);
    #[cfg(unix)]
    {
        // Become the server, so that Ctrl+C and SIGTERM reach it alone and it exits with its
        // own status once it has stored its documents.
        use std::os::unix::process::CommandExt;
        let error = command.exec();
        Err(format!("cannot run node (apt-get install nodejs): {error}"))
    }
    #[cfg(not(unix))]
    {
        let status = command
            .status()
            .map_err(|e| format!("cannot run node: {e}"))?;
        Ok(exit_code(status))
    }
}

/// A new random token: 16 bytes of the system's randomness, as hex.
fn new_token() -> Result<String, String> {
    use std::io::Read;
    let mut bytes = [0u8; 16];
    std::fs::File::open("/dev/urandom")
        .and_then(|mut f| f.read_exact(&mut bytes))
        .map_err(|e| format!("cannot read /dev/urandom for a token: {e}"))?;
    Ok(bytes.iter().map(|b| format!("{b:02x}")).collect())
}

/// Whether `npm ci` must run in `server`: no `node_modules/.package-lock.json` (npm writes it
/// at each install), or one older than `package-lock.json`.
fn modules_stale(server: &Path) -> bool {
    let modified = |file: PathBuf| std::fs::metadata(file).and_then(|m| m.modified()).ok();
    match (
        modified(server.join("node_modules/.package-lock.json")),
        modified(server.join("package-lock.json")),
    ) {
        (Some(installed), Some(lock)) => installed < lock,
        _ => true,
    }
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
    Ok(exit_code(status))
}

fn exit_code(status: std::process::ExitStatus) -> ExitCode {
    match status.code() {
        Some(0) => ExitCode::SUCCESS,
        Some(code) => ExitCode::from(u8::try_from(code).unwrap_or(1)),
        None => ExitCode::FAILURE,
    }
}
