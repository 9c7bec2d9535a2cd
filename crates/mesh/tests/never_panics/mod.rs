//! No argument values make the public functions panic (issue #17): meshes
//! with NaN or huge vertices, indices past the vertices, no triangles,
//! degenerate (zero-area) triangles; any STL bytes; any section and frames;
//! any query point, ray and range.

use std::io::Cursor;

use nalgebra::Point2;
use proptest::prelude::*;
use weldscan_mesh::{Mesh, QueryMesh};
use weldscan_testkit::{wild, wild_point3 as p3, wild_pose_axis_angle as pose};

fn mesh() -> impl Strategy<Value = Mesh> {
    (
        prop::collection::vec(p3(), 0..6),
        prop::collection::vec((0u32..7, 0u32..7, 0u32..7), 0..5),
    )
        .prop_map(|(vertices, t)| Mesh {
            vertices,
            triangles: t.into_iter().map(|(a, b, c)| [a, b, c]).collect(),
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn meshes_and_queries_never_panic(m in mesh(), other in mesh(), pose in pose(), q in p3(), dir in p3(), max_t in wild()) {
        let _ = m.validate();
        let _ = m.transformed(&pose);
        let mut joined = m.clone();
        joined.append(&other);
        let _ = joined.validate();
        if let Ok(query) = QueryMesh::new(m) {
            let _ = query.mesh();
            let _ = query.closest_point(&q);
            let _ = query.cast_ray(&q, &dir.coords, max_t);
        }
    }

    #[test]
    fn construction_never_panics(
        section in prop::collection::vec((wild(), wild()).prop_map(|(x, y)| Point2::new(x, y)), 0..6),
        (y0, y1) in (wild(), wild()),
        frames in prop::collection::vec(pose(), 0..4),
    ) {
        let _ = Mesh::extrude(&section, y0, y1);
        let _ = Mesh::sweep(&section, &frames);
    }

    /// Random bytes, and a binary STL header whose triangle count does not
    /// match the data.
    #[test]
    fn stl_reading_never_panics(bytes in prop::collection::vec(any::<u8>(), 0..300), count in any::<u32>(), ascii in any::<bool>()) {
        let _ = Mesh::read_stl(&mut Cursor::new(bytes.clone()));
        let mut binary = vec![0u8; 80];
        binary.extend(count.to_le_bytes());
        binary.extend(&bytes);
        let _ = Mesh::read_stl(&mut Cursor::new(binary));
        if ascii {
            let text = format!("solid x\nfacet normal 0 0 1\nouter loop\nvertex {}\nendloop\nendfacet\nendsolid x\n", String::from_utf8_lossy(&bytes));
            let _ = Mesh::read_stl(&mut Cursor::new(text.into_bytes()));
        }
    }
}
