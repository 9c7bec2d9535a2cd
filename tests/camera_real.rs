//! Camera calibration of the 18 kr16-vgroove-2019 images against the MATLAB
//! reference recorded with them.

use crate::common::data_dir;

#[test]
#[cfg_attr(not(weldscan_data), ignore = "needs WELDSCAN_DATA (kr16-vgroove-2019)")]
fn calibration_of_the_18_images_beats_the_2019_reference() {
    let Some(dir) = data_dir("calibration_of_the_18_images_beats_the_2019_reference") else {
        return;
    };
    let cal_dir = dir.join("kr16-vgroove-2019/calibration");
    let reference: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(cal_dir.join("matlab_reference.json")).unwrap()).unwrap();
    let k = &reference["camera_matrix"];
    let (m_fx, m_fy) = (k[0][0].as_f64().unwrap(), k[1][1].as_f64().unwrap());
    // MATLAB pixels are 1-based.
    let (m_cx, m_cy) = (k[0][2].as_f64().unwrap() - 1.0, k[1][2].as_f64().unwrap() - 1.0);
    let m_se_fx = reference["focal_length_standard_error_px"][0].as_f64().unwrap();

    let rec = crate::common::recording_camera(&dir);
    let left_out: usize = rec.views.iter().map(|v| 60 - v.object.len()).sum();
    let cal = &rec.calibration;
    let i = cal.camera.intrinsics;
    eprintln!(
        "18/18 boards; {left_out} of 1080 corners left out as disturbed; mean {:.4} px, RMS {:.4} px; \
         fx {:.2} (MATLAB {m_fx}), fy {:.2} (MATLAB {m_fy}), cx {:.2} (MATLAB {m_cx}), cy {:.2} (MATLAB {m_cy}), \
         SE fx {:.3} (MATLAB {m_se_fx}), k1 {:.5}, k2 {:.5}",
        cal.mean_error_px,
        cal.rms_error_px,
        i.fx,
        i.fy,
        i.cx,
        i.cy,
        cal.standard_errors[0],
        cal.camera.distortion.k1,
        cal.camera.distortion.k2
    );
    assert!(
        cal.mean_error_px <= 0.19,
        "mean reprojection error {}",
        cal.mean_error_px
    );
    assert!((i.fx / m_fx - 1.0).abs() <= 0.005, "fx {}", i.fx);
    assert!((i.fy / m_fy - 1.0).abs() <= 0.005, "fy {}", i.fy);
    assert!(
        (i.cx - m_cx).abs() <= 5.0 && (i.cy - m_cy).abs() <= 5.0,
        "principal point {} {}",
        i.cx,
        i.cy
    );
    assert!(
        cal.standard_errors[0] <= 1.5 * m_se_fx,
        "SE fx {}",
        cal.standard_errors[0]
    );
    // The laser line crosses few corners: leaving them out must stay rare.
    assert!(left_out <= 54, "{left_out} corners left out (more than 5 %)");
}
