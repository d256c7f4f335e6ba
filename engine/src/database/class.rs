//! Object classes of the database: geometry, bounds and default behaviour.

use std::collections::BTreeMap;
use std::path::Path;

use crate::asset::{self, primitive::PRIMITIVE_COLOR};
use crate::database::joint::{part_name, ClassPart, Joint};
use crate::database::LoadError;
use crate::geom::Aabb;
use crate::mesh::{MeshData, MeshGroups};
use crate::physics::pieces::{self, Fallback, PolyObject, Shape};
use crate::scene::{BehaviorDef, ClassDef, ClassSource, JointDef, Scene, SourcePos};
use std::sync::Arc;

/// One object class.
#[derive(Clone, Debug)]
pub struct Class {
    /// The class name.
    pub name: String,
    /// Its mesh in local coordinates.
    pub mesh: MeshData,
    /// The mesh's bounds (bottom at local −Z extreme).
    pub bounds: Aabb,
    /// The default behaviour from the class's `behave` line, if any.
    pub behavior: Option<BehaviorDef>,
    /// Where the class is declared.
    pub at: SourcePos,
    /// Its physical data: convex pieces and mass properties (DESIGN §11, thesis §4.2), shared
    /// with the bodies of its objects.
    pub physics: Arc<PolyObject>,
    /// Its parts, parents before the parts that hang on them (none: one rigid body).
    pub parts: Vec<ClassPart>,
    /// For a part's class: the articulated class (index) and which of its parts this is.
    pub part_of: Option<(usize, usize)>,
}

/// Supplies meshes that are already in memory (a generated building), by OBJ path, with the
/// groups of their triangles.
pub type MeshOverride<'a> = &'a dyn Fn(&Path) -> Option<(MeshData, MeshGroups)>;

/// The relocation of a part's class: along its joint (registered by the systems).
pub const JOINT_RELOCATION: &str = "joint";

/// A part cut out of a class's mesh, before it is given its class.
struct CutPart {
    name: String,
    mesh: MeshData,
    parent: Option<usize>,
    joint: Joint,
    at: SourcePos,
}

/// Builds every class of the scene, in declaration order, with warnings; the classes of the
/// articulated classes' parts follow, in the same order ([`super::joint`]).
pub fn build_classes(
    scene: &Scene,
    meshes: Option<MeshOverride<'_>>,
    on_class: &mut dyn FnMut(usize, usize),
) -> Result<(Vec<Class>, Vec<String>), LoadError> {
    let mut behaviors: BTreeMap<&str, &BehaviorDef> = BTreeMap::new();
    for b in &scene.ast.behaviors {
        behaviors.insert(b.class.as_str(), b);
    }
    let mut joints: BTreeMap<&str, Vec<&JointDef>> = BTreeMap::new();
    for j in &scene.ast.joints {
        joints.entry(j.class.as_str()).or_default().push(j);
    }
    let mut warnings = Vec::new();
    let total = scene.ast.classes.len();
    let mut classes = Vec::with_capacity(total);
    let mut cut = Vec::new();
    for (i, def) in scene.ast.classes.iter().enumerate() {
        let (mesh, groups, from_memory) = class_mesh(scene, def, meshes, &mut warnings)?;
        let (mesh, parts) = match joints.get(def.name.as_str()) {
            Some(list) => cut_parts(scene, def, &mesh, &groups, list)?,
            None => (mesh, Vec::new()),
        };
        let bounds = mesh.bounds();
        let physics = class_physics(scene, def, &mesh, from_memory, &mut warnings);
        classes.push(Class {
            name: def.name.clone(),
            mesh,
            bounds,
            behavior: behaviors.get(def.name.as_str()).map(|b| (*b).clone()),
            at: def.at,
            physics: Arc::new(physics),
            parts: Vec::new(),
            part_of: None,
        });
        cut.push(parts);
        on_class(i + 1, total);
    }
    for (owner, parts) in cut.into_iter().enumerate() {
        for (index, part) in parts.into_iter().enumerate() {
            let name = part_name(&classes[owner].name, &part.name);
            let (physics, _) = pieces::build(&part.mesh, Shape::Mesh);
            let class = classes.len();
            classes[owner].parts.push(ClassPart {
                name: part.name,
                class,
                parent: part.parent,
                joint: part.joint,
                at: part.at,
            });
            classes.push(Class {
                behavior: Some(BehaviorDef {
                    class: name.clone(),
                    relocation: JOINT_RELOCATION.to_owned(),
                    associations: Vec::new(),
                    at: part.at,
                }),
                name,
                bounds: part.mesh.bounds(),
                mesh: part.mesh,
                at: part.at,
                physics: Arc::new(physics),
                parts: Vec::new(),
                part_of: Some((owner, index)),
            });
        }
    }
    Ok((classes, warnings))
}

/// The part of `joints` whose name owns group `group`: the longest that is the group's name
/// or a `.`-separated prefix of it.
fn owning_part(names: &[&str], group: &str) -> Option<usize> {
    names
        .iter()
        .enumerate()
        .filter(|(_, p)| {
            group == **p
                || group
                    .strip_prefix(**p)
                    .is_some_and(|rest| rest.starts_with('.'))
        })
        .max_by_key(|(_, p)| p.len())
        .map(|(i, _)| i)
}

/// Cuts the parts `joints` name out of class `def`'s mesh: the body left and the parts,
/// parents first. A part no group names, a part named twice, or a part or body left without
/// triangles is an error at the statement.
fn cut_parts(
    scene: &Scene,
    def: &ClassDef,
    mesh: &MeshData,
    groups: &MeshGroups,
    joints: &[&JointDef],
) -> Result<(MeshData, Vec<CutPart>), LoadError> {
    let located = |at: SourcePos, message: String| LoadError {
        location: scene.located(at).to_string(),
        message,
    };
    // Parents before children (a parent's name is a `.`-ended prefix of its child's, so it has
    // fewer dots), otherwise in statement order.
    let mut joints = joints.to_vec();
    joints.sort_by_key(|j| j.part.matches('.').count());
    let names: Vec<&str> = joints.iter().map(|j| j.part.as_str()).collect();
    for (k, j) in joints.iter().enumerate() {
        if names[..k].contains(&j.part.as_str()) {
            return Err(located(
                j.at,
                format!(
                    "class `{}`: part `{}` is given a joint twice",
                    def.name, j.part
                ),
            ));
        }
        let found = groups
            .names
            .iter()
            .any(|g| owning_part(&[j.part.as_str()], g).is_some());
        if !found {
            let known = if groups.names.is_empty() {
                "its mesh has no OBJ `o`/`g` groups".to_owned()
            } else {
                format!("its groups: {}", groups.names.join(", "))
            };
            return Err(located(
                j.at,
                format!("class `{}` has no part `{}` ({known})", def.name, j.part),
            ));
        }
    }
    let group_part: Vec<Option<usize>> = groups
        .names
        .iter()
        .map(|g| owning_part(&names, g))
        .collect();
    let part_of = |t: usize| groups.of(t).and_then(|g| group_part[g]);
    let body = mesh.subset(|t| part_of(t).is_none());
    if body.indices.is_empty() {
        return Err(located(
            def.at,
            format!(
                "class `{}`: every triangle is in a part; its body needs some",
                def.name
            ),
        ));
    }
    let mut parts = Vec::with_capacity(joints.len());
    for (k, j) in joints.iter().enumerate() {
        let part_mesh = mesh.subset(|t| part_of(t) == Some(k));
        if part_mesh.indices.is_empty() {
            return Err(located(
                j.at,
                format!("class `{}`: part `{}` has no triangles", def.name, j.part),
            ));
        }
        let parent = owning_part(&names[..k], &j.part);
        parts.push(CutPart {
            name: j.part.clone(),
            mesh: part_mesh,
            parent,
            joint: Joint {
                kind: j.kind,
                axis: j.axis.unit(),
                min: j.min,
                max: j.max,
            },
            at: j.at,
        });
    }
    Ok((body, parts))
}

/// The class's polyobject; a fallback to its bounding box is warned about, naming the file.
fn class_physics(
    scene: &Scene,
    def: &ClassDef,
    mesh: &MeshData,
    from_memory: bool,
    warnings: &mut Vec<String>,
) -> PolyObject {
    let shape = match def.source {
        ClassSource::Mesh { .. } => Shape::Mesh,
        ClassSource::Box { .. } => Shape::Box,
        ClassSource::Cylinder { .. } | ClassSource::Wedge { .. } => Shape::Convex,
    };
    let (physics, fallback) = pieces::build(mesh, shape);
    // Generated meshes (given in memory) have open parts by design (cups, shades, canvases);
    // a modeller's OBJ file is warned about.
    let quiet = from_memory && fallback == Some(Fallback::Open);
    if let (Some(why), false) = (fallback, quiet) {
        let file = match &def.source {
            ClassSource::Mesh { path, .. } => format!(" `{}`", path.display()),
            _ => String::new(),
        };
        warnings.push(format!(
            "{}: class `{}`: mesh{file}: {why}",
            scene.located(def.at),
            def.name
        ));
    }
    physics
}

fn class_mesh(
    scene: &Scene,
    def: &ClassDef,
    meshes: Option<MeshOverride<'_>>,
    warnings: &mut Vec<String>,
) -> Result<(MeshData, MeshGroups, bool), LoadError> {
    let located = |message: String| LoadError {
        location: scene.located(def.at).to_string(),
        message,
    };
    Ok((
        match &def.source {
            ClassSource::Mesh { path, up, scale } => {
                if let Some((mesh, groups)) = meshes.and_then(|m| m(path)) {
                    return Ok((mesh, groups, true));
                }
                let loaded = asset::load_obj(path, *up, *scale)
                    .map_err(|e| located(format!("class `{}`: {e}", def.name)))?;
                warnings.extend(
                    loaded
                        .warnings
                        .into_iter()
                        .map(|w| format!("{}: {w}", scene.located(def.at))),
                );
                return Ok((loaded.mesh, loaded.groups, false));
            }
            ClassSource::Box { w, d, h } => asset::box_mesh(*w, *d, *h, PRIMITIVE_COLOR),
            ClassSource::Cylinder { r, h, sides } => {
                asset::cylinder_mesh(*r, *h, *sides, PRIMITIVE_COLOR)
            }
            ClassSource::Wedge { w, d, h } => asset::wedge_mesh(*w, *d, *h, PRIMITIVE_COLOR),
        },
        MeshGroups::default(),
        false,
    ))
}
