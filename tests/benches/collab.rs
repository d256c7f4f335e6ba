//! Collaboration figures (issue 20), on loopback against the real Hocuspocus server:
//!
//! 1. **Latency**: from the frame in which one client commits a gesture (`selection.offset`
//!    on `bin2`, sent at the end of that frame) to the end of the frame in which another
//!    client has the object at its new pose. 200 gestures, five a second.
//! 2. **Load**: 16 clients, each committing 2 gestures a second on an object of its own for
//!    60 s (`COLLAB_LOAD_SECONDS` overrides), and one observer measuring the same latency;
//!    then every client must converge to one shared hash.
//! 3. **Cost per frame**: the observer's own collaboration work each frame (pumping the
//!    socket, applying, sending its presence: `before_frame` + `after_frame`) and its whole
//!    frame, idle (nothing arriving) and while receiving the load.
//!
//! Every client runs its frames at 64 Hz on its own thread, as the editor does. Run with
//! `cargo bench -p walkedit-tests --bench collab`.

use std::path::{Path, PathBuf};
use std::sync::mpsc::{channel, Sender};
use std::sync::{Arc, Barrier};
use std::time::{Duration, Instant};

use glam::Vec3;
use walkedit::app::App;
use walkedit::collab::{Collaboration, Join};
use walkedit::input::{Button, CameraMode, CameraPose, Event, Mods};
use walkedit::replay::state_now;
use walkedit_engine::database::load_path;
use walkedit_engine::progress::Silent;
use walkedit_tests::collab_server::{write_tokens, HocuspocusServer, ServerOptions};

/// One app frame.
const FRAME: Duration = Duration::from_micros(15_625);

/// The bench's building: a 12 m × 8 m room with 16 crates on the floor, in a 4 × 4 grid.
fn write_scene(dir: &Path) -> std::path::PathBuf {
    let mut text = String::from(
        "storey ground 0 3\nwall 0 0 12 0\nwall 12 0 12 8\nwall 12 8 0 8\nwall 0 8 0 0\n\
         slab 0 0 12 8\nbox crate 0.4 0.4 0.4\n",
    );
    for i in 0..16 {
        let (x, y) = crate_at(i);
        text.push_str(&format!("instance crate{i} crate translate {x} {y} 0\n"));
    }
    let path = dir.join("crates.walk");
    std::fs::write(&path, text).expect("the scene is written");
    path
}

/// Where crate `i` stands.
fn crate_at(i: usize) -> (f32, f32) {
    (1.5 + 3.0 * (i % 4) as f32, 1.5 + 1.8 * (i / 4) as f32)
}

/// Crate `i`'s name, the top point to click it, and an eye that sees it.
fn mover(i: usize) -> (String, [f32; 3], Vec3) {
    let (x, y) = crate_at(i);
    (format!("crate{i}"), [x, y, 0.4], Vec3::new(x, y - 1.2, 1.6))
}

/// The camera at `eye`, looking along +Y and 35° down.
fn pose(eye: Vec3) -> CameraPose {
    CameraPose {
        eye,
        yaw_deg: 90.0,
        pitch_deg: -35.0,
        fov_y_deg: 60.0,
        mode: CameraMode::Fly,
    }
}

/// A client: the app and its collaboration.
struct Client {
    app: App,
    collab: Collaboration,
}

impl Client {
    /// Loads the scene and joins `url` as `user`, once installed and settled.
    fn join(scene: &Path, url: &str, user: &str, token: &str, eye: Vec3) -> Self {
        let (db, _) = load_path(scene, &mut Silent).expect("the scene loads");
        let mut app = App::builder(db, (320, 240), pose(eye))
            .bundled_plugins()
            .build()
            .expect("the app builds");
        let join = Join {
            url: url.to_owned(),
            user: user.to_owned(),
            token: Some(token.to_owned()),
        };
        let mut collab = Collaboration::start(&join, &mut app).expect("joins");
        let start = Instant::now();
        while !(collab.is_installed() && collab.is_settled()) {
            assert!(
                start.elapsed() < Duration::from_secs(60),
                "{user} never synced"
            );
            collab.before_frame(&mut app).expect("not refused");
            if collab.is_installed() {
                app.step(&[]);
                collab.after_frame(&mut app, true);
            }
            collab.wait(Duration::from_millis(5));
        }
        Self { app, collab }
    }

    /// One frame with `events`; returns the collaboration's own work and the whole frame.
    fn frame(&mut self, events: &[Event]) -> (Duration, Duration) {
        let start = Instant::now();
        self.collab
            .before_frame(&mut self.app)
            .expect("not refused");
        let pumped = start.elapsed();
        self.app.step(events);
        let after = Instant::now();
        self.collab.after_frame(&mut self.app, false);
        let own = pumped + after.elapsed();
        (own, start.elapsed())
    }

    /// Runs frames until the next 64 Hz tick after `start`.
    fn pace(&mut self, start: Instant) {
        while start.elapsed() < FRAME {
            self.collab.wait(FRAME.saturating_sub(start.elapsed()));
        }
    }

    /// Selects what is at `at` (a shift-click).
    fn select(&mut self, at: [f32; 3]) {
        let none = Mods::default();
        let shift = Mods {
            shift: true,
            ..Mods::default()
        };
        self.frame(&[
            Event::PointerWorld(Vec3::from_array(at)),
            Event::Down(Button::Left, shift),
            Event::Up(Button::Left, none),
        ]);
        for _ in 0..4 {
            self.frame(&[]);
        }
    }

    /// Where `name` is.
    fn position(&self, name: &str) -> Option<Vec3> {
        let objects = self.app.objects();
        let e = objects.named(name)?;
        objects.placement(e).map(|p| Vec3::from(p.translation))
    }
}

/// The median and 99th percentile of `samples` (ms).
fn percentiles(samples: &mut [f64]) -> (f64, f64) {
    samples.sort_by(f64::total_cmp);
    let at = |q: f64| samples[((samples.len() - 1) as f64 * q).round() as usize];
    (at(0.5), at(0.99))
}

/// Who a client is: its user number and its eye.
#[derive(Clone)]
struct Who {
    scene: PathBuf,
    url: String,
    user: usize,
    eye: Vec3,
}

impl Who {
    fn join(&self) -> Client {
        Client::join(
            &self.scene,
            &self.url,
            &format!("u{}", self.user),
            &format!("t{}", self.user),
            self.eye,
        )
    }
}

/// Runs frames until the client is settled and its peers have been quiet for half a second;
/// returns its shared hash.
fn settle(client: &mut Client) -> u64 {
    let start = Instant::now();
    loop {
        let t = Instant::now();
        client.frame(&[]);
        if client.collab.is_settled() && client.collab.quiet_for() > Duration::from_millis(500) {
            return state_now(&client.app).shared_hash();
        }
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "a client did not settle"
        );
        client.pace(t);
    }
}

/// A committer, on its own thread: joins, selects `object` and moves it back and forth
/// `per_second` times a second for `seconds`, telling `commits` when each gesture was sent;
/// then settles and returns its shared hash.
fn committer(
    who: &Who,
    object: (String, [f32; 3]),
    (per_second, seconds): (f64, f64),
    commits: &Sender<(String, Vec3, Instant)>,
    (start, done): (&Barrier, &Barrier),
) -> u64 {
    let mut client = who.join();
    client.select(object.1);
    start.wait();
    let begun = Instant::now();
    let every = Duration::from_secs_f64(1.0 / per_second);
    let mut next = begun + every;
    let mut sign = 1.0f32;
    while begun.elapsed().as_secs_f64() < seconds {
        let t = Instant::now();
        if t >= next {
            next += every;
            let command = format!("selection.offset={},0,0", 0.01 * sign);
            sign = -sign;
            client.frame(&[Event::Command(command)]);
            if let Some(p) = client.position(&object.0) {
                let _ = commits.send((object.0.clone(), p, Instant::now()));
            }
        } else {
            client.frame(&[]);
        }
        client.pace(t);
    }
    // Every client settles once all have stopped committing.
    done.wait();
    settle(&mut client)
}

fn main() {
    let dir = std::env::temp_dir().join(format!("walkedit-collab-bench-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    let scene = write_scene(&dir);
    let users: Vec<(String, String)> = (0..24)
        .map(|i| (format!("t{i}"), format!("u{i}")))
        .collect();
    let pairs: Vec<(&str, &str)> = users
        .iter()
        .map(|(t, u)| (t.as_str(), u.as_str()))
        .collect();
    let tokens = write_tokens(&dir, &pairs);
    let server = HocuspocusServer::start(&ServerOptions {
        port: None,
        sqlite: dir.join("bench.sqlite"),
        tokens,
        redis: None,
        host: None,
    })
    .expect("the Hocuspocus server starts");
    let load_seconds: f64 = std::env::var("COLLAB_LOAD_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(60.0);
    let eye = Vec3::new(6.0, 0.5, 2.0);
    let who = |url: &str, user: usize, eye: Vec3| Who {
        scene: scene.clone(),
        url: url.to_owned(),
        user,
        eye,
    };
    let join = |url: &str, user: usize, eye: Vec3| who(url, user, eye).join();

    // 1. Latency between two clients.
    let url = server.url("latency");
    let observer = join(&url, 0, eye);
    let (name, at, mover_eye) = mover(0);
    let moving = who(&url, 1, mover_eye);
    let (mut latency, mut own, mut whole) =
        measure(observer, vec![(moving, (name, at))], 5.0, 40.0);
    let (median, p99) = percentiles(&mut latency);
    println!(
        "latency (2 clients, {} gestures): median {median:.2} ms, p99 {p99:.2} ms",
        latency.len()
    );
    let (own_median, _) = percentiles(&mut own);
    let (frame_median, _) = percentiles(&mut whole);
    println!(
        "observer receiving 5 gestures/s: own {own_median:.3} ms, frame {frame_median:.3} ms (medians)"
    );

    // 3. Cost per frame: a client that never joined (the baseline), then one joined with
    // nothing arriving.
    let (db, _) = load_path(&scene, &mut Silent).expect("the scene loads");
    let mut alone = App::builder(db, (320, 240), pose(eye))
        .bundled_plugins()
        .build()
        .expect("the app builds");
    let mut whole = Vec::new();
    for _ in 0..640 {
        let t = Instant::now();
        alone.step(&[]);
        whole.push(t.elapsed().as_secs_f64() * 1e3);
        while t.elapsed() < FRAME {
            std::thread::sleep(Duration::from_micros(200));
        }
    }
    let (frame_median, _) = percentiles(&mut whole);
    println!("unjoined client (640 frames): frame {frame_median:.3} ms (median)");
    let url = server.url("idle");
    let mut idle = join(&url, 2, eye);
    let mut own = Vec::new();
    let mut whole = Vec::new();
    for _ in 0..640 {
        let t = Instant::now();
        let (o, f) = idle.frame(&[]);
        own.push(o.as_secs_f64() * 1e3);
        whole.push(f.as_secs_f64() * 1e3);
        idle.pace(t);
    }
    let (own_median, _) = percentiles(&mut own);
    let (frame_median, _) = percentiles(&mut whole);
    println!(
        "idle client (640 frames): own {own_median:.3} ms, frame {frame_median:.3} ms (medians)"
    );

    // 2. 16 clients, 2 gestures a second each.
    let url = server.url("load");
    let observer = join(&url, 3, eye);
    let movers: Vec<(Who, (String, [f32; 3]))> = (0..16)
        .map(|i| {
            let (name, at, eye) = mover(i);
            (who(&url, i + 4, eye), (name, at))
        })
        .collect();
    let (mut latency, mut own, mut whole) = measure(observer, movers, 2.0, load_seconds);
    let (median, p99) = percentiles(&mut latency);
    println!(
        "latency under load (16 clients x 2 gestures/s for {load_seconds} s, {} samples): median {median:.2} ms, p99 {p99:.2} ms",
        latency.len()
    );
    let (own_median, own_p99) = percentiles(&mut own);
    let (frame_median, frame_p99) = percentiles(&mut whole);
    println!(
        "observer receiving the load: own {own_median:.3} ms (p99 {own_p99:.3}), frame {frame_median:.3} ms (p99 {frame_p99:.3})"
    );
    drop(server);
}

/// Runs `movers` committing `per_second` gestures a second each for `seconds` while
/// `observer` runs its frames; returns the latencies the observer saw (ms) and its own work
/// and whole frame times (ms). Checks that every client converged to one shared hash.
fn measure(
    mut observer: Client,
    movers: Vec<(Who, (String, [f32; 3]))>,
    per_second: f64,
    seconds: f64,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (commits, committed) = channel();
    let start = Arc::new(Barrier::new(movers.len() + 1));
    let done = Arc::new(Barrier::new(movers.len() + 1));
    let handles: Vec<_> = movers
        .into_iter()
        .map(|(who, object)| {
            let commits = commits.clone();
            let (start, done) = (Arc::clone(&start), Arc::clone(&done));
            std::thread::spawn(move || {
                committer(
                    &who,
                    object,
                    (per_second, seconds),
                    &commits,
                    (&start, &done),
                )
            })
        })
        .collect();
    drop(commits);
    start.wait();
    let mut pending: Vec<(String, Vec3, Instant)> = Vec::new();
    let mut latency = Vec::new();
    let mut own = Vec::new();
    let mut whole = Vec::new();
    let begun = Instant::now();
    while begun.elapsed().as_secs_f64() < seconds + 2.0 {
        let t = Instant::now();
        let (o, f) = observer.frame(&[]);
        own.push(o.as_secs_f64() * 1e3);
        whole.push(f.as_secs_f64() * 1e3);
        pending.extend(committed.try_iter());
        pending.retain(|(name, at, sent)| match observer.position(name) {
            Some(p) if (p - *at).length() < 1e-5 => {
                latency.push(sent.elapsed().as_secs_f64() * 1e3);
                false
            }
            _ => sent.elapsed() < Duration::from_secs(10),
        });
        observer.pace(t);
    }
    done.wait();
    let mut hashes = vec![settle(&mut observer)];
    hashes.extend(handles.into_iter().map(|h| h.join().expect("a mover")));
    assert!(
        hashes.windows(2).all(|w| w[0] == w[1]),
        "the clients differ: {hashes:x?}"
    );
    println!(
        "{} clients converged to shared hash {:016x}",
        hashes.len(),
        hashes[0]
    );
    (latency, own, whole)
}
