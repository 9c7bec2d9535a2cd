//! The error type of this crate.

/// Everything that can go wrong in `weldscan-mesh`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshError {
    /// The mesh has no triangles.
    #[error("mesh has no triangles")]
    NoTriangles,
    /// A vertex with NaN or an infinite coordinate.
    #[error("vertex {index} is not finite")]
    NonFiniteVertex {
        /// Index of the vertex.
        index: usize,
    },
    /// A triangle refers to a vertex that does not exist.
    #[error("triangle {triangle} refers to vertex {vertex}, but the mesh has {vertices} vertices")]
    IndexOutOfRange {
        /// Index of the triangle.
        triangle: usize,
        /// The vertex index it holds.
        vertex: u32,
        /// Number of vertices.
        vertices: usize,
    },
    /// More vertices than 32-bit indices can address.
    #[error("mesh has {vertices} vertices, more than 32-bit indices address")]
    TooManyVertices {
        /// Number of vertices.
        vertices: usize,
    },
    /// A cross-section with fewer than 3 points.
    #[error("a cross-section needs 3 or more points, got {got}")]
    TooFewSectionPoints {
        /// Points given.
        got: usize,
    },
    /// A sweep through fewer than 2 frames.
    #[error("a sweep needs 2 or more frames, got {got}")]
    TooFewFrames {
        /// Frames given.
        got: usize,
    },
    /// A cross-section that is not a simple polygon (self-intersecting or
    /// degenerate): ear clipping found no ear.
    #[error("cross-section is not a simple polygon ({remaining} corners left untriangulated)")]
    NotSimplePolygon {
        /// Corners left when clipping stopped.
        remaining: usize,
    },
    /// An STL file could not be read or parsed.
    #[error("cannot read STL {path}: {message}")]
    Stl {
        /// The file.
        path: String,
        /// What went wrong.
        message: String,
    },
    /// parry3d refused the mesh (e.g. a topology problem).
    #[error("cannot build the query structure: {message}")]
    Query {
        /// parry3d's message.
        message: String,
    },
}
