//! Errors of the spatial index.

use super::{ClassId, InstanceSlot};

/// What the spatial index refuses.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SpatialError {
    /// The slot was never handed out by this index, or its instance has been removed.
    #[error("instance slot {} (generation {}) is not in the spatial index", .0.index(), .0.generation())]
    StaleSlot(InstanceSlot),
    /// The class id was not handed out by this index.
    #[error("class {} is not in the spatial index", .0.index())]
    UnknownClass(ClassId),
    /// The placement cannot be inverted (zero scale on some axis) or holds NaN or infinity.
    #[error("placement of instance {id} is not invertible or not finite")]
    SingularPlacement {
        /// The caller's id of the instance.
        id: u32,
    },
    /// The class mesh's index list is not a whole number of triangles.
    #[error("class mesh has {len} indices, not a multiple of three")]
    PartialTriangle {
        /// The length of the index list.
        len: usize,
    },
    /// A triangle of the class mesh names a vertex that does not exist.
    #[error("triangle {triangle} of the class mesh uses vertex {index}, but the mesh has {vertices} vertices")]
    IndexOutOfRange {
        /// The triangle's index.
        triangle: usize,
        /// The offending vertex index.
        index: u32,
        /// The number of vertices in the mesh.
        vertices: usize,
    },
    /// A vertex position of the class mesh holds NaN or infinity.
    #[error("vertex {vertex} of the class mesh is not finite")]
    NonFiniteVertex {
        /// The vertex's index.
        vertex: usize,
    },
}
