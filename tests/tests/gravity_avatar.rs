//! The gravity avatar (thesis §4.1) on the `storeys` preset, replayed as sessions: climbing
//! the stairs, a crack in the floor, a drop into the stairwell, riding the elevator, walking
//! into a wall and into a desk. Each records the eye per frame and asserts on the whole curve.
//!
//! The `storeys` preset (seed 1): storeys at z 0 and 3 (slab tops), stairs over x 1..5.2,
//! y 4.5..5.7 rising towards +x in 16 steps, the first storey's slab cut open above them; an
//! elevator `lift` in the shaft x 6.075..7.9, y 0.1..1.925 behind a door in the wall x = 6,
//! stopping at 0 and 3.

use std::path::Path;

use glam::Vec3;
use walkedit::app::{App, FRAME_SECONDS, WALK_RADIUS};
use walkedit::session::Session;
use walkedit_engine::database::{load_generated, load_text, Loaded};
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::progress::Silent;

/// The set eye height of these sessions: the distance found under the starting eye.
const EYE: f32 = 1.6;

fn storeys() -> Loaded {
    load_generated(&generate(Preset::Storeys, 1), &mut Silent)
        .expect("the storeys preset loads")
        .0
}

/// A walking session's JSON starting at `eye` looking along `yaw_deg`, then `frames`.
fn walking_session(eye: Vec3, yaw_deg: f32, frames: &[String]) -> String {
    format!(
        "{{ \"version\": 1, \"viewport\": {{ \"width\": 320, \"height\": 180 }},\n  \"camera\": {{ \"eye\": [{}, {}, {}], \"yaw_deg\": {yaw_deg}, \"pitch_deg\": 0, \"fov_y_deg\": 60, \"mode\": \"walk\" }},\n  \"frames\": [\n    {}\n  ] }}",
        eye.x,
        eye.y,
        eye.z,
        frames.join(",\n    ")
    )
}

/// `n` frames walking forward at `speed` m/s, one entry each (a `repeat` would walk only its
/// first frame).
fn walking(speed: f32, n: u32) -> Vec<String> {
    (0..n)
        .map(|_| format!("{{ \"events\": [{{ \"walk\": {{ \"forward\": {speed} }} }}] }}"))
        .collect()
}

/// `n` frames standing still.
fn still(n: u32) -> String {
    format!("{{ \"repeat\": {n}, \"events\": [] }}")
}

/// A frame with a command.
fn command(name: &str) -> String {
    format!("{{ \"events\": [{{ \"command\": \"{name}\" }}] }}")
}

/// Replays `json` on `db` and returns the app and the eye after every frame.
fn replay_curve(db: Loaded, json: &str) -> (App, Vec<Vec3>) {
    let session =
        Session::parse(json, "gravity.json").unwrap_or_else(|e| panic!("the session: {e}\n{json}"));
    let mut app = App::builder(db, session.viewport, session.camera)
        .build()
        .expect("the scene builds");
    let mut eyes = Vec::new();
    for events in session.frames_expanded() {
        app.step(events);
        eyes.push(app.pose().eye);
    }
    (app, eyes)
}

fn heights(eyes: &[Vec3]) -> Vec<f32> {
    eyes.iter().map(|e| e.z).collect()
}

#[test]
fn climbing_the_stairs_rises_step_by_step_never_down_and_ends_one_storey_up() {
    // Along the stairs' middle (y 5.1) from the west end of the ground floor to the first
    // storey's floor beyond their top (x 6.3): 5.8 m at 1.4 m/s.
    let mut frames = walking(1.4, 266);
    frames.push(still(64));
    let (_, eyes) = replay_curve(
        storeys(),
        &walking_session(Vec3::new(0.5, 5.1, EYE), 0.0, &frames),
    );
    let z = heights(&eyes);
    assert!(
        eyes.last().unwrap().x > 6.2,
        "walked up: {}",
        eyes.last().unwrap()
    );
    for (i, w) in z.windows(2).enumerate() {
        assert!(w[1] >= w[0] - 1e-5, "the eye went down at frame {i}: {w:?}");
    }
    assert!(
        (z.last().unwrap() - (3.0 + EYE)).abs() < 1e-3,
        "one storey up at the set height: {}",
        z.last().unwrap()
    );
    // Step-like: bursts of rising (a stair's edge) between frames of standing still; one
    // burst per stair.
    let mut bursts = 0;
    let mut rising = false;
    for w in z.windows(2) {
        let rise = w[1] - w[0];
        if rise > 0.01 && !rising {
            bursts += 1;
            rising = true;
        } else if rise < 1e-3 {
            rising = false;
        }
    }
    assert!((14..=18).contains(&bursts), "{bursts} steps in {z:?}");
    let flat = z.windows(2).filter(|w| (w[1] - w[0]).abs() < 1e-3).count();
    assert!(
        flat > z.len() / 3,
        "plateaus between the steps: {flat} of {}",
        z.len()
    );
}

/// Two floor slabs 3 m over the ground with a 3 cm crack at x 2..2.03 between them.
const CRACK: &str = "\
box floor 2 4 0.2
box ground 12 12 0.1
instance ground ground translate 2 0 0
instance west floor translate 1 0 2.8
instance east floor translate 3.03 0 2.8
";

fn crack_curve(options: &[&str]) -> Vec<f32> {
    let db = load_text(Path::new("crack.walk"), CRACK).expect("the crack scene loads");
    let mut frames: Vec<String> = options.iter().map(|o| command(o)).collect();
    frames.extend(walking(1.4, 128)); // x 0.5 → 3.3 over the crack
    let (_, eyes) = replay_curve(
        db,
        &walking_session(Vec3::new(0.5, 0.0, 3.0 + EYE), 0.0, &frames),
    );
    assert!(
        eyes.last().unwrap().x > 3.0,
        "crossed: {}",
        eyes.last().unwrap()
    );
    assert!(
        eyes.iter().any(|e| e.x > 2.0 && e.x < 2.03),
        "an eye over the crack"
    );
    heights(&eyes)
}

#[test]
fn walking_over_a_three_centimetre_crack_never_drops_the_eye() {
    let z = crack_curve(&[]);
    assert!(
        z.iter().all(|&h| (h - (3.0 + EYE)).abs() < 1e-4),
        "the toe-hold ray bridges it: {z:?}"
    );
    // Without the toe-hold ray the eye ray falls into the crack.
    let z = crack_curve(&["option.toe_hold=0"]);
    let lowest = z.iter().copied().fold(f32::INFINITY, f32::min);
    assert!(lowest < 3.0 + EYE - 1e-3, "it dips without it: {lowest}");
}

#[test]
fn stepping_off_into_the_stairwell_bounces_then_settles_within_two_seconds() {
    // On the first storey at x 1.15 walking north to the stairwell's edge (y 4.5): below is
    // the lowest stair (top 3/16 m), 2.8 m down.
    let mut frames = walking(1.4, 40); // y 4.0 → 4.875
    frames.push(still(200));
    let (_, eyes) = replay_curve(
        storeys(),
        &walking_session(Vec3::new(1.15, 4.0, 3.0 + EYE), 90.0, &frames),
    );
    let z = heights(&eyes);
    let landed = 3.0 / 16.0 + EYE;
    let off = z
        .iter()
        .position(|&h| h < 3.0 + EYE - 1e-3)
        .expect("it fell");
    // A free fall: the drop per frame grows by g·dt² frame by frame.
    let d: Vec<f32> = (off..off + 8).map(|i| z[i - 1] - z[i]).collect();
    for w in d.windows(2) {
        assert!(
            (w[1] - w[0] - 9.8 * FRAME_SECONDS * FRAME_SECONDS).abs() < 1e-3,
            "constant acceleration: {d:?}"
        );
    }
    // The first landing dips below the set height, then a visible bounce.
    let low = (off..z.len()).find(|&i| z[i] < landed).expect("landed");
    let peak = z[low..].iter().copied().fold(f32::NEG_INFINITY, f32::max);
    assert!(peak > landed + 0.1, "a pogo: {peak} over {landed}");
    // Settled within 128 frames of stepping off, and still from then on.
    for (i, &h) in z.iter().enumerate().skip(off + 128) {
        assert!(
            (h - landed).abs() < 1e-3,
            "frame {i}: {h} (landed {landed})"
        );
    }
    // Without oscillating: at most two bounces (rises above the set height) before it rests.
    let mut bounces = 0;
    let mut above = false;
    for &h in &z[low..] {
        if h > landed + 0.01 && !above {
            bounces += 1;
        }
        above = h > landed + 0.01;
    }
    assert!(
        (1..=2).contains(&bounces),
        "{bounces} bounces: {:?}",
        &z[off..]
    );
}

#[test]
fn riding_the_elevator_moves_the_eye_with_the_car() {
    let db = storeys();
    assert_eq!(db.platforms.len(), 1);
    let car = db.platforms[0].car_center;
    // From the ground floor's main room east through the door (y 1.0) into the car.
    let walk_in = ((car.x - 5.0) / (1.4 * FRAME_SECONDS)).round() as u32;
    let mut frames = walking(1.4, walk_in);
    frames.push(still(8));
    frames.push(command("elevator.call=1"));
    frames.push(still(160)); // 3 m at 1.5 m/s: 128 frames
    frames.push(command("elevator.ride")); // E: back down to the next stop round, the lowest
    frames.push(still(160));
    let (app, eyes) = replay_curve(db, &walking_session(Vec3::new(5.0, 1.0, EYE), 0.0, &frames));
    let z = heights(&eyes);
    let inside = eyes[walk_in as usize];
    assert!((inside.x - car.x).abs() < 0.1, "in the car: {inside}");
    let call = walk_in as usize + 8;
    assert!(
        z[..call].iter().all(|&h| (h - EYE).abs() < 1e-4),
        "level walk in: {z:?}"
    );
    // Up with the car: never down, following its floor (1.5 m/s) within a frame's lag.
    let up = &z[call..call + 161];
    assert!(up.windows(2).all(|w| w[1] >= w[0] - 1e-5), "{up:?}");
    for (k, &h) in up.iter().enumerate() {
        let floor = (1.5 * FRAME_SECONDS * (k + 1) as f32).min(3.0);
        assert!(
            (h - (floor + EYE)).abs() < 0.05,
            "frame {k} of the ride: {h} over {floor}"
        );
    }
    assert!(
        (up[160] - (3.0 + EYE)).abs() < 1e-3,
        "one storey up: {}",
        up[160]
    );
    // And down again.
    let down = &z[call + 161..];
    assert!(down.windows(2).all(|w| w[1] <= w[0] + 1e-5), "{down:?}");
    assert!(
        (z.last().unwrap() - EYE).abs() < 1e-3,
        "back down: {}",
        z.last().unwrap()
    );
    // The frame packet draws the car where it is.
    assert_eq!(app.packet().platform_heights, [0.0]);
    assert!(app.frame_input().platform_heights.is_some());
}

#[test]
fn walking_into_a_wall_stops_at_the_wall_and_into_a_desk_at_the_desk() {
    // North along x 6.5 into the north wall (inner face y 5.9).
    let mut frames = walking(1.4, 160);
    frames.push(still(8));
    let (_, eyes) = replay_curve(
        storeys(),
        &walking_session(Vec3::new(6.5, 3.0, EYE), 90.0, &frames),
    );
    let y: Vec<f32> = eyes.iter().map(|e| e.y).collect();
    assert!(
        y.windows(2).all(|w| w[1] >= w[0] - 1e-5),
        "never back: {y:?}"
    );
    let end = *y.last().unwrap();
    assert!(
        end <= 5.9 - WALK_RADIUS + 1e-3 && end > 5.9 - WALK_RADIUS - 0.03,
        "stopped at the wall: {end}"
    );
    assert!(heights(&eyes).iter().all(|&h| (h - EYE).abs() < 1e-4));
    // West along y 1.5 into the desk against the west wall (its east edge 0.25 m ahead of the
    // capsule's axis), its top lower than the eye: the capsule stops at it all the same.
    let db = storeys();
    let desk = db
        .instances
        .iter()
        .find(|i| i.name == "ground_main_desk1")
        .expect("the desk")
        .bounds;
    assert!(
        desk.max.z < 1.0 && desk.min.y < 1.5 && desk.max.y > 1.5,
        "{desk:?}"
    );
    let mut frames = walking(1.4, 128);
    frames.push(still(8));
    let (_, eyes) = replay_curve(
        db,
        &walking_session(Vec3::new(3.0, 1.5, EYE), 180.0, &frames),
    );
    let x: Vec<f32> = eyes.iter().map(|e| e.x).collect();
    assert!(
        x.windows(2).all(|w| w[1] <= w[0] + 1e-5),
        "never back: {x:?}"
    );
    let end = *x.last().unwrap();
    assert!(
        end >= desk.max.x + WALK_RADIUS - 0.05 && end < desk.max.x + WALK_RADIUS + 0.03,
        "stopped at the desk ({}): {end}",
        desk.max.x
    );
    assert!(heights(&eyes).iter().all(|&h| (h - EYE).abs() < 1e-4));
    // With walking collision off it walks through the desk (and the eye rises over its top).
    let mut frames = vec![command("option.walk_collision=off")];
    frames.extend(walking(1.4, 120));
    let (_, eyes) = replay_curve(
        storeys(),
        &walking_session(Vec3::new(3.0, 1.5, EYE), 180.0, &frames),
    );
    assert!(
        eyes.last().unwrap().x < desk.max.x - 0.2,
        "{}",
        eyes.last().unwrap()
    );
}

#[test]
fn walking_after_flying_falls_back_to_the_floor_and_flying_ignores_gravity() {
    // Flying 2.7 m over the ground floor in the middle of the room, then walking: the eye falls
    // (1.1 m, more than half the eye height) to the default eye height over the floor.
    let flying = walking_session(Vec3::new(3.0, 2.5, 2.7), 0.0, &[still(32)])
        .replace("\"mode\": \"walk\"", "\"mode\": \"fly\"");
    let (_, eyes) = replay_curve(storeys(), &flying);
    assert!(
        heights(&eyes).iter().all(|&h| h == 2.7),
        "flying keeps its height"
    );
    let frames = [command("view.walk"), still(200)];
    let json = walking_session(Vec3::new(3.0, 2.5, 2.7), 0.0, &frames)
        .replace("\"mode\": \"walk\"", "\"mode\": \"fly\"");
    let (_, eyes) = replay_curve(storeys(), &json);
    let z = heights(&eyes);
    assert!(z[..16].windows(2).all(|w| w[1] < w[0]), "falls: {z:?}");
    let d: Vec<f32> = (1..8).map(|i| z[i - 1] - z[i]).collect();
    assert!(
        d.windows(2).all(|w| w[1] > w[0]),
        "faster and faster: {d:?}"
    );
    assert!(
        z[150..].iter().all(|&h| (h - EYE).abs() < 1e-3),
        "at the default height over the floor: {:?}",
        &z[140..]
    );
}
