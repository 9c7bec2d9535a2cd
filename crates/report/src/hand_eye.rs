//! Hand-eye figures.

use crate::{Figure, ReportError, ViewBar, view_bars};

/// What the hand-eye figure shows.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HandEyeData {
    /// Per view: how far the board origin seen through this view's chain
    /// (`base_from_flange · flange_from_camera · camera_from_board`) lies from
    /// the common estimate (mm), and why a view was left out.
    pub views: Vec<ViewBar>,
}

/// `hand_eye_deviation.svg`: board-origin deviation per view, left-out
/// views in red with their reasons.
pub fn hand_eye_figures(data: &HandEyeData) -> Result<Vec<Figure>, ReportError> {
    Ok(vec![Figure {
        file_name: "hand_eye_deviation.svg".into(),
        caption: "Board-origin deviation per view (mm); red views were left out, reasons below the chart".into(),
        svg: view_bars(
            "Hand-eye: board-origin deviation per view",
            "board-origin deviation (mm)",
            &data.views,
            "hand-eye views",
        )?,
    }])
}
