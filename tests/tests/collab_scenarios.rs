//! Several users in one building (issue 20): headless clients (`walkedit replay … --join`, run
//! in threads through `walkedit::replay::play`) edit `grouping-desk` at the same time through
//! a real Hocuspocus server started on a free 127.0.0.1 port, and every client must end with
//! the same shared state, with nothing in the air and nothing inside another.

use std::path::{Path, PathBuf};
use std::thread::JoinHandle;

use glam::Vec3;
use walkedit::collab::Join;
use walkedit::replay::{play, Failure, Played, Replay, Source};
use walkedit::session::state::{ObjectState, StateDoc};
use walkedit_tests::blockworld::interpenetrating;
use walkedit_tests::collab_server::{write_tokens, HocuspocusServer, RedisServer, ServerOptions};
use walkedit_tests::scenario::{command, down, frame, pointer, session, up};

/// The scene: a desk with cups and books on it, bins on the floor.
fn scene() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/grouping-desk.walk")
}

/// Where the desk, `bin2` and `cup1` can be clicked, and eyes that see them.
const DESK: Vec3 = Vec3::new(3.7, 3.0, 0.75);
const CUP1: Vec3 = Vec3::new(2.4, 2.8, 0.85);
const BIN2: Vec3 = Vec3::new(6.0, 5.0, 0.4);
const BIN1: Vec3 = Vec3::new(1.0, 1.0, 0.4);
const BIN3: Vec3 = Vec3::new(5.0, 1.0, 0.4);

/// A scratch folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("walkedit-collab-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

/// A server on a free port with its SQLite file and tokens in `dir`.
fn server(dir: &Path, redis: Option<String>) -> HocuspocusServer {
    std::fs::create_dir_all(dir).expect("the server's folder");
    let tokens = write_tokens(
        dir,
        &[
            ("ada-token", "ada"),
            ("bob-token", "bob"),
            ("cy-token", "cy"),
            ("dee-token", "dee"),
        ],
    );
    HocuspocusServer::start(&ServerOptions {
        port: None,
        sqlite: dir.join("walkedit.sqlite"),
        tokens,
        redis,
        host: None,
    })
    .expect("the Hocuspocus server starts (npm ci in server/ needs node and npm)")
}

/// The camera jumping to [`eye_for`] `at`.
fn look_at(at: Vec3) -> String {
    let e = eye_for(at);
    format!(
        "{{ \"camera\": {{ \"eye\": [{}, {}, {}], \"yaw_deg\": 90, \"pitch_deg\": -35, \"fov_y_deg\": 60, \"mode\": \"fly\" }} }}",
        e.x, e.y, e.z
    )
}

/// One client's session frames: wait `wait` frames, look at `at` and select what is there,
/// then each command with `gap` idle frames after it.
fn gestures(wait: usize, at: Vec3, commands: &[&str], gap: usize) -> Vec<String> {
    let mut frames = vec![frame(&[]); wait];
    frames.push(frame(&[look_at(at)]));
    frames.push(frame(&[pointer(at), down("left", &["shift"]), up("left")]));
    frames.extend(vec![frame(&[]); 4]);
    for c in commands {
        frames.push(frame(&[command(c)]));
        frames.extend(vec![frame(&[]); gap]);
    }
    frames
}

/// An eye inside the room, south of `at`, that looks down on it at about 30° (the sessions
/// look along +Y, 35° down).
fn eye_for(at: Vec3) -> Vec3 {
    let y = (at.y - 2.5).max(0.2);
    Vec3::new(at.x, y, at.z + 0.6 * (at.y - y))
}

/// A headless client playing `frames` as `user` (token `<user>-token`) on `url`, waiting for
/// `peers` others first; in a thread.
fn client(
    dir: &Path,
    url: &str,
    user: &str,
    token: &str,
    peers: usize,
    eye: Vec3,
    frames: &[String],
) -> JoinHandle<Result<Played, Failure>> {
    client_on(&scene(), dir, url, (user, token), peers, eye, frames)
}

/// [`client`] on another scene file.
fn client_on(
    scene: &Path,
    dir: &Path,
    url: &str,
    (user, token): (&str, &str),
    peers: usize,
    eye: Vec3,
    frames: &[String],
) -> JoinHandle<Result<Played, Failure>> {
    let path = dir.join(format!("{user}.json"));
    std::fs::write(&path, session(eye, 90.0, -35.0, frames)).expect("a session file");
    let replay = Replay {
        scene: Source::File(scene.to_path_buf()),
        session: path,
        state: None,
        plugins: Vec::new(),
        frames: None,
        every: 1,
        hashes: None,
        join: Some(Join {
            url: url.to_owned(),
            user: user.to_owned(),
            token: Some(token.to_owned()),
        }),
        peers,
    };
    std::thread::spawn(move || play(&replay))
}

/// The client's result, or a failure naming the user.
fn finished(user: &str, handle: JoinHandle<Result<Played, Failure>>) -> Played {
    match handle.join().expect("the client thread ends") {
        Ok(played) => played,
        Err(Failure(status, why)) => panic!("{user}: exit {status}: {why}"),
    }
}

/// An object of a state by name.
fn object<'a>(state: &'a StateDoc, name: &str) -> &'a ObjectState {
    state
        .objects
        .iter()
        .find(|o| o.name == name)
        .unwrap_or_else(|| panic!("no object {name}"))
}

/// The placed objects whose bottom is neither on the floor nor on the top of an object under
/// it (within 1 cm): objects left in the air.
fn floating(played: &Played) -> Vec<String> {
    let objects = played.app.objects();
    let boxes: Vec<(String, walkedit_engine::geom::Aabb)> = objects
        .iter()
        .filter(|&e| objects.is_tangible(e))
        .filter_map(|e| Some((objects.name(e).to_owned(), objects.bounds(e)?)))
        .collect();
    boxes
        .iter()
        .filter(|(_, b)| {
            let on_floor = b.min.z.abs() < 0.01;
            let on_something = boxes.iter().any(|(_, under)| {
                (under.max.z - b.min.z).abs() < 0.01
                    && under.min.x < b.max.x
                    && b.min.x < under.max.x
                    && under.min.y < b.max.y
                    && b.min.y < under.max.y
            });
            !(on_floor || on_something)
        })
        .map(|(n, _)| n.clone())
        .collect()
}

/// Every client ended with one shared state, nothing floats and nothing interpenetrates.
fn assert_converged(clients: &[(&str, &Played)]) {
    let (first, reference) = clients[0];
    let hash = reference
        .state
        .shared_hash
        .expect("a joined state has a shared hash");
    for (user, played) in clients {
        assert_eq!(
            played.state.shared_hash,
            Some(hash),
            "{user} and {first} differ: {:#?}",
            played
                .state
                .objects
                .iter()
                .zip(&reference.state.objects)
                .filter(|(a, b)| a.position != b.position || a.stowed != b.stowed)
                .map(|(a, b)| (&a.name, a.position, b.position))
                .collect::<Vec<_>>()
        );
        assert_eq!(
            floating(played),
            Vec::<String>::new(),
            "{user}: objects in the air"
        );
        assert_eq!(
            interpenetrating(&played.app, None),
            Vec::new(),
            "{user}: objects inside others"
        );
    }
}

#[test]
fn three_clients_editing_different_objects_the_same_object_and_a_table_and_its_cup_converge() {
    let dir = scratch("three");
    let server = server(&dir, None);
    let url = server.url("desk");
    // ada moves the desk; bob slides cup1 along it at the same moment; cy moves the desk
    // too (the same object), then bin2 (another object).
    let ada = client(
        &dir,
        &url,
        "ada",
        "ada-token",
        2,
        eye_for(DESK),
        &gestures(2, DESK, &["selection.offset=0,1,0"], 40),
    );
    let bob = client(
        &dir,
        &url,
        "bob",
        "bob-token",
        2,
        eye_for(CUP1),
        &gestures(2, CUP1, &["selection.offset=0.1,0,0"], 40),
    );
    let cy_frames = {
        let mut f = gestures(2, DESK, &["selection.offset=1,0,0"], 30);
        f.extend(gestures(0, BIN2, &["selection.offset=-1,0,0"], 30));
        f
    };
    let cy = client(&dir, &url, "cy", "cy-token", 2, eye_for(DESK), &cy_frames);
    let (ada, bob, cy) = (
        finished("ada", ada),
        finished("bob", bob),
        finished("cy", cy),
    );
    assert_converged(&[("ada", &ada), ("bob", &bob), ("cy", &cy)]);
    let s = &ada.state;
    let desk = object(s, "desk1").position;
    assert!(
        desk == Vec3::new(3.0, 4.0, 0.0) || desk == Vec3::new(4.0, 3.0, 0.0),
        "one of the two moves of the desk won: {desk}"
    );
    // bob's cup kept its move along the desk, wherever the desk went.
    let cup = object(s, "cup1").position - desk;
    assert!(
        (cup - Vec3::new(-0.5, -0.2, 0.75)).length() < 1e-4,
        "cup1 on the desk at {cup}"
    );
    let cup2 = object(s, "cup2").position - desk;
    assert!(
        (cup2 - Vec3::new(-0.4, -0.2, 0.75)).length() < 1e-4,
        "cup2 rode along: {cup2}"
    );
    assert_eq!(object(s, "bin2").position, Vec3::new(5.0, 5.0, 0.0));
    // Each lists the users still present when it ended, where their eyes were; the first
    // to end saw both others.
    let all = [("ada", &ada), ("bob", &bob), ("cy", &cy)];
    for (user, played) in all {
        for peer in &played.state.peers {
            let (_, them) = all
                .iter()
                .find(|(u, _)| *u == peer.user)
                .unwrap_or_else(|| panic!("{user} lists an unknown peer {}", peer.user));
            assert_ne!(peer.user, user, "{user} lists itself");
            assert_eq!(
                peer.eye, them.state.avatar.eye,
                "{user} sees {} at its eye",
                peer.user
            );
        }
    }
    let most = all.iter().map(|(_, p)| p.state.peers.len()).max();
    assert_eq!(most, Some(2), "the first to end saw both others");

    // A fourth client joining late gets the same state.
    let dee = finished(
        "dee",
        client(
            &dir,
            &url,
            "dee",
            "dee-token",
            0,
            eye_for(DESK),
            &[frame(&[])],
        ),
    );
    assert_converged(&[("ada", &ada), ("dee", &dee)]);
    drop(server);
}

#[test]
fn a_client_with_a_bad_token_is_refused_and_receives_nothing() {
    let dir = scratch("token");
    let server = server(&dir, None);
    let url = server.url("desk");
    let ada = finished(
        "ada",
        client(
            &dir,
            &url,
            "ada",
            "ada-token",
            0,
            eye_for(BIN2),
            &gestures(0, BIN2, &["selection.offset=-1,0,0"], 5),
        ),
    );
    let bad = client(
        &dir,
        &url,
        "eve",
        "not-a-token",
        0,
        eye_for(BIN2),
        &[frame(&[])],
    );
    let Err(Failure(status, why)) = bad.join().expect("the thread ends") else {
        panic!("a bad token was let in");
    };
    assert_eq!(status, 2);
    assert!(why.contains("refused the token"), "{why}");
    // The server's log names the refusal, never the token.
    let log = server.log();
    assert!(log.contains("refused") || log.contains("denied"), "{log}");
    assert!(
        !log.contains("not-a-token"),
        "the token is not logged: {log}"
    );
    assert_eq!(
        object(&ada.state, "bin2").position,
        Vec3::new(5.0, 5.0, 0.0)
    );
}

#[test]
fn a_client_whose_scene_files_differ_is_refused_with_the_files_named() {
    let dir = scratch("files");
    let server = server(&dir, None);
    let url = server.url("desk");
    let ours = dir.join("ours");
    let theirs = dir.join("theirs");
    let text = std::fs::read_to_string(scene()).expect("the scene");
    for (folder, text) in [
        (&ours, text.clone()),
        (
            &theirs,
            text.replace("bin3 bin translate 5 1 0", "bin3 bin translate 5 2 0"),
        ),
    ] {
        std::fs::create_dir_all(folder).expect("a folder");
        std::fs::write(folder.join("grouping-desk.walk"), text).expect("the copy");
    }
    let ada = client_on(
        &ours.join("grouping-desk.walk"),
        &dir,
        &url,
        ("ada", "ada-token"),
        0,
        eye_for(BIN2),
        &[frame(&[])],
    );
    finished("ada", ada);
    let bob = client_on(
        &theirs.join("grouping-desk.walk"),
        &dir,
        &url,
        ("bob", "bob-token"),
        0,
        eye_for(BIN2),
        &[frame(&[])],
    );
    let Err(Failure(status, why)) = bob.join().expect("the thread ends") else {
        panic!("a client with other files was let in");
    };
    assert_eq!(status, 2);
    assert!(why.contains("grouping-desk.walk: differs"), "{why}");
}

#[test]
fn undo_undoes_only_ones_own_gestures_when_interleaved_with_a_peers() {
    let dir = scratch("undo");
    let server = server(&dir, None);
    let url = server.url("desk");
    // ada moves bin1, then (after bob moved the desk and bin2) undoes twice: her bin1 move
    // goes back, the desk she then moved... stays where bob put it later.
    let mut ada_frames = gestures(2, BIN1, &["selection.offset=0.5,0,0"], 10);
    ada_frames.extend(gestures(0, DESK, &["selection.offset=0,0.5,0"], 150));
    ada_frames.push(frame(&[command("undo")]));
    ada_frames.extend(vec![frame(&[]); 10]);
    ada_frames.push(frame(&[command("undo")]));
    ada_frames.extend(vec![frame(&[]); 20]);
    // The desk is under (3.7, 3.3) before and after ada's move.
    let mut bob_frames = gestures(
        70,
        Vec3::new(3.7, 3.3, 0.75),
        &["selection.offset=1,0,0"],
        5,
    );
    bob_frames.extend(gestures(0, BIN2, &["selection.offset=-1,0,0"], 20));
    let ada = client(
        &dir,
        &url,
        "ada",
        "ada-token",
        1,
        eye_for(BIN1),
        &ada_frames,
    );
    let bob = client(
        &dir,
        &url,
        "bob",
        "bob-token",
        1,
        eye_for(DESK),
        &bob_frames,
    );
    let (ada, bob) = (finished("ada", ada), finished("bob", bob));
    assert_converged(&[("ada", &ada), ("bob", &bob)]);
    let s = &ada.state;
    assert_eq!(
        object(s, "bin1").position,
        Vec3::new(1.0, 1.0, 0.0),
        "ada's own move undone"
    );
    assert_eq!(
        object(s, "bin2").position,
        Vec3::new(5.0, 5.0, 0.0),
        "bob's move kept"
    );
    assert_eq!(
        object(s, "desk1").position,
        Vec3::new(4.0, 3.5, 0.0),
        "bob moved the desk after ada: her undo leaves it where he put it"
    );
}

#[test]
fn a_server_killed_mid_session_and_restarted_from_sqlite_loses_no_committed_gesture() {
    let dir = scratch("kill");
    let mut server = server(&dir, None);
    let url = server.url("desk");
    let port = server.port();
    // ada moves bin1 at once, bin3 while the server is down (2.5 s to 3.5 s), then bin2
    // after it came back.
    let mut frames = gestures(2, BIN1, &["selection.offset=0.5,0,0"], 180);
    frames.extend(gestures(0, BIN3, &["selection.offset=0,0.5,0"], 150));
    frames.extend(gestures(0, BIN2, &["selection.offset=-1,0,0"], 20));
    let ada = client(&dir, &url, "ada", "ada-token", 0, eye_for(BIN1), &frames);
    std::thread::sleep(std::time::Duration::from_millis(2500));
    server.kill9();
    let tokens = dir.join("tokens.txt");
    std::thread::sleep(std::time::Duration::from_millis(1000));
    let mut server = HocuspocusServer::start(&ServerOptions {
        port: Some(port),
        sqlite: dir.join("walkedit.sqlite"),
        tokens,
        redis: None,
        host: None,
    })
    .expect("the server starts again");
    let ada = finished("ada", ada);
    assert_eq!(
        object(&ada.state, "bin1").position,
        Vec3::new(1.5, 1.0, 0.0)
    );
    assert_eq!(
        object(&ada.state, "bin2").position,
        Vec3::new(5.0, 5.0, 0.0)
    );
    // With every client gone, a server restarted from its SQLite file alone has both.
    server.kill9();
    let _server = HocuspocusServer::start(&ServerOptions {
        port: Some(port),
        sqlite: dir.join("walkedit.sqlite"),
        tokens: dir.join("tokens.txt"),
        redis: None,
        host: None,
    })
    .expect("the server starts a third time");
    let bob = finished(
        "bob",
        client(
            &dir,
            &url,
            "bob",
            "bob-token",
            0,
            eye_for(DESK),
            &[frame(&[])],
        ),
    );
    assert_converged(&[("ada", &ada), ("bob", &bob)]);
}

#[test]
fn clients_on_two_hocuspocus_instances_behind_one_redis_converge() {
    let dir = scratch("redis");
    let redis = RedisServer::start().expect("redis-server starts (apt-get install redis-server)");
    let one = server(&dir.join("one"), Some(redis.url()));
    let two = server(&dir.join("two"), Some(redis.url()));
    let ada = client(
        &dir,
        &one.url("desk"),
        "ada",
        "ada-token",
        1,
        eye_for(DESK),
        &gestures(2, DESK, &["selection.offset=0,1,0"], 40),
    );
    let bob = client(
        &dir,
        &two.url("desk"),
        "bob",
        "bob-token",
        1,
        eye_for(BIN2),
        &gestures(2, BIN2, &["selection.offset=-1,0,0"], 40),
    );
    let (ada, bob) = (finished("ada", ada), finished("bob", bob));
    assert_converged(&[("ada", &ada), ("bob", &bob)]);
    assert_eq!(
        object(&bob.state, "desk1").position,
        Vec3::new(3.0, 4.0, 0.0)
    );
    assert_eq!(
        object(&ada.state, "bin2").position,
        Vec3::new(5.0, 5.0, 0.0)
    );
}

#[test]
fn a_wss_url_speaks_tls_and_says_why_it_cannot_connect_to_a_plain_server() {
    let dir = scratch("wss");
    let server = server(&dir, None);
    let url = format!("wss://127.0.0.1:{}/desk", server.port());
    let mut client = walkedit_collab::Client::join(&url, "ada-token", 7).expect("a wss URL");
    let start = std::time::Instant::now();
    let why = loop {
        client.pump();
        if let walkedit_collab::Status::Reconnecting(why) = client.status() {
            break why.clone();
        }
        assert!(
            start.elapsed().as_secs() < 20,
            "no answer from the TLS handshake"
        );
        client.wait(std::time::Duration::from_millis(20));
    };
    assert!(
        why.contains("handshake") || why.contains("TLS") || why.contains("tls"),
        "{why}"
    );
}
