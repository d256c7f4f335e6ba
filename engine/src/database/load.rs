//! The load pipeline: named, timed stages from scene files to a ready database.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::building::{self, BuiltBuilding, CellGraph};
use glam::Affine3A;

use crate::building::{Platform, Structure};
use crate::database::{
    build_classes, joint, Class, Instance, LoadError, Loaded, MeshOverride, PartOf, ProbeTarget,
    WorldDb, GRID_CELL_SIZE,
};
use crate::generate::{self, Generated};
use crate::geom::Aabb;
use crate::mesh::MeshData;
use crate::progress::{stage, Progress, StageTime};
use crate::scene::SourcePos;
use crate::scene::{self, Scene};
use crate::spatial::{SpatialError, SpatialIndex};

/// How a load went: the time of every stage.
#[derive(Clone, Debug, Default)]
pub struct LoadReport {
    /// Stages in the order they ran.
    pub stages: Vec<StageTime>,
}

impl LoadReport {
    /// Total time of all stages, in seconds.
    #[must_use]
    pub fn total_seconds(&self) -> f64 {
        self.stages.iter().map(|s| s.elapsed.as_secs_f64()).sum()
    }
}

/// Loads the scene file at `path` and everything it includes and references.
pub fn load_path(
    path: &Path,
    progress: &mut dyn Progress,
) -> Result<(Loaded, LoadReport), LoadError> {
    let mut report = LoadReport::default();
    let scene = stage(progress, &mut report.stages, "parse scene", |_| {
        scene::load_scene(path)
    })?;
    let db = load_scene(scene, None, progress, &mut report)?;
    Ok((db, report))
}

/// The folder a generated scene pretends to live in when loaded from memory.
pub const EMBEDDED_ROOT: &str = "/walkedit-embedded";

/// Loads a generated scene from memory: its files are parsed as if they were on disk under
/// [`EMBEDDED_ROOT`], and its class meshes are taken as they are instead of reading OBJ files.
pub fn load_generated(
    generated: &Generated,
    progress: &mut dyn Progress,
) -> Result<(Loaded, LoadReport), LoadError> {
    let root = Path::new(EMBEDDED_ROOT).join(generated.preset.name());
    let files: BTreeMap<PathBuf, &str> = generated
        .files
        .iter()
        .map(|f| (root.join(&f.path), f.text.as_str()))
        .collect();
    let meshes: BTreeMap<PathBuf, (&MeshData, Option<&crate::mesh::MeshGroups>)> = generated
        .meshes
        .iter()
        .map(|(class, mesh)| {
            (
                root.join(generate::model_path(class)),
                (mesh, generated.groups(class)),
            )
        })
        .collect();
    let mut report = LoadReport::default();
    let root_file = root.join(&generated.files[0].path);
    let scene = stage(progress, &mut report.stages, "parse scene", |_| {
        scene::load_scene_with(&root_file, &mut |path| {
            files
                .get(path)
                .map(|text| (*text).to_string())
                .ok_or_else(|| {
                    std::io::Error::new(std::io::ErrorKind::NotFound, "not in the generated scene")
                })
        })
    })?;
    let lookup = |path: &Path| {
        meshes
            .get(path)
            .map(|(m, g)| ((*m).clone(), g.cloned().unwrap_or_default()))
    };
    let db = load_scene(scene, Some(&lookup), progress, &mut report)?;
    Ok((db, report))
}

/// Loads a scene held in memory as if it were the file `path` (a scene without `include`s or
/// OBJ meshes: primitives and plans only) — for tests and tools that write scenes on the fly.
pub fn load_text(path: &Path, text: &str) -> Result<Loaded, LoadError> {
    let mut report = LoadReport::default();
    let target = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let target = scene::load::normalize(&target);
    let scene = scene::load_scene_with(path, &mut |p| {
        if p == target {
            Ok(text.to_owned())
        } else {
            Err(std::io::Error::new(
                std::io::ErrorKind::NotFound,
                "only the scene text itself is in memory",
            ))
        }
    })?;
    load_scene(scene, None, &mut crate::progress::Silent, &mut report)
}

/// Builds the database of an already parsed scene; `meshes` supplies in-memory class meshes.
pub fn load_scene(
    scene: Scene,
    meshes: Option<MeshOverride<'_>>,
    progress: &mut dyn Progress,
    report: &mut LoadReport,
) -> Result<Loaded, LoadError> {
    let (mut classes, mut warnings) = stage(progress, &mut report.stages, "classes", |p| {
        build_classes(&scene, meshes, &mut |done, total| p.advance(done, total))
    })?;
    warnings.extend(
        scene
            .ast
            .warnings
            .iter()
            .map(|w| format!("{}: {}", scene.located(w.at), w.message)),
    );
    let instances = stage(progress, &mut report.stages, "instances", |_| {
        place_instances(&scene, &classes, &mut warnings)
    })?;
    let BuiltBuilding {
        structure,
        platforms,
        mut cells,
        warnings: plan_warnings,
    } = stage(progress, &mut report.stages, "structure and cells", |_| {
        building::build(&scene.ast.storeys)
    })
    .map_err(|e| {
        let location = scene.located(e.at).to_string();
        let rendered = e.render(&scene.files);
        LoadError {
            message: rendered
                .strip_prefix(&format!("{location}: "))
                .unwrap_or(&rendered)
                .to_string(),
            location,
        }
    })?;
    warnings.extend(plan_warnings.iter().map(|w| w.render(&scene.files)));
    let mut instances = instances;
    let door_leaves = crate::database::door_leaf::make_leaves(
        &scene.ast.storeys,
        &cells,
        &mut classes,
        &mut instances,
    );
    stage(progress, &mut report.stages, "cell membership", |p| {
        if scene.ast.storeys.is_empty() {
            let bounds = instances.iter().fold(Aabb::EMPTY, |b, i| b.union(i.bounds));
            cells = CellGraph::grid(bounds, GRID_CELL_SIZE);
        }
        let total = instances.len();
        for (n, instance) in instances.iter_mut().enumerate() {
            instance.cells = cells.cells_touching(&instance.bounds);
            if let Ok(leaf) = door_leaves.binary_search_by_key(&n, |l| l.row) {
                door_leaves[leaf].add_portal_cells(&cells, &mut instance.cells);
            }
            if n % 1024 == 0 {
                p.advance(n, total);
            }
        }
    });
    let spatial = stage(progress, &mut report.stages, "spatial index", |p| {
        build_spatial(&classes, &mut instances, &structure, &platforms, p)
    })
    .map_err(|(e, at)| LoadError {
        location: scene.located(at).to_string(),
        message: format!("the spatial index refused this geometry: {e}"),
    })?;
    let convex_structure = stage(progress, &mut report.stages, "convex structure", |_| {
        crate::physics::structure::ConvexStructure::build(&structure)
    });
    let db = WorldDb {
        loaded_storeys: scene.ast.storeys.clone(),
        scene,
        classes,
        structure,
        platforms,
        cells,
        spatial,
        convex_structure,
        warnings,
        door_leaves,
        structure_epoch: 0,
    };
    Ok(Loaded { db, instances })
}

/// The instance table: a row per `instance` statement, in statement order, then a row per
/// part of each articulated one (in the same order, parents first) at its joint's value.
fn place_instances(
    scene: &Scene,
    classes: &[Class],
    warnings: &mut Vec<String>,
) -> Result<Vec<Instance>, LoadError> {
    let by_name: BTreeMap<&str, usize> = classes
        .iter()
        .enumerate()
        .map(|(i, c)| (c.name.as_str(), i))
        .collect();
    let mut rows = Vec::with_capacity(scene.ast.instances.len());
    for def in &scene.ast.instances {
        let class = *by_name.get(def.class.as_str()).ok_or_else(|| LoadError {
            location: scene.located(def.at).to_string(),
            message: format!("unknown class `{}`", def.class),
        })?;
        let placement = def.placement();
        rows.push(Instance {
            name: def.name.clone(),
            class,
            placement,
            bounds: classes[class].bounds.transformed(&placement),
            cells: Vec::new(),
            slot: None,
            at: def.at,
            part: None,
            joints: Vec::new(),
        });
    }
    for (owner, def) in scene.ast.instances.iter().enumerate() {
        let class = &classes[rows[owner].class];
        if let Some(value) = def
            .joints
            .iter()
            .find(|v| !class.parts.iter().any(|p| p.name == v.part))
        {
            let known: Vec<&str> = class.parts.iter().map(|p| p.name.as_str()).collect();
            return Err(LoadError {
                location: scene.located(value.at).to_string(),
                message: if known.is_empty() {
                    format!("class `{}` has no parts (give it a `joint`)", class.name)
                } else {
                    format!(
                        "class `{}` has no part `{}` (its parts: {})",
                        class.name,
                        value.part,
                        known.join(", ")
                    )
                },
            });
        }
        let first = rows.len();
        let mut values = Vec::with_capacity(class.parts.len());
        for (index, part) in class.parts.iter().enumerate() {
            let written = def.joints.iter().find(|v| v.part == part.name);
            let mut value = written.map_or(0.0, |v| v.value);
            if let Some(v) = written.filter(|v| part.joint.clamp(v.value) != v.value) {
                value = part.joint.clamp(v.value);
                warnings.push(format!(
                    "{}: part `{}` of `{}` is held to its joint's limits ({} .. {}): {value}",
                    scene.located(v.at),
                    part.name,
                    def.name,
                    part.joint.min,
                    part.joint.max
                ));
            }
            values.push((part.name.clone(), value));
            let parent = part.parent.map_or(owner, |p| first + p);
            let placement = rows[parent].placement * part.joint.motion(value);
            rows.push(Instance {
                name: joint::part_name(&def.name, &part.name),
                class: part.class,
                placement,
                bounds: classes[part.class].bounds.transformed(&placement),
                cells: Vec::new(),
                slot: None,
                at: def.at,
                part: Some(PartOf {
                    owner,
                    parent,
                    index,
                }),
                joints: Vec::new(),
            });
        }
        rows[owner].joints = values;
    }
    Ok(rows)
}

/// One BVH per class and per structure piece and elevator car, and the top level over all.
fn build_spatial(
    classes: &[Class],
    instances: &mut [Instance],
    structure: &Structure,
    platforms: &[Platform],
    progress: &mut dyn Progress,
) -> Result<SpatialIndex, (SpatialError, SourcePos)> {
    let mut index = SpatialIndex::new();
    let total = classes.len() + structure.pieces.len() + platforms.len() + instances.len();
    let mut done = 0;
    let mut class_ids = Vec::with_capacity(classes.len());
    for class in classes {
        class_ids.push(index.add_class(&class.mesh).map_err(|e| (e, class.at))?);
        done += 1;
        progress.advance(done, total);
    }
    for (n, instance) in instances.iter_mut().enumerate() {
        let slot = index.add_instance(
            ProbeTarget::Object(n).id(),
            class_ids[instance.class],
            instance.placement,
        );
        instance.slot = Some(slot.map_err(|e| (e, instance.at))?);
    }
    for (n, piece) in structure.pieces.iter().enumerate() {
        if piece.mesh.indices.is_empty() {
            continue;
        }
        let at = |e| (e, piece.at);
        let class = index.add_class(&piece.mesh).map_err(at)?;
        index
            .add_instance(ProbeTarget::Structure(n).id(), class, Affine3A::IDENTITY)
            .map_err(at)?;
    }
    for (n, platform) in platforms.iter().enumerate() {
        let Some(origin) = platform.car_origin(0) else {
            continue;
        };
        let at = |e| (e, platform.at);
        let class = index.add_class(&platform.car).map_err(at)?;
        index
            .add_instance(
                ProbeTarget::Platform(n).id(),
                class,
                Affine3A::from_translation(origin),
            )
            .map_err(at)?;
    }
    index.update();
    progress.advance(total, total);
    Ok(index)
}
