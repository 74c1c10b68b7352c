//! What the app gives the headset to show: the latest camera frames and how to place them.

use std::sync::Arc;

use embody_render::{CameraIntrinsics, CameraPlaneSettings, DecodedFrame};

/// The camera feed as the headset shows it; the app replaces it whenever a frame is decoded.
#[derive(Clone, Debug)]
pub struct CameraFeed {
    /// The latest frame per stream: `[0]` the mono (or side-by-side, or left) stream, `[1]` the
    /// right stream of a two-stream stereo camera.
    pub frames: [Option<Arc<DecodedFrame>>; 2],
    /// The camera's intrinsics (of one eye's image when side by side).
    pub intrinsics: CameraIntrinsics,
    /// Placement, stereo layout and head-motion compensation.
    pub plane: CameraPlaneSettings,
}
