//! Object classes of the database: geometry, bounds and default behaviour.

use std::collections::BTreeMap;
use std::path::Path;

use crate::asset::{self, primitive::PRIMITIVE_COLOR};
use crate::database::LoadError;
use crate::geom::Aabb;
use crate::mesh::MeshData;
use crate::physics::pieces::{self, Fallback, PolyObject, Shape};
use crate::scene::{BehaviorDef, ClassDef, ClassSource, Scene, SourcePos};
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
        let (mesh, from_memory) = class_mesh(scene, def, meshes, &mut warnings)?;
        let bounds = mesh.bounds();
        let physics = class_physics(scene, def, &mesh, from_memory, &mut warnings);
        classes.push(Class {
            name: def.name.clone(),
            mesh,
            bounds,
            behavior: behaviors.get(def.name.as_str()).map(|b| (*b).clone()),
            at: def.at,
            physics: Arc::new(physics),
        });
        on_class(i + 1, total);
    }
    Ok((classes, warnings))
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
) -> Result<(MeshData, bool), LoadError> {
    let located = |message: String| LoadError {
        location: scene.located(def.at).to_string(),
        message,
    };
    Ok((
        match &def.source {
            ClassSource::Mesh { path, up, scale } => {
                if let Some(mesh) = meshes.and_then(|m| m(path)) {
                    return Ok((mesh, true));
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
        },
        false,
    ))
}
