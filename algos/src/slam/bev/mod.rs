//! BEV intensity images of a CAV's local map (paper section III-B, "Sequence Descriptor based
//! Place Recognition"): the input of place recognition and of local features.
//!
//! ```text
//!  points [x, y, z, intensity] in the keyframe's sensor frame (the local map around it)
//!      |  keep z within [min_z_m, max_z_m]; drop points outside the grid
//!      v
//!  per cell: sum of intensity, count of valid points
//!      v
//!  pixel = mean intensity / the largest mean of the image, in [0, 1]; 0 where no point fell
//! ```
//!
//! The local map is a [`KeyframeWindow`]: the last N keyframes (5 by default), each with its pose
//! in the CAV's map frame and its deskewed points in its own sensor frame;
//! [`KeyframeWindow::image_at`] re-expresses them all in one keyframe's frame and images them.
//!
//! The image lies on a [`BevGrid`] centred on the keyframe's sensor: rows along y, columns along
//! x, as every raster of [`crate::bev`]. A pixel's metric position is its cell centre, so two
//! images of the same place relate by a rigid transform of the plane.

mod image;
mod window;

pub use image::{BevImage, BevParams};
pub use window::{KeyframeWindow, WindowKeyframe, DEFAULT_WINDOW_KEYFRAMES};

use crate::bev::BevGrid;
