//! The error type of this crate.

/// Everything that can go wrong in `weldscan-sim`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A mesh that is invalid or could not be loaded or triangulated.
    #[error(transparent)]
    Mesh(#[from] weldscan_mesh::MeshError),
    /// A parameter out of range.
    #[error("parameter {name} = {value} is invalid: {reason}")]
    InvalidParameter {
        /// Name.
        name: &'static str,
        /// Value.
        value: f64,
        /// Valid range.
        reason: &'static str,
    },
    /// The laser plane contains the camera centre or is parallel to every
    /// viewing ray: nothing can be triangulated.
    #[error("degenerate rig: {reason}")]
    DegenerateRig {
        /// Why.
        reason: &'static str,
    },
    /// From the camera model.
    #[error(transparent)]
    Camera(#[from] weldscan_camera::CameraError),
}
