//! The session reader: a hand walk over the positioned JSON tree, so every check points at the
//! value it refuses.

use glam::Vec3;

use super::error::{shown, Spot};
use super::json::{self, array_of, f32_of, floats_of, str_of, strings_of, u64_of, Fields, Node};
use super::{Frame, Session, MAX_REPEAT, MAX_VIEWPORT, VERSION};
use crate::commands;
use crate::input::{Button, CameraMode, CameraPose, Event, Mods};

/// The event kinds, each the one key that names an event.
pub(crate) const EVENT_KINDS: &[&str] = &[
    "pointer",
    "pointer_world",
    "down",
    "up",
    "key",
    "camera",
    "walk",
    "command",
];

/// Reads a whole session.
pub(crate) fn session(text: &str) -> Result<Session, Spot> {
    let root = json::parse(text)?;
    let top = Fields::of(
        &root,
        "the session",
        &["version", "viewport", "camera", "frames"],
    )?;
    let version_node = top.require("version", "the session")?;
    let version = u64_of(version_node, "version", u64::from(u32::MAX))?;
    if version != u64::from(VERSION) {
        return Err(version_node.spot(format!(
            "session version {version} is not supported (this build reads version {VERSION})"
        )));
    }
    let viewport = viewport(top.require("viewport", "the session")?)?;
    let camera = pose(top.require("camera", "the session")?, "camera")?;
    let frames = array_of(top.require("frames", "the session")?, "frames")?
        .iter()
        .enumerate()
        .map(|(i, node)| frame(node, i))
        .collect::<Result<_, _>>()?;
    Ok(Session {
        version: VERSION,
        viewport,
        camera,
        frames,
    })
}

fn viewport(node: &Node<'_>) -> Result<(u32, u32), Spot> {
    let fields = Fields::of(node, "viewport", &["width", "height"])?;
    let edge = |key: &str| -> Result<u32, Spot> {
        let node = fields.require(key, "viewport")?;
        let what = format!("viewport {key}");
        let v = u64_of(node, &what, u64::from(MAX_VIEWPORT))?;
        if v == 0 {
            return Err(node.spot(format!("{what} must be at least 1 pixel")));
        }
        u32::try_from(v).map_err(|_| node.spot(format!("{what} is too large")))
    };
    Ok((edge("width")?, edge("height")?))
}

/// A camera pose: the session's `camera` and the `camera` event.
fn pose(node: &Node<'_>, what: &str) -> Result<CameraPose, Spot> {
    let fields = Fields::of(
        node,
        what,
        &["eye", "yaw_deg", "pitch_deg", "fov_y_deg", "mode"],
    )?;
    let eye = floats_of::<3>(fields.require("eye", what)?, "eye", "[x, y, z]")?;
    let yaw_deg = f32_of(fields.require("yaw_deg", what)?, "yaw_deg")?;
    let pitch_node = fields.require("pitch_deg", what)?;
    let pitch_deg = f32_of(pitch_node, "pitch_deg")?;
    if !(-90.0..=90.0).contains(&pitch_deg) {
        return Err(pitch_node.spot(format!("pitch_deg {pitch_deg} is outside -90..90 degrees")));
    }
    let fov_node = fields.require("fov_y_deg", what)?;
    let fov_y_deg = f32_of(fov_node, "fov_y_deg")?;
    if !(fov_y_deg > 0.0 && fov_y_deg < 180.0) {
        return Err(fov_node.spot(format!(
            "fov_y_deg {fov_y_deg} is outside the open range 0..180 degrees"
        )));
    }
    let mode = mode(fields.require("mode", what)?)?;
    Ok(CameraPose {
        eye: Vec3::from_array(eye),
        yaw_deg,
        pitch_deg,
        fov_y_deg,
        mode,
    })
}

/// A camera mode name.
pub(crate) fn mode(node: &Node<'_>) -> Result<CameraMode, Spot> {
    let name = str_of(node, "mode")?;
    CameraMode::from_name(name).ok_or_else(|| {
        node.spot(format!(
            "unknown camera mode \"{}\" (modes: walk, fly)",
            shown(name)
        ))
    })
}

fn frame(node: &Node<'_>, index: usize) -> Result<Frame, Spot> {
    let what = format!("frames[{index}]");
    let fields = Fields::of(node, &what, &["events", "repeat"])?;
    let repeat = match fields.get("repeat") {
        None => 1,
        Some(r) => {
            let v = u64_of(r, "repeat", u64::from(MAX_REPEAT))?;
            if v == 0 {
                return Err(r.spot("repeat must be at least 1 (1 runs the frame once)"));
            }
            u32::try_from(v).map_err(|_| r.spot("repeat is too large"))?
        }
    };
    let events = match fields.get("events") {
        None => Vec::new(),
        Some(list) => array_of(list, "events")?
            .iter()
            .map(event)
            .collect::<Result<_, _>>()?,
    };
    Ok(Frame { events, repeat })
}

fn event(node: &Node<'_>) -> Result<Event, Spot> {
    let mut allowed = EVENT_KINDS.to_vec();
    allowed.push("mods");
    let json::Value::Object(members) = &node.value else {
        return Err(node.spot(format!("an event must be an object, not {}", node.kind())));
    };
    if let Some(m) = members.iter().find(|m| !allowed.contains(&m.key.as_str())) {
        return Err(m.spot(format!(
            "unknown event kind \"{}\" (kinds: {})",
            shown(&m.key),
            EVENT_KINDS.join(", ")
        )));
    }
    let mut kinds = members.iter().filter(|m| m.key != "mods");
    let Some(kind) = kinds.next() else {
        return Err(node.spot(format!("an event needs one of: {}", EVENT_KINDS.join(", "))));
    };
    if let Some(second) = kinds.next() {
        return Err(second.spot(format!(
            "an event has one kind; this one has both \"{}\" and \"{}\"",
            kind.key, second.key
        )));
    }
    let mods_member = members.iter().find(|m| m.key == "mods");
    let value = &kind.value;
    let takes_mods = matches!(kind.key.as_str(), "down" | "up" | "key");
    if let (Some(m), false) = (mods_member, takes_mods) {
        return Err(m.spot(format!(
            "\"mods\" goes with down, up and key events, not with {}",
            kind.key
        )));
    }
    let mods = match mods_member {
        Some(m) => mods(&m.value)?,
        None => Mods::NONE,
    };
    Ok(match kind.key.as_str() {
        "pointer" => Event::Pointer(floats_of::<2>(value, "pointer", "[x, y]")?),
        "pointer_world" => Event::PointerWorld(Vec3::from_array(floats_of::<3>(
            value,
            "pointer_world",
            "[x, y, z]",
        )?)),
        "down" => Event::Down(button(value)?, mods),
        "up" => Event::Up(button(value)?, mods),
        "key" => {
            let name = str_of(value, "key")?;
            super::check_key(name).map_err(|e| value.spot(e))?;
            Event::Key(name.to_string(), mods)
        }
        "camera" => Event::Camera(pose(value, "the camera event")?),
        "walk" => {
            let fields = Fields::of(
                value,
                "the walk event",
                &["forward", "strafe", "turn_deg", "pitch_deg"],
            )?;
            let get = |key: &str| fields.get(key).map_or(Ok(0.0), |n| f32_of(n, key));
            Event::Walk {
                forward: get("forward")?,
                strafe: get("strafe")?,
                turn_deg: get("turn_deg")?,
                pitch_deg: get("pitch_deg")?,
            }
        }
        _ => {
            let name = str_of(value, "command")?;
            commands::check(name).map_err(|e| value.spot(e))?;
            Event::Command(name.to_string())
        }
    })
}

fn button(node: &Node<'_>) -> Result<Button, Spot> {
    let name = str_of(node, "a button")?;
    Button::from_name(name).ok_or_else(|| {
        node.spot(format!(
            "unknown button \"{}\" (buttons: left, middle, right)",
            shown(name)
        ))
    })
}

fn mods(node: &Node<'_>) -> Result<Mods, Spot> {
    let items = array_of(node, "mods")?;
    let names = strings_of(node, "mods")?;
    let mut mods = Mods::NONE;
    for (item, name) in items.iter().zip(&names) {
        let before = mods;
        if !mods.add_name(name) {
            return Err(item.spot(format!(
                "unknown modifier \"{}\" (modifiers: shift, alt, ctrl)",
                shown(name)
            )));
        }
        if mods == before {
            return Err(item.spot(format!("modifier \"{name}\" is listed twice")));
        }
    }
    Ok(mods)
}
