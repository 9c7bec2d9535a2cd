//! Tests of weldscan-mesh: validation errors, STL round trip, queries.

mod never_panics;

use nalgebra::{Point2, Point3, Vector3};
use proptest::prelude::*;
use weldscan_mesh::{Mesh, MeshError, QueryMesh};

fn square() -> Vec<Point2<f64>> {
    vec![
        Point2::new(0.0, 0.0),
        Point2::new(10.0, 0.0),
        Point2::new(10.0, 10.0),
        Point2::new(0.0, 10.0),
    ]
}

#[test]
fn bad_meshes_are_typed_errors() {
    assert_eq!(Mesh::default().validate(), Err(MeshError::NoTriangles));
    let nan = Mesh {
        vertices: vec![Point3::origin(), Point3::new(f64::NAN, 0.0, 0.0), Point3::origin()],
        triangles: vec![[0, 1, 2]],
    };
    assert_eq!(nan.validate(), Err(MeshError::NonFiniteVertex { index: 1 }));
    assert!(matches!(
        QueryMesh::new(nan),
        Err(MeshError::NonFiniteVertex { index: 1 })
    ));
    assert_eq!(
        Mesh::extrude(&square()[..2], 0.0, 1.0),
        Err(MeshError::TooFewSectionPoints { got: 2 })
    );
    // Collinear corners enclose nothing: no ear to clip.
    let flat = [
        Point2::new(0.0, 0.0),
        Point2::new(1.0, 0.0),
        Point2::new(2.0, 0.0),
        Point2::new(3.0, 0.0),
    ];
    assert_eq!(
        Mesh::extrude(&flat, 0.0, 1.0),
        Err(MeshError::NotSimplePolygon { remaining: 4 })
    );
    assert!(matches!(
        Mesh::from_stl(std::path::Path::new("/nonexistent.stl")),
        Err(MeshError::Stl { .. })
    ));
    assert!(matches!(
        Mesh::read_stl(&mut std::io::Cursor::new(b"not an stl".to_vec())),
        Err(MeshError::Stl { .. })
    ));
}

#[test]
fn a_bar_answers_ray_and_closest_point_queries_exactly() {
    let mut bar = Mesh::extrude(&square(), 0.0, 100.0).unwrap();
    let moved = bar.transformed(&nalgebra::Isometry3::translation(0.0, 0.0, 50.0));
    bar.append(&moved);
    assert_eq!(bar.triangles.len(), 2 * (8 + 4));
    let q = QueryMesh::new(bar).unwrap();
    // From above, the moved copy's top (z = 60) is hit first.
    let hit = q
        .cast_ray(&Point3::new(5.0, 50.0, 100.0), &Vector3::new(0.0, 0.0, -1.0), 200.0)
        .unwrap();
    assert!((hit.t - 40.0).abs() < 1e-9 && (hit.normal.z.abs() - 1.0).abs() < 1e-12);
    assert!(
        q.cast_ray(&Point3::new(50.0, 50.0, 100.0), &Vector3::new(0.0, 0.0, -1.0), 200.0)
            .is_none()
    );
    let c = q.closest_point(&Point3::new(15.0, 20.0, 5.0));
    assert!((c - Point3::new(10.0, 20.0, 5.0)).norm() < 1e-9);
}

proptest! {
    #[test]
    fn extruded_convex_polygons_are_valid_and_closed(n in 3usize..12, r in 1.0f64..50.0, len in 1.0f64..100.0) {
        let section: Vec<Point2<f64>> = (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                Point2::new(r * a.cos(), r * a.sin())
            })
            .collect();
        let mesh = Mesh::extrude(&section, 0.0, len).unwrap();
        prop_assert_eq!(mesh.triangles.len(), 2 * n + 2 * (n - 2));
        // Closed and consistently oriented: every directed edge appears
        // once, and its reverse once.
        let mut edges = std::collections::HashMap::new();
        for t in &mesh.triangles {
            for k in 0..3 {
                *edges.entry((t[k], t[(k + 1) % 3])).or_insert(0) += 1;
            }
        }
        prop_assert!(edges.iter().all(|(&(a, b), &c)| c == 1 && edges.get(&(b, a)) == Some(&1)));
        // A ray down the axis from outside hits the near cap.
        let q = QueryMesh::new(mesh).unwrap();
        let hit = q.cast_ray(&Point3::new(0.0, -10.0, 0.0), &Vector3::new(0.0, 1.0, 0.0), 1e3).unwrap();
        prop_assert!((hit.t - 10.0).abs() < 1e-9);
    }

    #[test]
    fn validation_never_panics(vs in prop::collection::vec((-1e3f64..1e3, prop::num::f64::ANY, -1e3f64..1e3), 0..6),
                               ts in prop::collection::vec([0u32..8, 0u32..8, 0u32..8], 0..6)) {
        let mesh = Mesh { vertices: vs.iter().map(|&(x, y, z)| Point3::new(x, y, z)).collect(), triangles: ts };
        if mesh.validate().is_ok() {
            let _ = QueryMesh::new(mesh);
        }
    }
}
