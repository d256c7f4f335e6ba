//! Object classes of the database: geometry, bounds and default behaviour.

use std::collections::BTreeMap;
use std::path::Path;

use crate::asset::{self, primitive::PRIMITIVE_COLOR};
use crate::database::LoadError;
use crate::geom::Aabb;
use crate::mesh::MeshData;
use crate::scene::{BehaviorDef, ClassDef, ClassSource, Scene, SourcePos};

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
}

/// Supplies meshes that are already in memory (a generated building), by OBJ path.
pub type MeshOverride<'a> = &'a dyn Fn(&Path) -> Option<MeshData>;

/// Builds every class of the scene, in declaration order, with warnings.
pub fn build_classes(
    scene: &Scene,
    meshes: Option<MeshOverride<'_>>,
    on_class: &mut dyn FnMut(usize, usize),
) -> Result<(Vec<Class>, Vec<String>), LoadError> {
    let mut behaviors: BTreeMap<&str, &BehaviorDef> = BTreeMap::new();
    for b in &scene.ast.behaviors {
        behaviors.insert(b.class.as_str(), b);
    }
    let mut warnings = Vec::new();
    let total = scene.ast.classes.len();
    let mut classes = Vec::with_capacity(total);
    for (i, def) in scene.ast.classes.iter().enumerate() {
        let mesh = class_mesh(scene, def, meshes, &mut warnings)?;
        let bounds = mesh.bounds();
        classes.push(Class {
            name: def.name.clone(),
            mesh,
            bounds,
            behavior: behaviors.get(def.name.as_str()).map(|b| (*b).clone()),
            at: def.at,
        });
        on_class(i + 1, total);
    }
    Ok((classes, warnings))
}

fn class_mesh(
    scene: &Scene,
    def: &ClassDef,
    meshes: Option<MeshOverride<'_>>,
    warnings: &mut Vec<String>,
) -> Result<MeshData, LoadError> {
    let located = |message: String| LoadError {
        location: scene.located(def.at).to_string(),
        message,
    };
    Ok(match &def.source {
        ClassSource::Mesh { path, up, scale } => {
            if let Some(mesh) = meshes.and_then(|m| m(path)) {
                return Ok(mesh);
            }
            let loaded = asset::load_obj(path, *up, *scale)
                .map_err(|e| located(format!("class `{}`: {e}", def.name)))?;
            warnings.extend(
                loaded
                    .warnings
                    .into_iter()
                    .map(|w| format!("{}: {w}", scene.located(def.at))),
            );
            loaded.mesh
        }
        ClassSource::Box { w, d, h } => asset::box_mesh(*w, *d, *h, PRIMITIVE_COLOR),
        ClassSource::Cylinder { r, h, sides } => {
            asset::cylinder_mesh(*r, *h, *sides, PRIMITIVE_COLOR)
        }
        ClassSource::Wedge { w, d, h } => asset::wedge_mesh(*w, *d, *h, PRIMITIVE_COLOR),
    })
}
