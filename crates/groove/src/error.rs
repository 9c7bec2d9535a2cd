//! The error type of this crate.

/// Everything that can go wrong in `weldscan-groove`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GrooveError {
    /// No points to work on.
    #[error("{what} is empty")]
    Empty {
        /// What.
        what: &'static str,
    },
    /// Poses and profiles do not pair up.
    #[error("{poses} flange poses but {profiles} profiles")]
    CountMismatch {
        /// Poses.
        poses: usize,
        /// Profiles.
        profiles: usize,
    },
    /// A point or pose is NaN or infinite.
    #[error("{what} is not finite")]
    NonFinite {
        /// What.
        what: &'static str,
    },
    /// A mesh triangle refers to a vertex the mesh does not have.
    #[error("mesh triangle {triangle} refers to vertex {vertex}, the mesh has {vertices} vertices (0-based indices)")]
    MeshIndex {
        /// 0-based triangle.
        triangle: usize,
        /// The vertex index it holds.
        vertex: u32,
        /// Vertices in the mesh.
        vertices: usize,
    },
    /// The profile has no groove the classifier recognises.
    #[error("no groove found: {reason}")]
    NoGroove {
        /// Why.
        reason: String,
    },
    /// Writing an export failed.
    #[error("cannot write {path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The error.
        message: String,
    },
    /// From the geometry crate.
    #[error(transparent)]
    Geometry(#[from] weldscan_geometry::GeometryError),
}
