//! [`Model`] implementations for planes and lines.

use nalgebra::{Point2, Point3};

use crate::fit::fit_line2_tls_of;
use crate::{Line2, Line3, Model, NoSums, Plane, PointMoments, fit_line2_tls, fit_line3_tls, fit_plane_tls};

/// A plane through 3-D points; residual `|signed distance|` (mm); refit by
/// total least squares, from the inliers' [`PointMoments`] that the
/// scoring passes accumulate.
pub type PlaneModel = Plane;

impl Model for Plane {
    type Datum = Point3<f64>;
    type Sums = PointMoments;
    const SAMPLE_SIZE: usize = 3;

    fn from_sample(sample: &[Point3<f64>]) -> Option<Self> {
        match sample {
            [a, b, c] => Plane::from_points(a, b, c).ok(),
            _ => None,
        }
    }

    fn fit(data: &[Point3<f64>]) -> Option<Self> {
        fit_plane_tls(data).ok()
    }

    fn fit_sums(sums: &PointMoments) -> Option<Self> {
        sums.plane().ok()
    }

    #[inline]
    fn residual(&self, p: &Point3<f64>) -> f64 {
        self.signed_distance(p).abs()
    }
}

/// A 3-D line; residual = distance (mm); refit by total least squares.
pub type Line3Model = Line3;

impl Model for Line3 {
    type Datum = Point3<f64>;
    type Sums = NoSums;
    const SAMPLE_SIZE: usize = 2;

    fn from_sample(sample: &[Point3<f64>]) -> Option<Self> {
        match sample {
            [a, b] => Line3::through(a, b).ok(),
            _ => None,
        }
    }

    fn fit(data: &[Point3<f64>]) -> Option<Self> {
        fit_line3_tls(data).ok()
    }

    #[inline]
    fn residual(&self, p: &Point3<f64>) -> f64 {
        self.distance(p)
    }
}

/// A 2-D line; residual `|signed distance|`; refit by total least squares.
pub type Line2Model = Line2;

impl Model for Line2 {
    type Datum = Point2<f64>;
    type Sums = NoSums;
    const SAMPLE_SIZE: usize = 2;

    fn from_sample(sample: &[Point2<f64>]) -> Option<Self> {
        match sample {
            [a, b] => Line2::through(a, b).ok(),
            _ => None,
        }
    }

    fn fit(data: &[Point2<f64>]) -> Option<Self> {
        fit_line2_tls(data).ok()
    }

    fn fit_indices(data: &[Point2<f64>], indices: &[usize]) -> Option<Self> {
        fit_line2_tls_of(indices.iter().map(|&i| &data[i]), indices.len()).ok()
    }

    #[inline]
    fn residual(&self, p: &Point2<f64>) -> f64 {
        self.signed_distance(p).abs()
    }
}
