//! The camera over ROS, as the thesis took it: the image topic is the user's choice
//! (`/cameras/head_camera/image` on Baxter, `/camera/rgb/image_color` on an Xtion);
//! `sensor_msgs/CompressedImage` (JPEG or PNG) on `<topic>/compressed`, raw `sensor_msgs/Image`
//! on `<topic>`, and `sensor_msgs/CameraInfo` on the sibling `camera_info`.

use std::sync::Arc;

use parking_lot::Mutex;

use super::msg::sensor_msgs;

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

/// One camera frame as it came off the wire.
#[derive(Clone, Debug, PartialEq)]
pub struct CameraFrame {
    /// The image's header stamp, seconds since the Unix epoch (ROS wall time).
    pub stamp_secs: f64,
    /// The header's frame.
    pub frame_id: String,
    /// How `data` is encoded.
    pub encoding: ImageEncoding,
    /// The bytes, shared (a frame can be megabytes).
    pub data: Arc<Vec<u8>>,
}

/// The pinhole intrinsics in a `CameraInfo`.
#[derive(Clone, Debug, PartialEq)]
pub struct CameraIntrinsics {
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

/// Where the image, compressed image and camera info come from for image topic `topic`.
pub fn camera_topics(topic: &str) -> (String, String, String) {
    let topic = topic.trim_end_matches('/');
    let info = match topic.rsplit_once('/') {
        Some((parent, _)) => format!("{parent}/camera_info"),
        None => "camera_info".to_owned(),
    };
    (topic.to_owned(), format!("{topic}/compressed"), info)
}

fn stamp(header: &super::msg::std_msgs::Header) -> f64 {
    f64::from(header.stamp.secs) + f64::from(header.stamp.nsecs) * 1e-9
}

/// A compressed frame.
pub fn frame_from_compressed(msg: sensor_msgs::CompressedImage) -> CameraFrame {
    CameraFrame {
        stamp_secs: stamp(&msg.header),
        frame_id: msg.header.frame_id,
        encoding: ImageEncoding::Compressed { format: msg.format },
        data: Arc::new(msg.data),
    }
}

/// A raw frame; `None` if its buffer is shorter than `step * height`.
pub fn frame_from_raw(msg: sensor_msgs::Image) -> Option<CameraFrame> {
    let needed = u64::from(msg.step) * u64::from(msg.height);
    if (msg.data.len() as u64) < needed {
        return None;
    }
    Some(CameraFrame {
        stamp_secs: stamp(&msg.header),
        frame_id: msg.header.frame_id,
        encoding: ImageEncoding::Raw {
            encoding: msg.encoding,
            width: msg.width,
            height: msg.height,
            step: msg.step,
        },
        data: Arc::new(msg.data),
    })
}

/// The intrinsics in a `CameraInfo`; `None` if `K` is not finite.
pub fn intrinsics(msg: &sensor_msgs::CameraInfo) -> Option<CameraIntrinsics> {
    msg.K
        .iter()
        .all(|v| v.is_finite())
        .then(|| CameraIntrinsics {
            width: msg.width,
            height: msg.height,
            k: msg.K,
            distortion_model: msg.distortion_model.clone(),
            d: msg.D.clone(),
        })
}

/// A JPEG camera image with its intrinsics, as a publisher sends them.
#[derive(Clone, Debug, PartialEq)]
pub struct JpegImage {
    /// The JPEG bytes.
    pub jpeg: Arc<Vec<u8>>,
    /// The frame the image is in (`head_camera`).
    pub frame_id: String,
    /// The camera's intrinsics, for `camera_info`.
    pub intrinsics: CameraIntrinsics,
}

/// The newest image of a camera that is drawn outside the ROS node (the simulator's head camera,
/// rendered on the GPU): the drawing thread replaces it, the node publishes whatever is newest.
#[derive(Clone, Default)]
pub struct CameraFeed(Arc<Mutex<Option<(u64, JpegImage)>>>);

impl CameraFeed {
    /// Replaces the newest image.
    pub fn put(&self, image: JpegImage) {
        let mut slot = self.0.lock();
        let count = slot.as_ref().map_or(1, |(n, _)| n + 1);
        *slot = Some((count, image));
    }

    /// The newest image if it is newer than the one numbered `seen`, with its number.
    pub fn newer_than(&self, seen: u64) -> Option<(u64, JpegImage)> {
        self.0.lock().as_ref().filter(|(n, _)| *n > seen).cloned()
    }
}

impl std::fmt::Debug for CameraFeed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("CameraFeed")
    }
}

impl PartialEq for CameraFeed {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

/// `image` as `CompressedImage` and `CameraInfo`, both stamped now.
pub fn jpeg_messages(image: &JpegImage) -> (sensor_msgs::CompressedImage, sensor_msgs::CameraInfo) {
    let header = super::convert::header(&image.frame_id);
    let i = &image.intrinsics;
    let k = i.k;
    let info = sensor_msgs::CameraInfo {
        header: header.clone(),
        width: i.width,
        height: i.height,
        distortion_model: i.distortion_model.clone(),
        D: i.d.clone(),
        K: k,
        R: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
        // A monocular camera's projection is K with a zero fourth column.
        P: [
            k[0], k[1], k[2], 0.0, k[3], k[4], k[5], 0.0, k[6], k[7], k[8], 0.0,
        ],
        ..Default::default()
    };
    let compressed = sensor_msgs::CompressedImage {
        header,
        format: "jpeg".to_owned(),
        data: image.jpeg.as_ref().clone(),
    };
    (compressed, info)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_feed_hands_out_each_image_once() {
        let feed = CameraFeed::default();
        assert!(feed.newer_than(0).is_none());
        let image = JpegImage {
            jpeg: Arc::new(vec![0xFF, 0xD8]),
            frame_id: "head_camera".into(),
            intrinsics: CameraIntrinsics {
                width: 4,
                height: 2,
                k: [2.0, 0.0, 1.5, 0.0, 2.0, 0.5, 0.0, 0.0, 1.0],
                distortion_model: "plumb_bob".into(),
                d: vec![0.0; 5],
            },
        };
        feed.put(image.clone());
        let (n, got) = feed.newer_than(0).unwrap();
        assert_eq!(got, image);
        assert!(feed.newer_than(n).is_none());
        let (compressed, info) = jpeg_messages(&got);
        assert_eq!(
            (compressed.format.as_str(), compressed.data.len()),
            ("jpeg", 2)
        );
        assert_eq!((info.width, info.P[2], info.P[3]), (4, 1.5, 0.0));
        // Round trip through the reader side.
        assert_eq!(intrinsics(&info).unwrap(), image.intrinsics);
    }

    #[test]
    fn topics_follow_image_transport() {
        assert_eq!(
            camera_topics("/cameras/head_camera/image"),
            (
                "/cameras/head_camera/image".to_owned(),
                "/cameras/head_camera/image/compressed".to_owned(),
                "/cameras/head_camera/camera_info".to_owned()
            )
        );
    }

    #[test]
    fn short_raw_buffers_are_refused() {
        let msg = sensor_msgs::Image {
            width: 2,
            height: 2,
            step: 6,
            encoding: "rgb8".into(),
            data: vec![0; 11],
            ..Default::default()
        };
        assert_eq!(frame_from_raw(msg.clone()), None);
        let ok = sensor_msgs::Image {
            data: vec![0; 12],
            ..msg
        };
        assert!(frame_from_raw(ok).is_some());
    }
}
