//! Borrowed grayscale image buffers.

use crate::ProfileError;

/// A grayscale sample type: 8-bit or 16-bit.
pub trait Sample: Copy + Ord + Default + Into<u32> + Send + Sync + 'static {
    /// Bits per sample.
    const BITS: u32;
    /// Largest sample value.
    const MAX: u32;
}

impl Sample for u8 {
    const BITS: u32 = 8;
    const MAX: u32 = u8::MAX as u32;
}

impl Sample for u16 {
    const BITS: u32 = 16;
    const MAX: u32 = u16::MAX as u32;
}

/// A row-major grayscale image borrowed from a caller's buffer: pixel
/// `(u, v)` (column, row) is `data[v · stride + u]`.
///
/// ```
/// let buf = vec![0u8; 8 * 4];
/// let img = weldscan_profile::ImageView::new(&buf, 6, 4, 8)?; // 2 padding samples per row
/// assert_eq!(img.get(5, 3), Some(0));
/// assert_eq!(img.get(6, 3), None); // a padding sample is not a pixel
/// assert!(weldscan_profile::ImageView::new(&buf, 9, 4, 8).is_err());
/// # Ok::<(), weldscan_profile::ProfileError>(())
/// ```
#[derive(Debug, Clone, Copy)]
pub struct ImageView<'a, T: Sample> {
    data: &'a [T],
    width: usize,
    height: usize,
    stride: usize,
}

impl<'a, T: Sample> ImageView<'a, T> {
    /// Wraps `data` as a `width × height` image with `stride` samples per row.
    /// Errors on zero sizes, `stride < width` and buffers shorter than
    /// `(height − 1) · stride + width`.
    pub fn new(data: &'a [T], width: usize, height: usize, stride: usize) -> Result<Self, ProfileError> {
        if width == 0 || height == 0 {
            return Err(ProfileError::EmptyImage { width, height });
        }
        if stride < width {
            return Err(ProfileError::StrideTooSmall { stride, width });
        }
        let need = (height - 1)
            .checked_mul(stride)
            .and_then(|n| n.checked_add(width))
            .unwrap_or(usize::MAX);
        if data.len() < need {
            return Err(ProfileError::BufferTooShort {
                got: data.len(),
                need,
                width,
                height,
                stride,
            });
        }
        Ok(Self {
            data,
            width,
            height,
            stride,
        })
    }

    /// Width (columns).
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height (rows).
    pub fn height(&self) -> usize {
        self.height
    }

    /// Samples per row.
    pub fn stride(&self) -> usize {
        self.stride
    }

    /// Row `v` (`width` samples), `None` past the last row.
    pub fn row(&self, v: usize) -> Option<&'a [T]> {
        if v >= self.height {
            return None;
        }
        let start = v * self.stride;
        self.data.get(start..start + self.width)
    }

    /// Sample at column `u`, row `v`; `None` outside the image.
    pub fn get(&self, u: usize, v: usize) -> Option<T> {
        if u >= self.width || v >= self.height {
            return None;
        }
        self.data.get(v * self.stride + u).copied()
    }
}

/// A rectangular area of interest: columns `x .. x + width`, rows
/// `y .. y + height`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Aoi {
    /// Left column.
    pub x: usize,
    /// Top row.
    pub y: usize,
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
}

impl Aoi {
    /// The whole image.
    pub fn full(width: usize, height: usize) -> Self {
        Self {
            x: 0,
            y: 0,
            width,
            height,
        }
    }

    /// Checks that the area is non-empty and inside a `width × height` image.
    pub fn check(&self, image_width: usize, image_height: usize) -> Result<(), ProfileError> {
        let inside = self.width > 0
            && self.height > 0
            && self.x.checked_add(self.width).is_some_and(|r| r <= image_width)
            && self.y.checked_add(self.height).is_some_and(|b| b <= image_height);
        if inside {
            Ok(())
        } else {
            Err(ProfileError::AoiOutsideImage {
                x: self.x,
                y: self.y,
                width: self.width,
                height: self.height,
                image_width,
                image_height,
            })
        }
    }
}
