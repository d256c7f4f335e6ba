//! The checks that need every file of a scene: unique names and known classes.
//!
//! They run after all files are read, over the name sites the parser recorded, so the order of
//! statements does not matter (an instance may come before its class). Of several errors the
//! first in file order (file, line, column) is reported. A repeated `behave` line for a class
//! is not an error: the later one wins, the earlier is dropped, and a warning says so.

use std::collections::BTreeMap;

use crate::scene::parse::{NameKind, NameSite};
use crate::scene::{Located, SceneAst, SceneError, SceneWarning, SourceFile, SourcePos};

/// Checks the merged statements of a scene; drops behaviour lines overridden by later ones.
pub(crate) fn check_scene(
    ast: &mut SceneAst,
    names: &[NameSite],
    files: &[SourceFile],
) -> Result<(), SceneError> {
    let mut errors: Vec<(SourcePos, String)> = Vec::new();
    let mut declared: BTreeMap<(NameKind, &str), SourcePos> = BTreeMap::new();
    for site in names {
        let what = match site.kind {
            NameKind::Storey => "storey",
            NameKind::Elevator => "elevator",
            NameKind::Class => "class",
            NameKind::Instance => "instance",
            NameKind::InstanceClass | NameKind::BehaviorClass | NameKind::JointClass => continue,
        };
        if let Some(first) = declared.get(&(site.kind, site.name.as_str())) {
            errors.push((
                site.at,
                format!(
                    "duplicate {what} `{}` (first declared at {})",
                    site.name,
                    Located { files, pos: *first }
                ),
            ));
        } else {
            declared.insert((site.kind, site.name.as_str()), site.at);
        }
    }
    for site in names {
        let user = match site.kind {
            NameKind::InstanceClass => "instance",
            NameKind::BehaviorClass => "behave",
            NameKind::JointClass => "joint",
            _ => continue,
        };
        if !declared.contains_key(&(NameKind::Class, site.name.as_str())) {
            errors.push((
                site.at,
                format!(
                    "unknown class `{}` in `{user}` (declare it with mesh, box, cylinder or wedge)",
                    site.name
                ),
            ));
        }
    }
    if let Some((pos, message)) = errors.into_iter().min_by_key(|(pos, _)| *pos) {
        return Err(SceneError::at(files, pos, message));
    }
    keep_last_behaviors(ast, files);
    Ok(())
}

/// Keeps only the last `behave` line of each class, warning at each one that overrides.
fn keep_last_behaviors(ast: &mut SceneAst, files: &[SourceFile]) {
    let mut last: BTreeMap<&str, usize> = BTreeMap::new();
    let mut warnings = Vec::new();
    for (index, b) in ast.behaviors.iter().enumerate() {
        if let Some(previous) = last.insert(b.class.as_str(), index) {
            let earlier = ast.behaviors.get(previous).map_or(b.at, |p| p.at);
            warnings.push(SceneWarning {
                at: b.at,
                message: format!(
                    "class `{}` is given a behaviour again; this line replaces the one at {}",
                    b.class,
                    Located {
                        files,
                        pos: earlier
                    }
                ),
            });
        }
    }
    if warnings.is_empty() {
        return;
    }
    let mut keep = vec![false; ast.behaviors.len()];
    for &index in last.values() {
        if let Some(k) = keep.get_mut(index) {
            *k = true;
        }
    }
    let mut kept = keep.into_iter();
    ast.behaviors.retain(|_| kept.next().unwrap_or(false));
    ast.warnings.extend(warnings);
}
