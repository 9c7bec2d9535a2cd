//! The error type of this crate.

use std::fmt;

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
    /// A setting is out of its range.
    #[error("parameter {name} = {value} is invalid: must be {expected}")]
    InvalidParameter {
        /// The field of the params struct.
        name: &'static str,
        /// Its value (counts converted to `f64`).
        value: f64,
        /// The range it must lie in.
        expected: &'static str,
    },
    /// The profile has no groove the classifier recognises.
    #[error("no groove found: {reason}")]
    NoGroove {
        /// Why.
        reason: NoGrooveReason,
    },
    /// Writing an export failed.
    #[error("cannot write {path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The error.
        message: String,
    },
    /// Reading an input file failed.
    #[error("cannot read {path}: {message}")]
    Read {
        /// The file.
        path: String,
        /// The error.
        message: String,
    },
    /// A PCD file (or the data for one) is malformed.
    #[error("PCD {path}:{line}: {message}")]
    Pcd {
        /// The file (`-` when writing to memory).
        path: String,
        /// 1-based line of the header or ASCII data; 0 when not tied to a line.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// From the geometry crate.
    #[error(transparent)]
    Geometry(#[from] weldscan_geometry::GeometryError),
    /// An invalid CAD mesh (feature `cad`).
    #[cfg(feature = "cad")]
    #[error(transparent)]
    Mesh(#[from] weldscan_mesh::MeshError),
}

impl GrooveError {
    /// A [`GrooveError::NoGroove`] for `reason`.
    pub(crate) fn no(reason: NoGrooveReason) -> Self {
        GrooveError::NoGroove { reason }
    }
}

/// A side of the groove in the profile (`s` growing to the right).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    /// Smaller `s`.
    Left,
    /// Larger `s`.
    Right,
}

impl fmt::Display for Side {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Side::Left => "left",
            Side::Right => "right",
        })
    }
}

/// The parts of a groove a profile does not show (see
/// [`NoGrooveReason::OutsideView`]): the profile ends, or a dropout
/// begins, where the groove goes on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct MissingParts {
    /// The left plate top.
    pub left_top: bool,
    /// The left (falling) flank.
    pub left_flank: bool,
    /// The root: where the flanks meet or end (neither flank pair seen).
    pub root: bool,
    /// The right (rising) flank.
    pub right_flank: bool,
    /// The right plate top.
    pub right_top: bool,
}

impl MissingParts {
    /// No part is missing.
    pub fn is_empty(&self) -> bool {
        *self == Self::default()
    }
}

impl fmt::Display for MissingParts {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names = [
            (self.left_top, "left plate top"),
            (self.left_flank, "left flank"),
            (self.root, "root"),
            (self.right_flank, "right flank"),
            (self.right_top, "right plate top"),
        ];
        let list: Vec<&str> = names.iter().filter(|(m, _)| *m).map(|(_, n)| *n).collect();
        f.write_str(&list.join(", "))
    }
}

/// Why no groove (or fillet, or plane-method groove, or CAD match) was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum NoGrooveReason {
    /// Segmentation found no straight piece.
    NoStraightPiece,
    /// No sloping flank between two plate tops.
    NoFlankBetweenTops,
    /// The plate top of one side is not in the profile (the groove is
    /// partly outside the view).
    PlateTopMissing {
        /// The side missing.
        side: Side,
    },
    /// The groove runs out of the profile (off-centre or partly outside
    /// the view): `missing` names the parts not seen.
    OutsideView {
        /// What the profile does not show.
        missing: MissingParts,
    },
    /// The two flanks slope the same way.
    FlanksSlopeSameWay,
    /// One sloping flank that does not reach the other plate's face (the
    /// other flank not seen?).
    FlankMissesFace,
    /// A flank is parallel to its plate top, or the flanks to each other.
    ParallelLines,
    /// The one sloping piece of a would-be single bevel lies within
    /// `flat_angle` of the plate tops' normal: both faces are square to
    /// the tops, and the pieces taken for tops are no plate tops (a T's
    /// web and flange seen from the side read so).
    SquareFaces,
    /// No two straight legs meeting at a concave corner (fillet).
    NoConcaveCorner,
    /// Fewer than two flank planes (plane method).
    TooFewPlanes,
    /// No plane in the cloud (plane method).
    NoPlane,
    /// The flank plane of one side is missing (plane method).
    FlankMissing {
        /// The side missing.
        side: Side,
    },
    /// No support points (plane method).
    NoSupport,
    /// Too few points near the CAD mesh to align it.
    TooFewNearMesh {
        /// Points found within the trim distance.
        found: usize,
        /// Points needed.
        needed: usize,
    },
}

impl fmt::Display for NoGrooveReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NoGrooveReason::NoStraightPiece => write!(f, "no straight piece in the profile"),
            NoGrooveReason::NoFlankBetweenTops => write!(f, "no sloping flank between two plate tops"),
            NoGrooveReason::PlateTopMissing { side } => {
                write!(
                    f,
                    "the {side} plate top is not in the profile (groove partly outside the view)"
                )
            }
            NoGrooveReason::OutsideView { missing } => {
                write!(f, "the groove runs out of the view: no {missing} in the profile")
            }
            NoGrooveReason::FlanksSlopeSameWay => write!(f, "the flanks slope the same way"),
            NoGrooveReason::SquareFaces => write!(
                f,
                "both faces square to the plate tops: no bevel (are the pieces taken for plate tops plate tops?)"
            ),
            NoGrooveReason::FlankMissesFace => write!(
                f,
                "one sloping flank that does not reach the other plate's face (a flank not seen?)"
            ),
            NoGrooveReason::ParallelLines => write!(f, "flank and top lines are parallel"),
            NoGrooveReason::NoConcaveCorner => write!(f, "no two straight legs meeting at a concave corner"),
            NoGrooveReason::TooFewPlanes => write!(f, "fewer than two flank planes"),
            NoGrooveReason::NoPlane => write!(f, "no plane in the cloud"),
            NoGrooveReason::FlankMissing { side } => write!(f, "no {side} flank"),
            NoGrooveReason::NoSupport => write!(f, "no support points"),
            NoGrooveReason::TooFewNearMesh { found, needed } => {
                write!(f, "{found} points near the mesh, {needed} needed")
            }
        }
    }
}
