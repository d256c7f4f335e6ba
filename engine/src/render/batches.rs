//! What one frame draws: [`FrameInput`] (the visible set, the selection, the hovered object,
//! how the selection is shown) turned into instance data and instanced draws per pass.
//!
//! Instances are grouped by class in database order, then the structure pieces (identity
//! placement) follow; each group becomes one instanced draw. With a visible set the renderer
//! draws exactly that set (the visibility system already culled it); without one it frustum
//! culls every instance and piece by its bounds. Selected instances shown transparent or as
//! wireframe are left out of the opaque pass and drawn in a second pass of their style; shown
//! as a box they are not drawn at all (the overlay lines draw the box).

use glam::{Affine3A, Mat3};

use super::error::RenderError;
use super::pipeline::{InstanceFlags, MeshStyle, INSTANCE_FLOATS};
use super::scene::{Draw, MeshRange};
use crate::database::{ObjectTable, WorldDb};
use crate::geom::Aabb;
use crate::view::{FrameInput, Frustum, SelectionDisplay, TRANSPARENT_ALPHA};

/// The instance data and draws of one frame.
#[derive(Debug, Default)]
pub(crate) struct FrameBatches {
    /// The instance buffer's contents, [`INSTANCE_FLOATS`] words each.
    pub(crate) words: Vec<u32>,
    /// The passes: opaque first, then the selection's (if any).
    pub(crate) passes: Vec<(MeshStyle, Vec<Draw>)>,
    /// Instances and pieces left out by frustum culling.
    pub(crate) culled: u32,
}

impl FrameBatches {
    /// The instance data as bytes (little-endian words).
    #[must_use]
    pub(crate) fn bytes(&self) -> Vec<u8> {
        self.words.iter().flat_map(|w| w.to_le_bytes()).collect()
    }
}

/// The geometry the renderer has: class meshes (by class index) and structure piece meshes
/// with their world bounds.
#[derive(Clone, Copy, Debug)]
pub(crate) struct MeshTable<'a> {
    /// Mesh of each class.
    pub(crate) classes: &'a [MeshRange],
    /// Mesh of each structure piece.
    pub(crate) pieces: &'a [MeshRange],
    /// World bounds of each structure piece.
    pub(crate) piece_bounds: &'a [Aabb],
    /// Car mesh of each elevator platform.
    pub(crate) platforms: &'a [MeshRange],
    /// Local bounds of each car mesh.
    pub(crate) platform_bounds: &'a [Aabb],
}

/// Appends an instance's model matrix, normal matrix, tint and flags to `out`.
fn push_instance(out: &mut Vec<u32>, placement: &Affine3A, tint: [f32; 4], flags: InstanceFlags) {
    let linear = Mat3::from(placement.matrix3);
    let normal = if linear.determinant().abs() > f32::MIN_POSITIVE {
        linear.inverse().transpose()
    } else {
        linear
    };
    let floats = glam::Mat4::from(*placement).to_cols_array();
    out.extend(floats.iter().map(|f| f.to_bits()));
    for column in [normal.x_axis, normal.y_axis, normal.z_axis] {
        out.extend(column.extend(0.0).to_array().iter().map(|f| f.to_bits()));
    }
    out.extend(tint.iter().map(|f| f.to_bits()));
    out.extend([flags.0, 0, 0, 0]);
}

/// Checks that every index of `set` is below `len`.
fn check_indices(set: &[u32], len: usize, what: &str) -> Result<(), RenderError> {
    match set.iter().find(|&&i| i as usize >= len) {
        Some(bad) => Err(RenderError::Geometry(format!(
            "{what} {bad} does not exist (the world has {len})"
        ))),
        None => Ok(()),
    }
}

/// Builds the frame's instance data and draws. `wireframe` says whether the device can draw
/// the wireframe style (else the selection is drawn solid).
pub(crate) fn frame_batches(
    db: &WorldDb,
    objects: &dyn ObjectTable,
    meshes: MeshTable<'_>,
    input: &FrameInput<'_>,
    frustum: Option<&Frustum>,
    wireframe: bool,
) -> Result<FrameBatches, RenderError> {
    let classes = meshes.classes.len();
    let count = objects.rows();
    let pieces = meshes.pieces.len();
    if u32::try_from(count + pieces).is_err() {
        return Err(RenderError::Geometry(format!(
            "{} instances",
            count + pieces
        )));
    }
    let mut culled = 0u32;
    // The instances to consider: the visible set, or all that the frustum keeps.
    let candidates: Vec<usize> = match input.visible_instances {
        Some(set) => {
            check_indices(set, count, "instance")?;
            set.iter().map(|&i| i as usize).collect()
        }
        None => {
            let kept: Vec<usize> = (0..count)
                .filter(|&i| {
                    objects
                        .bounds_of(i)
                        .is_some_and(|b| frustum.is_none_or(|f| f.intersects(&b)))
                })
                .collect();
            culled += (count - kept.len()) as u32;
            kept
        }
    };
    check_indices(input.selected, count, "selected instance")?;
    for one in [input.hovered, input.focal].into_iter().flatten() {
        check_indices(&[one], count, "highlighted instance")?;
    }
    let mut selected = vec![false; count];
    for &i in input.selected {
        selected[i as usize] = true;
    }
    let style = match input.selection_display {
        SelectionDisplay::Solid => None,
        SelectionDisplay::Transparent => Some(MeshStyle::Transparent),
        SelectionDisplay::Wireframe => wireframe.then_some(MeshStyle::Wireframe),
        SelectionDisplay::Box => Some(MeshStyle::Opaque),
    };
    let draw_selection = input.selection_display != SelectionDisplay::Box;

    let mut opaque: Vec<Vec<usize>> = vec![Vec::new(); classes];
    let mut apart: Vec<Vec<usize>> = vec![Vec::new(); classes];
    for index in candidates {
        let Some(class) = objects.class_of(index) else {
            continue;
        };
        if class >= classes {
            return Err(RenderError::Geometry(format!(
                "instance {index} is of class {class} but the renderer has {classes} classes"
            )));
        }
        if selected[index] && style.is_some() {
            if draw_selection {
                apart[class].push(index);
            }
        } else {
            opaque[class].push(index);
        }
    }
    let flags_of = |index: usize| {
        let mut flags = InstanceFlags::NONE;
        if input.hovered == Some(index as u32) {
            flags = flags | InstanceFlags::HOVERED;
        }
        if selected[index] {
            flags = flags | InstanceFlags::SELECTED;
        }
        if input.focal == Some(index as u32) {
            flags = flags | InstanceFlags::FOCAL;
        }
        flags
    };
    let mut words = Vec::with_capacity((count + pieces) * INSTANCE_FLOATS);
    let first = |words: &Vec<u32>| (words.len() / INSTANCE_FLOATS) as u32;
    let batch = |words: &mut Vec<u32>, class: usize, list: &[usize], alpha: f32| {
        let start = first(words);
        for &index in list {
            let tint = [1.0, 1.0, 1.0, alpha];
            let placement = objects.placement_of(index).unwrap_or(Affine3A::IDENTITY);
            push_instance(words, &placement, tint, flags_of(index));
        }
        Draw {
            mesh: meshes.classes[class],
            instances: start..first(words),
        }
    };
    let mut opaque_draws = Vec::new();
    for (class, list) in opaque.iter().enumerate() {
        if !list.is_empty() {
            opaque_draws.push(batch(&mut words, class, list, 1.0));
        }
    }
    let alpha = if style == Some(MeshStyle::Transparent) {
        TRANSPARENT_ALPHA
    } else {
        1.0
    };
    let mut selection_draws = Vec::new();
    for (class, list) in apart.iter().enumerate() {
        if !list.is_empty() {
            selection_draws.push(batch(&mut words, class, list, alpha));
        }
    }
    let piece_list: Vec<usize> = match input.visible_pieces {
        Some(set) => {
            check_indices(set, pieces, "structure piece")?;
            set.iter().map(|&i| i as usize).collect()
        }
        None => {
            let kept: Vec<usize> = (0..pieces)
                .filter(|&p| frustum.is_none_or(|f| f.intersects(&meshes.piece_bounds[p])))
                .collect();
            culled += (pieces - kept.len()) as u32;
            kept
        }
    };
    for piece in piece_list {
        let start = first(&words);
        push_instance(
            &mut words,
            &Affine3A::IDENTITY,
            [1.0; 4],
            InstanceFlags::NONE,
        );
        opaque_draws.push(Draw {
            mesh: meshes.pieces[piece],
            instances: start..start + 1,
        });
    }
    let cars = meshes.platforms.len().min(db.platforms.len());
    if let Some(heights) = input.platform_heights {
        if heights.len() != db.platforms.len() || heights.iter().any(|z| !z.is_finite()) {
            return Err(RenderError::Geometry(format!(
                "{} elevator car heights for {} cars (finite floor heights, one per car)",
                heights.len(),
                db.platforms.len()
            )));
        }
    }
    for car in 0..cars {
        let platform = &db.platforms[car];
        let z = match input.platform_heights {
            Some(heights) => heights[car],
            None => platform.stops.first().copied().unwrap_or(0.0),
        };
        let placement = Affine3A::from_translation(platform.car_center.extend(z));
        let bounds = meshes.platform_bounds[car].transformed(&placement);
        if frustum.is_some_and(|f| !f.intersects(&bounds)) {
            culled += 1;
            continue;
        }
        let start = first(&words);
        push_instance(&mut words, &placement, [1.0; 4], InstanceFlags::NONE);
        opaque_draws.push(Draw {
            mesh: meshes.platforms[car],
            instances: start..start + 1,
        });
    }
    let keep = |draws: Vec<Draw>| -> Vec<Draw> {
        draws
            .into_iter()
            .filter(|d| d.mesh.index_count > 0 && !d.instances.is_empty())
            .collect()
    };
    let mut passes = vec![(MeshStyle::Opaque, keep(opaque_draws))];
    if let (Some(style), true) = (style, draw_selection) {
        passes.push((style, keep(selection_draws)));
    }
    Ok(FrameBatches {
        words,
        passes,
        culled,
    })
}

/// Instances and triangles of a list of draws.
#[must_use]
pub(crate) fn count(draws: &[Draw]) -> (u32, u64) {
    let instances: u32 = draws.iter().map(|d| d.instances.len() as u32).sum();
    let triangles = draws
        .iter()
        .map(|d| u64::from(d.mesh.index_count / 3) * d.instances.len() as u64)
        .sum();
    (instances, triangles)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::database::load_generated;
    use crate::generate::{generate, Preset};
    use crate::progress::Silent;

    /// The room preset and a mesh table with one mesh per class and piece.
    fn room() -> (
        crate::database::Loaded,
        Vec<MeshRange>,
        Vec<MeshRange>,
        Vec<Aabb>,
    ) {
        let db = load_generated(&generate(Preset::Room, 1), &mut Silent)
            .expect("the room preset loads")
            .0;
        let mesh = |n: usize| MeshRange {
            first_index: n as u32 * 3,
            index_count: 3,
            vertex_offset: 0,
            structure: false,
        };
        let classes = (0..db.classes.len()).map(mesh).collect();
        let pieces = (0..db.structure.pieces.len()).map(mesh).collect();
        let bounds = db.structure.piece_bounds();
        (db, classes, pieces, bounds)
    }

    /// The flags and tint alpha of instance `n` of the batches.
    fn instance(batches: &FrameBatches, n: u32) -> (u32, f32) {
        let at = n as usize * INSTANCE_FLOATS;
        (
            batches.words[at + 32],
            f32::from_bits(batches.words[at + 31]),
        )
    }

    #[test]
    fn the_selection_goes_to_its_own_pass_in_its_style() {
        let (db, classes, pieces, piece_bounds) = room();
        let table = MeshTable {
            classes: &classes,
            pieces: &pieces,
            piece_bounds: &piece_bounds,
            platforms: &[],
            platform_bounds: &[],
        };
        let all = (db.instances.len() + db.structure.pieces.len()) as u32;
        let selected = [1u32];
        let with = |display| FrameInput {
            selected: &selected,
            hovered: Some(0),
            focal: Some(1),
            selection_display: display,
            ..FrameInput::default()
        };
        let drawn = |b: &FrameBatches| -> u32 { b.passes.iter().map(|(_, d)| count(d).0).sum() };
        let batches = |display, wireframe| {
            frame_batches(&db, &db.instances, table, &with(display), None, wireframe).unwrap()
        };

        let solid = batches(SelectionDisplay::Solid, true);
        assert_eq!(solid.passes.len(), 1);
        assert_eq!(drawn(&solid), all);

        let transparent = batches(SelectionDisplay::Transparent, true);
        let (style, draws) = &transparent.passes[1];
        assert_eq!(*style, MeshStyle::Transparent);
        assert_eq!(count(draws).0, 1);
        let (flags, alpha) = instance(&transparent, draws[0].instances.start);
        assert_eq!(flags, (InstanceFlags::SELECTED | InstanceFlags::FOCAL).0);
        assert_eq!(alpha, TRANSPARENT_ALPHA);
        assert_eq!(drawn(&transparent), all);
        // The hovered instance (0, of the first class) comes first.
        assert_eq!(instance(&transparent, 0), (InstanceFlags::HOVERED.0, 1.0));

        let wire = batches(SelectionDisplay::Wireframe, true);
        assert_eq!(wire.passes[1].0, MeshStyle::Wireframe);
        let fallback = batches(SelectionDisplay::Wireframe, false);
        assert_eq!(fallback.passes.len(), 1, "no wireframe: drawn solid");
        assert_eq!(drawn(&fallback), all);

        let boxed = batches(SelectionDisplay::Box, true);
        assert_eq!(boxed.passes.len(), 1);
        assert_eq!(drawn(&boxed), all - 1, "the boxed selection is not drawn");
    }

    #[test]
    fn a_visible_set_is_drawn_as_given_and_bad_indices_are_errors() {
        let (db, classes, pieces, piece_bounds) = room();
        let table = MeshTable {
            classes: &classes,
            pieces: &pieces,
            piece_bounds: &piece_bounds,
            platforms: &[],
            platform_bounds: &[],
        };
        let (instances, no_pieces) = ([0u32, 2], []);
        let input = FrameInput {
            visible_instances: Some(&instances),
            visible_pieces: Some(&no_pieces),
            ..FrameInput::default()
        };
        let batches = frame_batches(&db, &db.instances, table, &input, None, true).unwrap();
        assert_eq!(count(&batches.passes[0].1).0, 2);
        assert_eq!(batches.words.len(), 2 * INSTANCE_FLOATS);
        let bad = [db.instances.len() as u32];
        for input in [
            FrameInput {
                visible_instances: Some(&bad),
                ..FrameInput::default()
            },
            FrameInput {
                visible_pieces: Some(&bad[..0]),
                selected: &bad,
                ..FrameInput::default()
            },
            FrameInput {
                hovered: Some(bad[0]),
                ..FrameInput::default()
            },
        ] {
            assert!(matches!(
                frame_batches(&db, &db.instances, table, &input, None, true),
                Err(RenderError::Geometry(_))
            ));
        }
    }
}
