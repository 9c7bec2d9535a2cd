//! The error type of this crate.

/// Everything that can go wrong in `weldscan-profile`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProfileError {
    /// Width or height is zero.
    #[error("image is {width} × {height} pixels: both must be at least 1")]
    EmptyImage {
        /// Width (pixels).
        width: usize,
        /// Height (pixels).
        height: usize,
    },
    /// The row stride is smaller than the width.
    #[error("stride {stride} is smaller than the width {width}")]
    StrideTooSmall {
        /// Stride (samples per row).
        stride: usize,
        /// Width (pixels).
        width: usize,
    },
    /// The buffer holds fewer samples than `(height − 1) · stride + width`.
    #[error("buffer holds {got} samples, a {width} × {height} image with stride {stride} needs {need}")]
    BufferTooShort {
        /// Samples in the buffer.
        got: usize,
        /// Samples needed.
        need: usize,
        /// Width.
        width: usize,
        /// Height.
        height: usize,
        /// Stride.
        stride: usize,
    },
    /// The area of interest is empty or reaches outside the image.
    #[error(
        "area of interest x {x}, y {y}, {width} × {height} is empty or outside the {image_width} × {image_height} image"
    )]
    AoiOutsideImage {
        /// Left column.
        x: usize,
        /// Top row.
        y: usize,
        /// Width.
        width: usize,
        /// Height.
        height: usize,
        /// Image width.
        image_width: usize,
        /// Image height.
        image_height: usize,
    },
    /// The intensity threshold cannot be reached at this bit depth.
    #[error("threshold {threshold} is above the largest {bits}-bit sample value {max}")]
    ThresholdAboveBitDepth {
        /// The threshold.
        threshold: u32,
        /// Bits per sample.
        bits: u32,
        /// Largest sample value.
        max: u32,
    },
    /// The output buffer's length is not the image width.
    #[error("output buffer has {got} entries, the image has {width} columns")]
    OutputLength {
        /// Entries given.
        got: usize,
        /// Image width.
        width: usize,
    },
    /// A parameter is out of its range.
    #[error("parameter {name} = {value} is invalid: {reason}")]
    InvalidParameter {
        /// Name.
        name: &'static str,
        /// Value.
        value: f64,
        /// The valid range.
        reason: &'static str,
    },
    /// The image is taller than the extractor supports (`u16` row indices).
    #[error("image height {height} exceeds the supported {max} rows")]
    TooTall {
        /// Height.
        height: usize,
        /// Largest supported height.
        max: usize,
    },
}
