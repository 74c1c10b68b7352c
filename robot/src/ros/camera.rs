//! The camera over ROS, as the thesis took it: the image topic is the user's choice
//! (`/cameras/head_camera/image` on Baxter, `/camera/rgb/image_color` on an Xtion);
//! `sensor_msgs/CompressedImage` (JPEG or PNG) on `<topic>/compressed`, raw `sensor_msgs/Image`
//! on `<topic>`, and `sensor_msgs/CameraInfo` on the sibling `camera_info`.

use std::sync::Arc;

use super::msg::sensor_msgs;
use crate::{CameraFrame, CameraInfo, ImageEncoding};

/// Where the image, compressed image and camera info come from for image topic `topic`.
pub fn camera_topics(topic: &str) -> (String, String, String) {
    let topic = topic.trim_end_matches('/');
    let info = match topic.rsplit_once('/') {
        Some((parent, _)) => format!("{parent}/camera_info"),
        None => "camera_info".to_owned(),
    };
    (topic.to_owned(), format!("{topic}/compressed"), info)
}

/// The image topics among `published` (topic, type): each `sensor_msgs/Image`, and the parent
/// of each `<topic>/compressed` `sensor_msgs/CompressedImage` (a camera that publishes only
/// compressed frames), sorted, once each.
pub fn image_topics(published: &[(String, String)]) -> Vec<String> {
    let mut topics: Vec<String> = published
        .iter()
        .filter_map(|(topic, kind)| match kind.as_str() {
            "sensor_msgs/Image" => Some(topic.clone()),
            "sensor_msgs/CompressedImage" => topic.strip_suffix("/compressed").map(str::to_owned),
            _ => None,
        })
        .collect();
    topics.sort();
    topics.dedup();
    topics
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
        info: None,
        head_pan_at_capture: None,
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
        info: None,
        head_pan_at_capture: None,
    })
}

/// The calibration in a `CameraInfo`; `None` if `K` is not finite.
pub fn camera_info(msg: &sensor_msgs::CameraInfo) -> Option<CameraInfo> {
    msg.K.iter().all(|v| v.is_finite()).then(|| CameraInfo {
        width: msg.width,
        height: msg.height,
        k: msg.K,
        distortion_model: msg.distortion_model.clone(),
        d: msg.D.clone(),
    })
}

/// A compressed `frame` as a `CompressedImage` with its own stamp; `None` for a raw frame.
pub fn compressed_image_msg(frame: &CameraFrame) -> Option<sensor_msgs::CompressedImage> {
    let ImageEncoding::Compressed { format } = &frame.encoding else {
        return None;
    };
    let mut header = super::convert::header(&frame.frame_id);
    let secs = frame.stamp_secs.max(0.0);
    // Saturating casts: a stamp past 2038 or before 1970 is clamped, not wrapped.
    header.stamp.secs = secs.trunc() as i32;
    header.stamp.nsecs = ((secs.fract() * 1e9) as i32).min(999_999_999);
    Some(sensor_msgs::CompressedImage {
        header,
        format: format.clone(),
        data: frame.data.as_ref().clone(),
    })
}

/// A compressed `frame` with its calibration as `CompressedImage` and `CameraInfo`, both stamped
/// now; `None` for a raw frame or one without calibration.
pub fn frame_messages(
    frame: &CameraFrame,
) -> Option<(sensor_msgs::CompressedImage, sensor_msgs::CameraInfo)> {
    let (ImageEncoding::Compressed { format }, Some(i)) = (&frame.encoding, &frame.info) else {
        return None;
    };
    let header = super::convert::header(&frame.frame_id);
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
        format: format.clone(),
        data: frame.data.as_ref().clone(),
    };
    Some((compressed, info))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_jpeg_frame_round_trips_through_its_messages() {
        let info = CameraInfo {
            width: 4,
            height: 2,
            k: [2.0, 0.0, 1.5, 0.0, 2.0, 0.5, 0.0, 0.0, 1.0],
            distortion_model: "plumb_bob".into(),
            d: vec![0.0; 5],
        };
        let frame = CameraFrame {
            stamp_secs: 0.0,
            frame_id: "head_camera".into(),
            encoding: ImageEncoding::Compressed {
                format: "jpeg".into(),
            },
            data: Arc::new(vec![0xFF, 0xD8]),
            info: Some(info.clone()),
            head_pan_at_capture: Some(0.0),
        };
        let (compressed, msg) = frame_messages(&frame).unwrap();
        assert_eq!(
            (compressed.format.as_str(), compressed.data.len()),
            ("jpeg", 2)
        );
        assert_eq!((msg.width, msg.P[2], msg.P[3]), (4, 1.5, 0.0));
        assert_eq!(camera_info(&msg).unwrap(), info);
        let back = frame_from_compressed(compressed);
        assert_eq!((&back.data, &back.encoding), (&frame.data, &frame.encoding));
        let uncalibrated = CameraFrame {
            info: None,
            ..frame
        };
        assert!(frame_messages(&uncalibrated).is_none());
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
    fn image_topics_are_the_raw_ones_and_the_parents_of_compressed_ones() {
        let published = [
            (
                "/cameras/head_camera/image/compressed",
                "sensor_msgs/CompressedImage",
            ),
            ("/cameras/head_camera/camera_info", "sensor_msgs/CameraInfo"),
            ("/camera/rgb/image_color", "sensor_msgs/Image"),
            (
                "/camera/rgb/image_color/compressed",
                "sensor_msgs/CompressedImage",
            ),
            ("/odd_jpeg", "sensor_msgs/CompressedImage"),
            ("/robot/joint_states", "sensor_msgs/JointState"),
        ]
        .map(|(topic, kind)| (topic.to_owned(), kind.to_owned()));
        assert_eq!(
            image_topics(&published),
            ["/camera/rgb/image_color", "/cameras/head_camera/image"]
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
