//! The named parameters of a measured joint, as one typed list.
//!
//! Every parameter has a JSON name ([`GrooveParameter::key`]) that carries
//! its unit: `_mm` lengths, `_mm2` areas, `_deg` angles. The values
//! [`GrooveMeasurement::value`](crate::GrooveMeasurement::value) and the
//! statistics of [`SeamReport`](crate::SeamReport) are in those units, so a
//! writer iterates [`GrooveParameter::ALL`] and needs no table of its own.
//! Angles are degrees at this boundary only: every field of the measurement
//! structs is in radians.

use std::fmt;

/// The unit of a parameter's value at the JSON boundary.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ParameterUnit {
    /// Millimetres.
    Millimetre,
    /// Square millimetres.
    SquareMillimetre,
    /// Degrees (the measurement structs hold radians).
    Degree,
}

/// A parameter of a weld joint's cross-section (names of ISO 9692-1 in the
/// docs: `t`, `α`, `β`, `b`, `c`, `R`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum GrooveParameter {
    /// Plate thickness `t`: plate top to the support beside the plates (mm).
    Thickness,
    /// Distance between the top edges of the groove (mm).
    TopWidth,
    /// Depth of the root below the left plate top (mm).
    Depth,
    /// Left flank's angle from the plate normal, `β` of that side (°).
    LeftBevel,
    /// Right flank's angle from the plate normal, `β` of that side (°).
    RightBevel,
    /// Angle between the flanks, `α` (°); a fillet's angle between its legs.
    IncludedAngle,
    /// Root gap `b` between the flanks' lower ends (mm).
    RootGap,
    /// Root face `c`: height of the flank ends above the floor (mm).
    RootFace,
    /// Cross-section area of the groove below the edge chord (mm²).
    Area,
    /// Hi-lo: right plate top minus left plate top (mm).
    Misalignment,
    /// Radius `R` of a U or J groove's bottom arc (mm).
    BottomRadius,
}

impl GrooveParameter {
    /// Every parameter, in the order reports list them.
    pub const ALL: [GrooveParameter; 11] = [
        GrooveParameter::Thickness,
        GrooveParameter::TopWidth,
        GrooveParameter::Depth,
        GrooveParameter::LeftBevel,
        GrooveParameter::RightBevel,
        GrooveParameter::IncludedAngle,
        GrooveParameter::RootGap,
        GrooveParameter::RootFace,
        GrooveParameter::Area,
        GrooveParameter::Misalignment,
        GrooveParameter::BottomRadius,
    ];

    /// The JSON name, unit included (`"top_width_mm"`, `"included_angle_deg"`).
    ///
    /// ```
    /// use weldscan_groove::GrooveParameter;
    /// assert_eq!(GrooveParameter::IncludedAngle.key(), "included_angle_deg");
    /// assert_eq!(GrooveParameter::Area.to_string(), "area_mm2");
    /// ```
    pub fn key(self) -> &'static str {
        match self {
            GrooveParameter::Thickness => "thickness_mm",
            GrooveParameter::TopWidth => "top_width_mm",
            GrooveParameter::Depth => "depth_mm",
            GrooveParameter::LeftBevel => "left_bevel_deg",
            GrooveParameter::RightBevel => "right_bevel_deg",
            GrooveParameter::IncludedAngle => "included_angle_deg",
            GrooveParameter::RootGap => "root_gap_mm",
            GrooveParameter::RootFace => "root_face_mm",
            GrooveParameter::Area => "area_mm2",
            GrooveParameter::Misalignment => "misalignment_mm",
            GrooveParameter::BottomRadius => "bottom_radius_mm",
        }
    }

    /// The parameter of a JSON name ([`key`](Self::key)); `None` for others.
    pub fn from_key(key: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.key() == key)
    }

    /// The unit of its value at the JSON boundary.
    pub fn unit(self) -> ParameterUnit {
        match self {
            GrooveParameter::LeftBevel | GrooveParameter::RightBevel | GrooveParameter::IncludedAngle => {
                ParameterUnit::Degree
            }
            GrooveParameter::Area => ParameterUnit::SquareMillimetre,
            _ => ParameterUnit::Millimetre,
        }
    }

    /// An internal value (mm, mm², rad) in the JSON unit (mm, mm², °).
    pub fn to_json_unit(self, internal: f64) -> f64 {
        match self.unit() {
            ParameterUnit::Degree => internal.to_degrees(),
            _ => internal,
        }
    }
}

impl fmt::Display for GrooveParameter {
    /// The JSON name ([`GrooveParameter::key`]).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.key())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_are_unique_and_round_trip() {
        for p in GrooveParameter::ALL {
            assert_eq!(GrooveParameter::from_key(p.key()), Some(p));
            assert_eq!(GrooveParameter::ALL.iter().filter(|q| q.key() == p.key()).count(), 1);
        }
        assert_eq!(GrooveParameter::from_key("top_width"), None);
    }
}
