//! An object's record in the shared document: a [`SharedObject`] as a Yjs value (one `Any`
//! map per object, so a record is replaced whole and two users setting it at once resolve to
//! one of them, the same on every client).
//!
//! Keys: `class` (string), `on` (names), `pose` (12 numbers, the placement's columns relative
//! to the frame object), `presence` (`placed`, `stowed`, `gone`), `behavior` (names, or null
//! for the class's), `joints` (`[part, value]` pairs), `copy_of` and `renamed_from` (a name, or
//! null). A record from a peer is checked before it is believed: a missing or mistyped key, a
//! placement that is not finite or names longer than [`MAX_NAME`] make it an error.

use std::collections::HashMap;
use std::sync::Arc;

use walkedit_systems::frame::{Presence, SharedChange, SharedObject};
use yrs::{Any, Number};

/// The longest name (object, class, part, behaviour) a record may hold, in bytes.
pub const MAX_NAME: usize = 256;

/// The most entries a record's lists may hold (references, behaviour names, joints).
const MAX_ENTRIES: usize = 256;

/// A number as the document holds it.
fn number(v: f32) -> Any {
    Any::Number(Number::Float(f64::from(v)))
}

/// A name or null.
fn name_or_null(name: Option<&str>) -> Any {
    name.map_or(Any::Null, Any::from)
}

/// A list of names.
fn names(list: &[String]) -> Any {
    Any::Array(list.iter().map(|n| Any::from(n.as_str())).collect())
}

/// The presence's name in the document.
fn presence_name(p: Presence) -> &'static str {
    match p {
        Presence::Placed => "placed",
        Presence::Stowed => "stowed",
        Presence::Gone => "gone",
    }
}

/// The document's value for `change`'s record (`None` for a removal).
#[must_use]
pub fn to_any(change: &SharedChange) -> Option<Any> {
    let record = change.record.as_ref()?;
    let mut map: HashMap<String, Any> = HashMap::new();
    map.insert("class".into(), Any::from(record.class.as_str()));
    map.insert("on".into(), names(&record.on));
    map.insert(
        "pose".into(),
        Any::Array(record.pose.iter().map(|&v| number(v)).collect()),
    );
    map.insert("presence".into(), Any::from(presence_name(record.presence)));
    map.insert(
        "behavior".into(),
        record.behavior.as_deref().map_or(Any::Null, names),
    );
    map.insert(
        "joints".into(),
        Any::Array(
            record
                .joints
                .iter()
                .map(|(part, v)| Any::Array(Arc::from([Any::from(part.as_str()), number(*v)])))
                .collect(),
        ),
    );
    map.insert("copy_of".into(), name_or_null(change.copy_of.as_deref()));
    map.insert(
        "renamed_from".into(),
        name_or_null(change.renamed_from.as_deref()),
    );
    Some(Any::Map(Arc::new(map)))
}

/// A checked name.
fn read_name(value: &Any, what: &str) -> Result<String, String> {
    match value {
        Any::String(s) if !s.is_empty() && s.len() <= MAX_NAME => Ok(s.to_string()),
        Any::String(s) => Err(format!("{what}: a name of {} bytes", s.len())),
        _ => Err(format!("{what}: not a name")),
    }
}

/// A checked list.
fn read_list<'a>(value: &'a Any, what: &str) -> Result<&'a [Any], String> {
    match value {
        Any::Array(items) if items.len() <= MAX_ENTRIES => Ok(items),
        Any::Array(items) => Err(format!("{what}: {} entries", items.len())),
        _ => Err(format!("{what}: not a list")),
    }
}

/// A checked finite number, as `f32`.
fn read_number(value: &Any, what: &str) -> Result<f32, String> {
    let v = match value {
        Any::Number(n) => n.as_f64(),
        _ => None,
    };
    #[allow(clippy::cast_possible_truncation)]
    match v.map(|v| v as f32) {
        Some(v) if v.is_finite() => Ok(v),
        _ => Err(format!("{what}: not a finite number")),
    }
}

/// A name or null.
fn read_optional_name(value: Option<&Any>, what: &str) -> Result<Option<String>, String> {
    match value {
        None | Some(Any::Null | Any::Undefined) => Ok(None),
        Some(v) => read_name(v, what).map(Some),
    }
}

/// The change a peer's value for key `name` makes (a removal for `None`).
///
/// # Errors
/// A value that is not a well-formed record, naming the key and what is wrong.
pub fn from_any(name: &str, value: Option<&Any>) -> Result<SharedChange, String> {
    if name.is_empty() || name.len() > MAX_NAME {
        return Err(format!("a record named with {} bytes", name.len()));
    }
    let Some(value) = value else {
        return Ok(SharedChange {
            name: name.to_owned(),
            record: None,
            renamed_from: None,
            copy_of: None,
        });
    };
    let Any::Map(map) = value else {
        return Err(format!("{name}: the record is not a map"));
    };
    let key = |k: &str| map.get(k).ok_or_else(|| format!("{name}: no `{k}`"));
    let class = read_name(key("class")?, &format!("{name}.class"))?;
    let on = read_list(key("on")?, &format!("{name}.on"))?
        .iter()
        .map(|v| read_name(v, &format!("{name}.on")))
        .collect::<Result<Vec<_>, _>>()?;
    let pose_values = read_list(key("pose")?, &format!("{name}.pose"))?;
    if pose_values.len() != 12 {
        return Err(format!(
            "{name}.pose: {} numbers, not 12",
            pose_values.len()
        ));
    }
    let mut pose = [0.0f32; 12];
    for (slot, v) in pose.iter_mut().zip(pose_values) {
        *slot = read_number(v, &format!("{name}.pose"))?;
    }
    let presence = match key("presence")? {
        Any::String(s) if &**s == "placed" => Presence::Placed,
        Any::String(s) if &**s == "stowed" => Presence::Stowed,
        Any::String(s) if &**s == "gone" => Presence::Gone,
        _ => return Err(format!("{name}.presence: not placed, stowed or gone")),
    };
    let behavior = match map.get("behavior") {
        None | Some(Any::Null | Any::Undefined) => None,
        Some(v) => {
            let list = read_list(v, &format!("{name}.behavior"))?
                .iter()
                .map(|v| read_name(v, &format!("{name}.behavior")))
                .collect::<Result<Vec<_>, _>>()?;
            if list.is_empty() {
                return Err(format!("{name}.behavior: no relocation"));
            }
            Some(list)
        }
    };
    let joints = match map.get("joints") {
        None => Vec::new(),
        Some(v) => read_list(v, &format!("{name}.joints"))?
            .iter()
            .map(|pair| match read_list(pair, &format!("{name}.joints"))? {
                [part, value] => Ok((
                    read_name(part, &format!("{name}.joints"))?,
                    read_number(value, &format!("{name}.joints"))?,
                )),
                _ => Err(format!("{name}.joints: not a [part, value] pair")),
            })
            .collect::<Result<Vec<_>, _>>()?,
    };
    Ok(SharedChange {
        name: name.to_owned(),
        record: Some(SharedObject {
            class,
            on,
            pose,
            presence,
            behavior,
            joints,
        }),
        renamed_from: read_optional_name(map.get("renamed_from"), &format!("{name}.renamed_from"))?,
        copy_of: read_optional_name(map.get("copy_of"), &format!("{name}.copy_of"))?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn change() -> SharedChange {
        SharedChange {
            name: "cup1".into(),
            record: Some(SharedObject {
                class: "cup".into(),
                on: vec!["desk1".into(), "floor".into()],
                pose: [
                    1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.25, -0.5, 0.75,
                ],
                presence: Presence::Stowed,
                behavior: Some(vec!["on-surface".into(), "gravity".into()]),
                joints: vec![("drawer".into(), 0.125)],
            }),
            renamed_from: Some("cup0".into()),
            copy_of: None,
        }
    }

    #[test]
    fn a_record_reads_back_as_written() {
        let c = change();
        let any = to_any(&c).expect("a record");
        assert_eq!(from_any("cup1", Some(&any)), Ok(c));
    }

    #[test]
    fn bad_records_are_errors_naming_the_key() {
        let c = change();
        let Some(Any::Map(map)) = to_any(&c) else {
            panic!("a map")
        };
        let with = |k: &str, v: Any| {
            let mut m = (*map).clone();
            m.insert(k.into(), v);
            from_any("cup1", Some(&Any::Map(Arc::new(m))))
        };
        let nan = Any::Array(vec![number(f32::NAN); 12].into());
        assert_eq!(
            with("pose", nan),
            Err("cup1.pose: not a finite number".into())
        );
        assert!(with("pose", Any::Array(vec![number(1.0); 3].into()))
            .is_err_and(|e| e.contains("3 numbers")));
        assert!(with("presence", Any::from("floating")).is_err_and(|e| e.contains("presence")));
        assert!(with("class", Any::from("x".repeat(MAX_NAME + 1)))
            .is_err_and(|e| e.contains("cup1.class")));
        assert!(from_any("cup1", Some(&Any::from("text"))).is_err());
    }
}
