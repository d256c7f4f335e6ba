//! The procedural building generator: furnished buildings written as scene files, plans and
//! OBJ models, deterministically from a seed.
//!
//! [`generate`] builds a preset in memory: its classes (procedural furniture meshes and
//! primitives, with behaviours), its storeys with their floor plans, and its rooms' contents.
//! The result, [`Generated`], holds the scene text laid out over files like the thesis's
//! database (see [`layout`]), the class meshes, and the [`SceneAst`] that parsing those files
//! gives — the same statements with the same source positions — so tests can compare a load
//! against it. [`Generated::write_to`] puts it on disk.
//!
//! Presets: [`Preset::Hall`], the embedded default, is an office building at the scale of the
//! thesis's Soda Hall model (seven storeys, about 17,000 objects and 3.5 million triangles); the
//! others are small scenes for tests (one room, an L-shaped room, a stacking table, two
//! storeys, a ramp, a block world).
//!
//! Conventions the structure builder must share: a slab is [`SLAB_THICKNESS`] thick with its
//! top at the storey's z, so the ceiling of a storey is at `z + height − SLAB_THICKNESS`
//! ([`ceiling`]); the presets whose rooms have ceiling fixtures end with a `roof` storey that
//! is only a slab. Everything placed rests where it belongs and nothing intersects, to 0.1 mm;
//! [`invariants::check`] proves it for a generated scene.

mod catalogue;
mod drawers;
mod floor;
mod furniture;
mod hall;
pub mod invariants;
mod layout;
pub mod obj_write;
mod office;
mod piano;
mod place;
mod primitive;
pub mod rng;
mod shapes;
mod small;
mod trig;

use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use crate::mesh::MeshData;
use crate::scene::SceneAst;

pub use primitive::{primitive_bounds, primitive_mesh};

/// Thickness of every floor slab, in metres; its top is the storey's floor.
pub const SLAB_THICKNESS: f32 = 0.2;

/// The ceiling height of a storey at `z` with floor-to-floor `height`: the underside of the
/// slab above.
#[must_use]
pub fn ceiling(z: f32, height: f32) -> f32 {
    z + height - SLAB_THICKNESS
}

/// A generated scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Preset {
    /// The embedded default: a seven-storey office building.
    Hall,
    /// One furnished office: four walls and a door.
    Room,
    /// An L-shaped room (six walls) with pictures by the inner corner.
    Corner,
    /// A table with blocks and cups stacked on it and on each other (thesis fig. 16).
    Stack,
    /// Two storeys joined by stairs and an elevator.
    Storeys,
    /// A ramp (a wedge) with boxes on the floor near it.
    Ramp,
    /// Boxes, cylinders and wedges on a floor slab, some stacked.
    Blockworld,
}

impl Preset {
    /// Every preset.
    pub const ALL: [Preset; 7] = [
        Preset::Hall,
        Preset::Room,
        Preset::Corner,
        Preset::Stack,
        Preset::Storeys,
        Preset::Ramp,
        Preset::Blockworld,
    ];

    /// Its name on the command line and in file names.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Preset::Hall => "hall",
            Preset::Room => "room",
            Preset::Corner => "corner",
            Preset::Stack => "stack",
            Preset::Storeys => "storeys",
            Preset::Ramp => "ramp",
            Preset::Blockworld => "blockworld",
        }
    }
}

impl fmt::Display for Preset {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A preset name that is not one.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown preset `{0}` (expected one of hall, room, corner, stack, storeys, ramp, blockworld)"
)]
pub struct UnknownPreset(pub String);

impl FromStr for Preset {
    type Err = UnknownPreset;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Preset::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| UnknownPreset(s.to_string()))
    }
}

/// One generated scene file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GeneratedFile {
    /// Its path relative to the output folder, with `/` separators.
    pub path: String,
    /// Its text.
    pub text: String,
}

/// A generated scene: its files, class meshes and parsed form.
#[derive(Clone, Debug, PartialEq)]
pub struct Generated {
    /// The preset.
    pub preset: Preset,
    /// The seed.
    pub seed: u64,
    /// The scene files; `files[0]` is the root `<preset>.walk`, and a statement's `FileId` is
    /// the index of its file here.
    pub files: Vec<GeneratedFile>,
    /// Class name and mesh (local coordinates, Z up) of every `mesh` class, in class order;
    /// `write_to` writes each as `models/<class>.obj` with the same triangles.
    pub meshes: Vec<(String, MeshData)>,
    /// The groups of the triangles of each mesh class that has parts (class name, groups).
    pub groups: Vec<(String, crate::mesh::MeshGroups)>,
    /// What parsing `files` gives: the same statements with the same source positions.
    pub ast: SceneAst,
}

impl Generated {
    /// Writes the scene files and the OBJ/MTL models under `dir` (creating folders, replacing
    /// each file atomically); returns the root file's path, `dir/<preset>.walk`.
    ///
    /// # Errors
    /// Any I/O error creating a folder or writing a file.
    pub fn write_to(&self, dir: &Path) -> std::io::Result<PathBuf> {
        layout::write_all(self, dir)
    }

    /// The mesh of a mesh class.
    #[must_use]
    pub fn mesh(&self, class: &str) -> Option<&MeshData> {
        self.meshes.iter().find(|(n, _)| n == class).map(|(_, m)| m)
    }

    /// The groups of a mesh class's triangles (none for a class without parts).
    #[must_use]
    pub fn groups(&self, class: &str) -> Option<&crate::mesh::MeshGroups> {
        self.groups.iter().find(|(n, _)| n == class).map(|(_, g)| g)
    }
}

/// Where the OBJ model of mesh class `class` is written, relative to the output folder.
#[must_use]
pub fn model_path(class: &str) -> String {
    format!("models/{class}.obj")
}

/// Generates a preset in memory; the same seed gives the same scene.
#[must_use]
pub fn generate(preset: Preset, seed: u64) -> Generated {
    let model = match preset {
        Preset::Hall => hall::hall(seed),
        Preset::Room => small::room(seed),
        Preset::Corner => small::corner(seed),
        Preset::Stack => small::stack(seed),
        Preset::Storeys => small::storeys(seed),
        Preset::Ramp => small::ramp(seed),
        Preset::Blockworld => small::blockworld(seed),
    };
    layout::assemble(preset, seed, model)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_parse_and_print_by_name() {
        for p in Preset::ALL {
            assert_eq!(p.to_string().parse::<Preset>(), Ok(p));
        }
        assert!("Hall".parse::<Preset>().is_err());
    }
}
