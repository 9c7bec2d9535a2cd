//! The simulator's STL loader on the recording's workpiece.

use weldscan::sim::{Mesh, Scene};

use crate::common::data_dir;

#[test]
#[cfg_attr(not(weldscan_data), ignore = "needs WELDSCAN_DATA (kr16-vgroove-2019)")]
fn testpiece_stl_loads_with_the_stated_size() {
    let Some(dir) = data_dir("testpiece_stl_loads_with_the_stated_size") else {
        return;
    };
    let mesh = Mesh::from_stl(&dir.join("kr16-vgroove-2019/workpiece/testpiece.stl")).unwrap();
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for v in &mesh.vertices {
        for k in 0..3 {
            lo[k] = lo[k].min(v[k]);
            hi[k] = hi[k].max(v[k]);
        }
    }
    let mut size: Vec<f64> = (0..3).map(|k| hi[k] - lo[k]).collect();
    size.sort_by(f64::total_cmp);
    eprintln!("testpiece.stl: {} triangles, size {:?} mm", mesh.triangles.len(), size);
    // 136 × 15 × 200 mm plate
    assert!((size[0] - 15.0).abs() < 0.01 && (size[1] - 136.0).abs() < 0.01 && (size[2] - 200.0).abs() < 0.01);
    assert!(Scene::new(mesh).is_ok());
}
