//! The canonical session writer: fixed key order, one frame per line, shortest round-trip
//! floats; optional fields (`repeat` 1, no `mods`) are left out.

use super::number::{push_f32, push_floats, push_str, push_strings};
use super::Session;
use crate::input::{CameraPose, Event, Mods};

/// The canonical text of `s`.
pub(crate) fn session(s: &Session) -> String {
    let mut out = String::new();
    out.push_str("{\n  \"version\": ");
    out.push_str(&s.version.to_string());
    out.push_str(",\n  \"viewport\": { \"width\": ");
    out.push_str(&s.viewport.0.to_string());
    out.push_str(", \"height\": ");
    out.push_str(&s.viewport.1.to_string());
    out.push_str(" },\n  \"camera\": ");
    pose(&mut out, &s.camera);
    out.push_str(",\n  \"frames\": [");
    for (i, frame) in s.frames.iter().enumerate() {
        out.push_str(if i == 0 { "\n    { " } else { ",\n    { " });
        if frame.repeat != 1 {
            out.push_str("\"repeat\": ");
            out.push_str(&frame.repeat.to_string());
            out.push_str(", ");
        }
        out.push_str("\"events\": [");
        for (j, e) in frame.events.iter().enumerate() {
            out.push_str(if j == 0 { " " } else { ", " });
            event(&mut out, e);
        }
        out.push_str(if frame.events.is_empty() {
            "] }"
        } else {
            " ] }"
        });
    }
    out.push_str(if s.frames.is_empty() {
        "]\n}\n"
    } else {
        "\n  ]\n}\n"
    });
    out
}

fn pose(out: &mut String, p: &CameraPose) {
    out.push_str("{ \"eye\": ");
    push_floats(out, &p.eye.to_array());
    out.push_str(", \"yaw_deg\": ");
    push_f32(out, p.yaw_deg);
    out.push_str(", \"pitch_deg\": ");
    push_f32(out, p.pitch_deg);
    out.push_str(", \"fov_y_deg\": ");
    push_f32(out, p.fov_y_deg);
    out.push_str(", \"mode\": ");
    push_str(out, p.mode.name());
    out.push_str(" }");
}

fn with_mods(out: &mut String, kind: &str, name: &str, mods: Mods) {
    out.push_str("{ \"");
    out.push_str(kind);
    out.push_str("\": ");
    push_str(out, name);
    let names = mods.names();
    if !names.is_empty() {
        out.push_str(", \"mods\": ");
        push_strings(out, &names);
    }
    out.push_str(" }");
}

fn event(out: &mut String, e: &Event) {
    match e {
        Event::Pointer(p) => {
            out.push_str("{ \"pointer\": ");
            push_floats(out, p);
            out.push_str(" }");
        }
        Event::PointerWorld(p) => {
            out.push_str("{ \"pointer_world\": ");
            push_floats(out, &p.to_array());
            out.push_str(" }");
        }
        Event::Down(b, m) => with_mods(out, "down", b.name(), *m),
        Event::Up(b, m) => with_mods(out, "up", b.name(), *m),
        Event::Key(k, m) => with_mods(out, "key", k, *m),
        Event::Camera(p) => {
            out.push_str("{ \"camera\": ");
            pose(out, p);
            out.push_str(" }");
        }
        Event::Walk {
            forward,
            strafe,
            turn_deg,
            pitch_deg,
        } => {
            out.push_str("{ \"walk\": { \"forward\": ");
            push_f32(out, *forward);
            out.push_str(", \"strafe\": ");
            push_f32(out, *strafe);
            out.push_str(", \"turn_deg\": ");
            push_f32(out, *turn_deg);
            out.push_str(", \"pitch_deg\": ");
            push_f32(out, *pitch_deg);
            out.push_str(" } }");
        }
        Event::Command(c) => {
            out.push_str("{ \"command\": ");
            push_str(out, c);
            out.push_str(" }");
        }
    }
}
