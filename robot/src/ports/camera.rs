//! Camera images from the robot, as they came off the wire or out of the simulator's renderer.

use std::sync::Arc;

/// How a frame's bytes are encoded.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ImageEncoding {
    /// A compressed image as `CompressedImage.format` names it (`jpeg`, `png`, or e.g.
    /// `rgb8; jpeg compressed bgr8`); decoding is the renderer's.
    Compressed {
        /// The `format` field.
        format: String,
    },
    /// Raw pixels (`Image`).
    Raw {
        /// `rgb8`, `bgr8`, `mono8`, `bgra8`, ...
        encoding: String,
        /// Pixels.
        width: u32,
        /// Rows.
        height: u32,
        /// Bytes per row.
        step: u32,
    },
}

/// The pinhole calibration a `sensor_msgs/CameraInfo` carries.
#[derive(Clone, Debug, PartialEq)]
pub struct CameraInfo {
    /// Image size the calibration is for.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// `K`, row-major 3x3.
    pub k: [f64; 9],
    /// Distortion model (`plumb_bob`, ...).
    pub distortion_model: String,
    /// Its coefficients.
    pub d: Vec<f64>,
}

/// One camera frame.
#[derive(Clone, Debug, PartialEq)]
pub struct CameraFrame {
    /// The image's stamp, seconds since the Unix epoch (ROS wall time).
    pub stamp_secs: f64,
    /// The frame the image is in (`head_camera`, `camera_rgb_optical_frame`).
    pub frame_id: String,
    /// How `data` is encoded.
    pub encoding: ImageEncoding,
    /// The bytes, shared (a frame can be megabytes).
    pub data: Arc<Vec<u8>>,
    /// The camera's calibration, once known (ROS sends it on its own topic).
    pub info: Option<CameraInfo>,
    /// Baxter's head pan when the frame was captured, radians, where known, so a viewer can
    /// place the image where the camera looked rather than where the head is now.
    pub head_pan_at_capture: Option<f64>,
}

/// A robot's cameras.
pub trait CameraSource: Send + Sync {
    /// The cameras on offer, by name (a ROS image topic, or a simulated camera's name); the first
    /// is the default.
    fn camera_names(&self) -> Vec<String>;

    /// Makes `camera` the one delivered, where a source delivers one camera at a time (over ROS
    /// each camera is a subscription). A source that has every camera's frames at hand, as the
    /// simulator does, needs nothing.
    fn choose_camera(&self, _camera: &str) {}

    /// Delivers `cameras` as well as the chosen one, until called again (a recording takes
    /// several cameras at once; `&[]` ends it). A source that has every camera's frames at
    /// hand needs nothing.
    fn deliver_also(&self, _cameras: &[String]) {}

    /// The newest frame of `camera`, `None` before the first.
    fn latest_frame(&self, camera: &str) -> Option<CameraFrame>;
}
