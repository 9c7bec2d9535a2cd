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
    // The README's figures (camera section), with margins of about one unit
    // in their last stated digit; the MATLAB comparison stays as a sanity
    // bound.
    assert_eq!(left_out, 21, "corners left out (window asymmetry, off the grid)");
    assert!(
        (cal.mean_error_px - 0.1822).abs() < 0.0002,
        "mean {}",
        cal.mean_error_px
    );
    assert!((cal.rms_error_px - 0.2060).abs() < 0.0002, "RMS {}", cal.rms_error_px);
    assert!(
        (i.fx - 3026.74).abs() < 0.02 && (i.fy - 3029.99).abs() < 0.02,
        "fx {} fy {}",
        i.fx,
        i.fy
    );
    assert!(
        (i.cx - 1038.21).abs() < 0.02 && (i.cy - 570.73).abs() < 0.02,
        "principal point {} {}",
        i.cx,
        i.cy
    );
    assert!(
        (cal.standard_errors[0] - 2.30).abs() < 0.01,
        "SE fx {}",
        cal.standard_errors[0]
    );
    let d = cal.camera.distortion;
    assert!(
        (d.k1 + 0.0465).abs() < 0.0001 && (d.k2 - 0.386).abs() < 0.001,
        "k1 {} k2 {}",
        d.k1,
        d.k2
    );
    assert!(cal.mean_error_px < 0.1955, "MATLAB's mean error is 0.1955 px");
    assert!((i.fx / m_fx - 1.0).abs() <= 0.001 && (i.fy / m_fy - 1.0).abs() <= 0.001);
    assert!((i.cx - m_cx).abs() <= 2.0 && (i.cy - m_cy).abs() <= 2.0);
    assert!(cal.standard_errors[0] <= m_se_fx);
}

/// What `calibrate_camera` does without `--laser`: the laser line found in
/// each image (`weldscan::board_stripe`) and the corners it reaches left
/// out, besides the window and grid checks.
#[test]
#[cfg_attr(not(weldscan_data), ignore = "needs WELDSCAN_DATA (kr16-vgroove-2019)")]
fn calibration_with_the_stripe_found_in_the_images() {
    use weldscan::board_stripe::{BoardStripeParams, find_board_stripe};
    use weldscan::camera::{
        CalibrationParams, CornerFlaw, DetectParams, GrayImage, PlanarView, calibrate, detect_checkerboard_excluding,
    };
    let Some(dir) = data_dir("calibration_with_the_stripe_found_in_the_images") else {
        return;
    };
    let cal_dir = dir.join("kr16-vgroove-2019/calibration");
    let (mut views, mut under, mut other, mut near_fraction) = (Vec::new(), 0usize, 0usize, 0.0f64);
    for view in 1..=18 {
        let img = image::open(cal_dir.join(format!("images/{view:02}.png")))
            .unwrap()
            .into_luma8();
        let (w, h) = (img.width() as usize, img.height() as usize);
        let stripe = find_board_stripe(img.as_raw(), w, h, &BoardStripeParams::default()).unwrap();
        // Against the camera's own stripe file (rows about 1.2 px apart: see
        // the profile section of the README).
        let camera: std::collections::HashMap<usize, f64> = crate::common::camera_stripe(&dir, view)
            .iter()
            .map(|p| (p.x as usize, p.y))
            .collect();
        let offs: Vec<f64> = stripe
            .points
            .iter()
            .filter_map(|p| camera.get(&(p.x as usize)).map(|v| (p.y - v).abs()))
            .collect();
        let near = offs.iter().filter(|d| **d <= 3.0).count();
        near_fraction += near as f64 / offs.len().max(1) as f64 / 18.0;
        let gray = GrayImage::new(img.as_raw(), w, h, w).unwrap();
        let board = detect_checkerboard_excluding(&gray, &DetectParams::new(10, 6), Some(&stripe))
            .unwrap_or_else(|e| panic!("view {view}: {e}"));
        for (_, f) in board.left_out() {
            if matches!(f, CornerFlaw::UnderStripe { .. }) {
                under += 1;
            } else {
                other += 1;
            }
        }
        eprintln!(
            "view {view}: stripe {} columns ({} in the camera's file; {near} of {} shared within 3 px), half-width {:.1} px, {} corners left out",
            stripe.points.len(),
            camera.len(),
            offs.len(),
            stripe.half_width_px,
            board.left_out().len()
        );
        let (object, image) = board.usable(20.0);
        views.push(PlanarView { object, image });
    }
    let cal = calibrate(&views, (2048, 1088), &CalibrationParams::default()).unwrap();
    let i = cal.camera.intrinsics;
    eprintln!(
        "stripe found: {under} corners under it and {other} others left out; on average {:.0} % of the columns shared with the camera's stripe within 3 px of it; mean {:.4} px, RMS {:.4} px, fx {:.2}, fy {:.2}, cx {:.2}, cy {:.2}, views left out {:?}",
        100.0 * near_fraction,
        cal.mean_error_px,
        cal.rms_error_px,
        i.fx,
        i.fy,
        i.cx,
        i.cy,
        cal.outlier_views
    );
    // README (camera section), to about one unit of the last digit.
    assert_eq!((under, other), (53, 4));
    assert!(
        (cal.mean_error_px - 0.1808).abs() < 0.0002,
        "mean {}",
        cal.mean_error_px
    );
    assert!((cal.rms_error_px - 0.2037).abs() < 0.0002, "RMS {}", cal.rms_error_px);
    assert_eq!(views.len(), 18);
    assert!(cal.mean_error_px <= 0.19, "mean {}", cal.mean_error_px);
}
