//! walkedit-engine: the world database and services of WalkEdit.
//!
//! Scene files and assets are loaded into a world database: object classes (meshes and
//! behaviours), instances, and the building's structure with its cells and portals. A spatial
//! index answers the ray and point probes the editing systems ask. The Vulkan renderer draws it.

pub mod asset;
pub mod atomic_write;
pub mod building;
pub mod database;
pub mod generate;
pub mod geom;
pub mod mesh;
pub mod physics;
pub mod progress;
pub mod scene;
pub mod spatial;
pub mod view;
pub mod visibility;

// The Vulkan wrapper: the one module allowed to call `ash` (raw Vulkan is `unsafe` FFI). Every
// unsafe block there carries a `// SAFETY:` comment; the contract is stated on `GpuContext`.
#[allow(unsafe_code)]
pub mod render;
