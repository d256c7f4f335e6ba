//! The collaboration server (`server/server.mjs`, Hocuspocus) and Redis, started for a test.
//!
//! [`npm_ready`] installs the server's node modules once per test process (`npm ci` in
//! `server/` when `server/node_modules` is missing or older than `server/package-lock.json`).
//! [`HocuspocusServer::start`] runs the server on a free loopback port with the test's SQLite
//! file and tokens file, and waits for its `walkedit-server: listening on HOST:PORT` line; its
//! stdout and stderr are read by background threads into one log ([`HocuspocusServer::log`]),
//! so the pipes never fill. [`RedisServer::start`] runs a private, non-persistent
//! `redis-server` for tests of several server instances. Both are killed when dropped.
//! `cargo xtask setup` (and `cargo xtask test`) install Node.js, npm and `redis-server` when
//! their commands are missing.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;
use std::sync::{Arc, Mutex, OnceLock};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// The line the server prints to stdout once it listens, before `HOST:PORT`.
pub const LISTENING: &str = "walkedit-server: listening on ";

/// How long [`HocuspocusServer::start`] waits for the server to listen.
pub const START_TIMEOUT: Duration = Duration::from_secs(20);

/// The `server/` folder of the workspace.
pub fn server_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("the tests crate lives in the workspace")
        .join("server")
}

/// Installs the server's node modules when needed (once per process) and returns `server/`.
pub fn npm_ready() -> Result<PathBuf, String> {
    static READY: OnceLock<Result<PathBuf, String>> = OnceLock::new();
    READY.get_or_init(install_modules).clone()
}

fn install_modules() -> Result<PathBuf, String> {
    const HOW: &str =
        "install Node.js and npm (`cargo xtask setup`, or apt-get install nodejs npm)";
    let dir = server_dir();
    for command in ["node", "npm"] {
        let found = Command::new(command)
            .arg("--version")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success());
        if !found {
            return Err(format!("`{command} --version` failed: {HOW}"));
        }
    }
    if !modules_stale(&dir) {
        return Ok(dir);
    }
    let out = Command::new("npm")
        .args(["ci", "--no-audit", "--no-fund"])
        .current_dir(&dir)
        .stdin(Stdio::null())
        .output()
        .map_err(|e| format!("cannot run npm ci in {}: {e} ({HOW})", dir.display()))?;
    if out.status.success() {
        Ok(dir)
    } else {
        Err(format!(
            "npm ci in {} failed ({}):\n{}{}",
            dir.display(),
            out.status,
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        ))
    }
}

/// Whether `npm ci` must run in `server`: `node_modules/.package-lock.json`, which npm writes
/// at each install, is missing or older than `package-lock.json`.
pub fn modules_stale(server: &Path) -> bool {
    let modified = |file: PathBuf| std::fs::metadata(file).and_then(|m| m.modified()).ok();
    match (
        modified(server.join("node_modules/.package-lock.json")),
        modified(server.join("package-lock.json")),
    ) {
        (Some(installed), Some(lock)) => installed < lock,
        _ => true,
    }
}

/// A port on 127.0.0.1 that was free a moment ago (the system's choice of an unused one).
pub fn free_port() -> u16 {
    TcpListener::bind("127.0.0.1:0")
        .and_then(|listener| listener.local_addr())
        .expect("bind 127.0.0.1:0")
        .port()
}

/// Writes `dir/tokens.txt`, one `TOKEN USER` line per pair (`TOKEN` alone for an empty user).
pub fn write_tokens(dir: &Path, tokens: &[(&str, &str)]) -> PathBuf {
    let mut text = String::from("# written by the test\n");
    for (token, user) in tokens {
        text.push_str(token);
        if !user.is_empty() {
            text.push(' ');
            text.push_str(user);
        }
        text.push('\n');
    }
    std::fs::create_dir_all(dir).unwrap_or_else(|e| panic!("create {}: {e}", dir.display()));
    let path = dir.join("tokens.txt");
    std::fs::write(&path, text).unwrap_or_else(|e| panic!("write {}: {e}", path.display()));
    path
}

/// A new, empty folder for one test's files under the system's temporary folder, removed
/// when dropped (declare it before the servers that use it).
pub struct ScratchDir(PathBuf);

impl ScratchDir {
    /// Makes `walkedit-collab-PID-N-NAME` in the temporary folder, empty.
    pub fn new(name: &str) -> Self {
        static NEXT: AtomicUsize = AtomicUsize::new(0);
        let dir = std::env::temp_dir().join(format!(
            "walkedit-collab-{}-{}-{name}",
            std::process::id(),
            NEXT.fetch_add(1, Ordering::Relaxed)
        ));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("create {}: {e}", dir.display()));
        ScratchDir(dir)
    }
}

impl std::ops::Deref for ScratchDir {
    type Target = Path;

    fn deref(&self) -> &Path {
        &self.0
    }
}

impl Drop for ScratchDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// `node server/server.mjs`, once the modules are installed; add the server's flags.
pub fn server_command() -> Result<Command, String> {
    let dir = npm_ready()?;
    let mut command = Command::new("node");
    command.arg(dir.join("server.mjs")).stdin(Stdio::null());
    Ok(command)
}

/// Runs `command` to its end (killing it after `timeout`): its status, stdout and stderr.
pub fn run_until_exit(
    mut command: Command,
    timeout: Duration,
) -> Result<(ExitStatus, String, String), String> {
    let mut child = command
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start {command:?}: {e}"))?;
    let stdout = read_all(child.stdout.take());
    let stderr = read_all(child.stderr.take());
    let deadline = Instant::now() + timeout;
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) => break status,
            Ok(None) if Instant::now() < deadline => std::thread::sleep(Duration::from_millis(20)),
            _ => {
                let _ = child.kill();
                let _ = child.wait();
                return Err(format!("{command:?} still ran after {timeout:?}"));
            }
        }
    };
    let out = stdout.join().unwrap_or_default();
    let err = stderr.join().unwrap_or_default();
    Ok((status, out, err))
}

fn read_all(pipe: Option<impl Read + Send + 'static>) -> JoinHandle<String> {
    std::thread::spawn(move || {
        let mut text = String::new();
        if let Some(mut pipe) = pipe {
            let mut bytes = Vec::new();
            let _ = pipe.read_to_end(&mut bytes);
            text = String::from_utf8_lossy(&bytes).into_owned();
        }
        text
    })
}

/// How to start a [`HocuspocusServer`].
#[derive(Clone, Debug)]
pub struct ServerOptions {
    /// The port (`--port`); a free one on 127.0.0.1 when `None`.
    pub port: Option<u16>,
    /// The SQLite file the documents persist in (`--sqlite`).
    pub sqlite: PathBuf,
    /// The tokens file (`--tokens`), one `TOKEN [USER]` a line.
    pub tokens: PathBuf,
    /// A Redis URL, `redis://HOST:PORT` (`--redis`), to share documents between instances.
    pub redis: Option<String>,
    /// The address to listen on (`--host`); `server/config.json`'s (127.0.0.1) when `None`.
    pub host: Option<String>,
}

/// A running collaboration server, killed when dropped.
pub struct HocuspocusServer {
    child: Child,
    host: String,
    port: u16,
    log: Arc<Mutex<String>>,
    readers: Vec<JoinHandle<()>>,
}

impl HocuspocusServer {
    /// Starts `server/server.mjs` and waits (at most [`START_TIMEOUT`]) until it listens.
    pub fn start(opts: &ServerOptions) -> Result<Self, String> {
        let mut tries = 0;
        loop {
            match Self::start_on(opts, opts.port.unwrap_or_else(free_port)) {
                // Another process took the free port first: take another.
                Err(error) if opts.port.is_none() && error.contains("EADDRINUSE") && tries < 3 => {
                    tries += 1;
                }
                result => return result,
            }
        }
    }

    fn start_on(opts: &ServerOptions, port: u16) -> Result<Self, String> {
        let mut command = server_command()?;
        command
            .arg("--port")
            .arg(port.to_string())
            .arg("--sqlite")
            .arg(&opts.sqlite)
            .arg("--tokens")
            .arg(&opts.tokens);
        if let Some(redis) = &opts.redis {
            command.arg("--redis").arg(redis);
        }
        if let Some(host) = &opts.host {
            command.arg("--host").arg(host);
        }
        let mut child = command
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| format!("cannot start the server ({command:?}): {e}"))?;
        let log = Arc::new(Mutex::new(String::new()));
        let (listening, heard) = mpsc::channel();
        let readers = vec![
            read_lines(child.stdout.take(), Arc::clone(&log), Some(listening)),
            read_lines(child.stderr.take(), Arc::clone(&log), None),
        ];
        let mut server = HocuspocusServer {
            child,
            host: String::new(),
            port,
            log,
            readers,
        };
        let deadline = Instant::now() + START_TIMEOUT;
        loop {
            match heard.recv_timeout(Duration::from_millis(50)) {
                Ok(address) => {
                    let (host, port) = parse_address(&address)
                        .ok_or_else(|| format!("odd listening line: {address}"))?;
                    server.host = host;
                    server.port = port;
                    return Ok(server);
                }
                Err(mpsc::RecvTimeoutError::Disconnected)
                | Err(mpsc::RecvTimeoutError::Timeout)
                    if server.child.try_wait().ok().flatten().is_some() =>
                {
                    let status = server.child.wait().map_err(|e| e.to_string())?;
                    for reader in server.readers.drain(..) {
                        let _ = reader.join();
                    }
                    return Err(format!(
                        "the server exited ({status}) before listening; its log:\n{}",
                        server.log()
                    ));
                }
                Err(_) if Instant::now() >= deadline => {
                    return Err(format!(
                        "the server did not listen within {START_TIMEOUT:?}; its log:\n{}",
                        server.log()
                    ));
                }
                Err(mpsc::RecvTimeoutError::Disconnected) => {
                    std::thread::sleep(Duration::from_millis(50));
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {}
            }
        }
    }

    /// The port it listens on.
    pub fn port(&self) -> u16 {
        self.port
    }

    /// The host it reported listening on (`127.0.0.1` unless told otherwise).
    pub fn host(&self) -> &str {
        &self.host
    }

    /// The server process's id.
    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// The URL a client joins document `doc` with: `ws://127.0.0.1:PORT/DOC`.
    pub fn url(&self, doc: &str) -> String {
        let host = match self.host.as_str() {
            "" | "0.0.0.0" | "[::]" => "127.0.0.1",
            host => host,
        };
        format!("ws://{host}:{}/{doc}", self.port)
    }

    /// Everything it has printed so far, stdout and stderr, line by line.
    pub fn log(&self) -> String {
        self.log.lock().map(|log| log.clone()).unwrap_or_default()
    }

    /// Kills it with SIGKILL (nothing stored on the way out) and waits for it.
    pub fn kill9(&mut self) -> Option<ExitStatus> {
        let _ = self.child.kill();
        self.finish()
    }

    /// Sends SIGTERM (the server stores its documents, then exits 0) and waits for it, at most
    /// 15 s before killing it. Returns its exit status.
    pub fn stop(&mut self) -> Option<ExitStatus> {
        if self.child.try_wait().ok().flatten().is_none() {
            let _ = Command::new("kill")
                .args(["-TERM", &self.child.id().to_string()])
                .status();
            let deadline = Instant::now() + Duration::from_secs(15);
            while self.child.try_wait().ok().flatten().is_none() && Instant::now() < deadline {
                std::thread::sleep(Duration::from_millis(20));
            }
            let _ = self.child.kill();
        }
        self.finish()
    }

    fn finish(&mut self) -> Option<ExitStatus> {
        let status = self.child.wait().ok();
        for reader in self.readers.drain(..) {
            let _ = reader.join();
        }
        status
    }
}

impl Drop for HocuspocusServer {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn parse_address(address: &str) -> Option<(String, u16)> {
    let (host, port) = address.trim().rsplit_once(':')?;
    Some((host.to_string(), port.parse().ok()?))
}

/// Copies `pipe`'s lines into `log`; sends what follows [`LISTENING`] to `listening`.
fn read_lines(
    pipe: Option<impl Read + Send + 'static>,
    log: Arc<Mutex<String>>,
    listening: Option<mpsc::Sender<String>>,
) -> JoinHandle<()> {
    std::thread::spawn(move || {
        let Some(pipe) = pipe else { return };
        for line in BufReader::new(pipe).lines() {
            let Ok(line) = line else { break };
            if let (Some(address), Some(tx)) = (line.strip_prefix(LISTENING), &listening) {
                let _ = tx.send(address.to_string());
            }
            if let Ok(mut log) = log.lock() {
                log.push_str(&line);
                log.push('\n');
            }
        }
    })
}

/// A private `redis-server` on a free loopback port, without persistence; killed when dropped.
pub struct RedisServer {
    child: Child,
    port: u16,
    log: Arc<Mutex<String>>,
}

impl RedisServer {
    /// Starts `redis-server` and waits (at most 10 s) until it accepts connections.
    pub fn start() -> Result<Self, String> {
        let port = free_port();
        let mut child = Command::new("redis-server")
            .args(["--port", &port.to_string(), "--bind", "127.0.0.1"])
            .args(["--save", "", "--appendonly", "no"])
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| {
                format!(
                    "cannot start redis-server: {e} (`cargo xtask setup`, or apt-get install \
                     redis-server)"
                )
            })?;
        let log = Arc::new(Mutex::new(String::new()));
        let readers = [
            read_lines(child.stdout.take(), Arc::clone(&log), None),
            read_lines(child.stderr.take(), Arc::clone(&log), None),
        ];
        let mut redis = RedisServer { child, port, log };
        let deadline = Instant::now() + Duration::from_secs(10);
        loop {
            if TcpStream::connect(("127.0.0.1", port)).is_ok() {
                return Ok(redis);
            }
            if let Ok(Some(status)) = redis.child.try_wait() {
                for reader in readers {
                    let _ = reader.join();
                }
                return Err(format!(
                    "redis-server exited ({status}) on port {port}; its log:\n{}",
                    redis.log()
                ));
            }
            if Instant::now() >= deadline {
                return Err(format!(
                    "redis-server did not listen on port {port} within 10 s"
                ));
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// Its port.
    pub fn port(&self) -> u16 {
        self.port
    }

    /// Everything it has printed so far.
    pub fn log(&self) -> String {
        self.log.lock().map(|log| log.clone()).unwrap_or_default()
    }

    /// Its URL, `redis://127.0.0.1:PORT`, for [`ServerOptions::redis`].
    pub fn url(&self) -> String {
        format!("redis://127.0.0.1:{}", self.port)
    }

    /// Sends one command (e.g. `["CLIENT", "LIST"]`) and returns a simple, integer or bulk
    /// string reply as text; an error reply is `Err`.
    pub fn query(&self, args: &[&str]) -> Result<String, String> {
        let mut stream = TcpStream::connect(("127.0.0.1", self.port)).map_err(|e| e.to_string())?;
        stream
            .set_read_timeout(Some(Duration::from_secs(5)))
            .map_err(|e| e.to_string())?;
        let mut request = format!("*{}\r\n", args.len());
        for arg in args {
            request.push_str(&format!("${}\r\n{arg}\r\n", arg.len()));
        }
        stream
            .write_all(request.as_bytes())
            .map_err(|e| e.to_string())?;
        let mut reader = BufReader::new(stream);
        let mut line = String::new();
        reader.read_line(&mut line).map_err(|e| e.to_string())?;
        let line = line.trim_end();
        match line.split_at_checked(1) {
            Some(("+" | ":", rest)) => Ok(rest.to_string()),
            Some(("-", rest)) => Err(rest.to_string()),
            Some(("$", len)) => {
                let len: usize = len.parse().map_err(|_| format!("odd reply {line}"))?;
                let mut bytes = vec![0; len + 2];
                reader.read_exact(&mut bytes).map_err(|e| e.to_string())?;
                bytes.truncate(len);
                Ok(String::from_utf8_lossy(&bytes).into_owned())
            }
            _ => Err(format!("unsupported reply {line:?}")),
        }
    }
}

impl Drop for RedisServer {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}
