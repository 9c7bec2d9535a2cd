//! Groove parameters of one profile, in the laser plane.
//!
//! The profile's camera-frame points are expressed in the laser plane as
//! `(s, h)`: `s` along the stripe (the camera's x projected into the plane),
//! `h` across it, growing towards the camera (height above the part for a
//! sensor looking down). The profile is split into straight pieces by
//! sequential RANSAC with a contiguity rule (reflections and dropouts leave
//! holes, not bridges), the pieces are classified (plate tops, flanks,
//! table), and the key points are intersections of the fitted lines.

mod circle;
mod derive;
mod errors;
mod fill;
mod frame;
mod lines;
mod measure;
mod measurement;
mod model;
mod model_rounded;
mod outside;
mod pairing;
mod params;
mod root;
mod rounded;
mod segment;
mod square;
mod template;
mod thickness;

pub(crate) use errors::line_error_propagation;
pub use fill::FillSurface;
pub use frame::ProfileFrame;
pub(crate) use lines::angle_between;
pub use measure::measure_profile;
pub use measurement::{ClassUndecided, GrooveMeasurement, JointClass};
pub(crate) use pairing::{floor_then_flank, inside_opening};
pub use params::GrooveParams;
pub use segment::{Segment, segment_profile};
pub use thickness::{BackSide, ThicknessUnseen};
