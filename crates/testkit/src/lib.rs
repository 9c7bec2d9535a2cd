//! Test support of the weldscan workspace: the proptest strategies that every
//! crate's "never panics" tests draw hostile arguments from (issue #17).
//!
//! A dev-dependency only (`publish = false`); it depends on nothing of
//! weldscan, so any crate can use it without a cycle.
//!
//! ```
//! use proptest::prelude::*;
//! use proptest::strategy::ValueTree;
//! use proptest::test_runner::TestRunner;
//!
//! let mut runner = TestRunner::deterministic();
//! let x = weldscan_testkit::wild().new_tree(&mut runner).unwrap().current();
//! assert!(x.is_nan() || x.is_infinite() || x.abs() <= f64::MAX);
//! ```

use nalgebra::{Isometry3, Point2, Point3, Quaternion, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;

/// Any number, ordinary or not: three in four draws uniform in ±1000, the
/// rest one of ±0, NaN, ±∞, ±1e300, 1e-300 and `f64::MAX`.
pub fn wild() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -1e3..1e3f64,
        1 => prop::sample::select(vec![0.0, -0.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e300, -1e300, 1e-300, f64::MAX]),
    ]
}

/// A 2-D point with [`wild`] coordinates.
pub fn wild_point2() -> impl Strategy<Value = Point2<f64>> {
    (wild(), wild()).prop_map(|(x, y)| Point2::new(x, y))
}

/// A 3-D point with [`wild`] coordinates.
pub fn wild_point3() -> impl Strategy<Value = Point3<f64>> {
    (wild(), wild(), wild()).prop_map(|(x, y, z)| Point3::new(x, y, z))
}

/// A pose from [`wild`] translation and rotation-vector components (six
/// numbers; NaN and ∞ pass through `Isometry3::new` unchanged).
pub fn wild_pose_axis_angle() -> impl Strategy<Value = Isometry3<f64>> {
    prop::collection::vec(wild(), 6)
        .prop_map(|v| Isometry3::new(Vector3::new(v[0], v[1], v[2]), Vector3::new(v[3], v[4], v[5])))
}

/// A pose from [`wild`] translation and quaternion components, the
/// quaternion neither normalised nor checked: the rotation may be
/// non-unit, zero or NaN, as a damaged file or a careless caller gives it.
pub fn wild_pose_quaternion() -> impl Strategy<Value = Isometry3<f64>> {
    prop::collection::vec(wild(), 7).prop_map(|v| {
        Isometry3::from_parts(
            Translation3::new(v[0], v[1], v[2]),
            UnitQuaternion::new_unchecked(Quaternion::new(v[3], v[4], v[5], v[6])),
        )
    })
}
