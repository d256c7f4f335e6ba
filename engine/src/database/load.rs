//! The load pipeline: named, timed stages from scene files to a ready database.

use std::collections::BTreeMap;
use std::path::Path;

use crate::building::{self, BuiltBuilding, CellGraph};
use crate::database::{build_classes, Instance, LoadError, MeshOverride, WorldDb, GRID_CELL_SIZE};
use crate::geom::Aabb;
use crate::progress::{stage, Progress, StageTime};
use crate::scene::{self, Scene};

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
) -> Result<(WorldDb, LoadReport), LoadError> {
    let mut report = LoadReport::default();
    let scene = stage(progress, &mut report.stages, "parse scene", |_| {
        scene::load_scene(path)
    })?;
    let db = load_scene(scene, None, progress, &mut report)?;
    Ok((db, report))
}

/// Builds the database of an already parsed scene; `meshes` supplies in-memory class meshes.
pub fn load_scene(
    scene: Scene,
    meshes: Option<MeshOverride<'_>>,
    progress: &mut dyn Progress,
    report: &mut LoadReport,
) -> Result<WorldDb, LoadError> {
    let (classes, mut warnings) = stage(progress, &mut report.stages, "classes", |p| {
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
        let by_name: BTreeMap<&str, usize> = classes
            .iter()
            .enumerate()
            .map(|(i, c)| (c.name.as_str(), i))
            .collect();
        scene
            .ast
            .instances
            .iter()
            .map(|def| {
                let class = *by_name.get(def.class.as_str()).ok_or_else(|| LoadError {
                    location: scene.located(def.at).to_string(),
                    message: format!("unknown class `{}`", def.class),
                })?;
                let placement = def.placement();
                Ok(Instance {
                    name: def.name.clone(),
                    class,
                    placement,
                    bounds: classes[class].bounds.transformed(&placement),
                    cells: Vec::new(),
                    at: def.at,
                })
            })
            .collect::<Result<Vec<_>, LoadError>>()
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
    stage(progress, &mut report.stages, "cell membership", |p| {
        if scene.ast.storeys.is_empty() {
            let bounds = instances.iter().fold(Aabb::EMPTY, |b, i| b.union(i.bounds));
            cells = CellGraph::grid(bounds, GRID_CELL_SIZE);
        }
        let total = instances.len();
        for (n, instance) in instances.iter_mut().enumerate() {
            instance.cells = cells.cells_touching(&instance.bounds);
            if n % 1024 == 0 {
                p.advance(n, total);
            }
        }
    });
    Ok(WorldDb {
        scene,
        classes,
        instances,
        structure,
        platforms,
        cells,
        warnings,
    })
}
