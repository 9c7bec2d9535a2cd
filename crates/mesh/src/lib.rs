//! # weldscan-mesh
//!
//! Triangle meshes of workpieces for weldscan: loading STL files, checking
//! a mesh with typed errors, building prisms from cross-sections, and the
//! geometric queries the simulator (ray casting) and the groove crate's CAD
//! comparison (closest points) need. The parry3d dependency lives here and
//! only here.
//!
//! ## Conventions
//!
//! * Vertices in **mm** (`f64`), triangles as vertex indices,
//!   counter-clockwise seen from outside.
//! * A [`Mesh`] is plain data; [`QueryMesh`] is a validated mesh with its
//!   acceleration structure, built once and queried many times.
//!
//! ## Example
//!
//! ```
//! use nalgebra::{Point2, Point3, Vector3};
//! use weldscan_mesh::{Mesh, QueryMesh};
//! // A 10 × 10 mm square bar, 100 mm long along y.
//! let square = [Point2::new(0.0, 0.0), Point2::new(10.0, 0.0), Point2::new(10.0, 10.0), Point2::new(0.0, 10.0)];
//! let bar = QueryMesh::new(Mesh::extrude(&square, 0.0, 100.0)?)?;
//! let hit = bar.cast_ray(&Point3::new(5.0, 50.0, 30.0), &Vector3::new(0.0, 0.0, -1.0), 100.0).unwrap();
//! assert!((hit.t - 20.0).abs() < 1e-9);
//! let q = bar.closest_point(&Point3::new(5.0, 50.0, 12.0));
//! assert!((q - Point3::new(5.0, 50.0, 10.0)).norm() < 1e-9);
//! # Ok::<(), weldscan_mesh::MeshError>(())
//! ```

mod error;
mod mesh;
mod query;

pub use error::MeshError;
pub use mesh::Mesh;
pub use query::{QueryMesh, RayHit};
