//! The robot's camera frames as the renderers take them: the payload, the head pan at capture
//! and the calibration with its lens distortion. The desktop panel and the headset both use it.

use embody_render::{
    CameraIntrinsics, EncodedFrame, FramePayload, PlumbBob, RawEncoding, RawImage, RenderError,
};
use embody_robot::{CameraFrame, CameraInfo, ImageEncoding};

/// Why a frame cannot be shown.
#[derive(Debug, thiserror::Error)]
pub enum CameraFeedError {
    /// A raw pixel layout the camera plane does not take.
    #[error("image encoding `{0}` is not one of rgb8, bgr8, rgba8, bgra8, mono8")]
    Encoding(String),
    /// A calibration that cannot be drawn with.
    #[error("camera calibration: {0}")]
    Calibration(#[from] RenderError),
}

/// `frame` for the decoder; `head_pan_now` places it when the frame does not say where the head
/// was at capture.
pub fn encoded_frame(
    frame: &CameraFrame,
    head_pan_now: f64,
) -> Result<EncodedFrame, CameraFeedError> {
    let payload = match &frame.encoding {
        ImageEncoding::Compressed { .. } => FramePayload::Compressed(frame.data.to_vec()),
        ImageEncoding::Raw {
            encoding,
            width,
            height,
            step,
        } => FramePayload::Raw(RawImage {
            width: *width,
            height: *height,
            encoding: raw_encoding(encoding)?,
            step: *step,
            data: frame.data.to_vec(),
        }),
        other => return Err(CameraFeedError::Encoding(format!("{other:?}"))),
    };
    Ok(EncodedFrame {
        stamp_secs: frame.stamp_secs,
        capture_pan_rad: frame.head_pan_at_capture.unwrap_or(head_pan_now) as f32,
        payload,
    })
}

fn raw_encoding(name: &str) -> Result<RawEncoding, CameraFeedError> {
    Ok(match name {
        "rgb8" => RawEncoding::Rgb8,
        "bgr8" => RawEncoding::Bgr8,
        "rgba8" => RawEncoding::Rgba8,
        "bgra8" => RawEncoding::Bgra8,
        "mono8" => RawEncoding::Mono8,
        other => return Err(CameraFeedError::Encoding(other.to_owned())),
    })
}

/// The renderer's intrinsics for `info`: its pinhole, and its `plumb_bob` coefficients (the only
/// model Baxter's cameras and the simulator's use; another model is drawn without distortion).
pub fn intrinsics_of(info: &CameraInfo) -> Result<CameraIntrinsics, RenderError> {
    let k = info.k.map(|v| v as f32);
    let pinhole = CameraIntrinsics::new(k[0], k[4], k[2], k[5], info.width, info.height)?;
    if info.distortion_model != "plumb_bob" {
        return Ok(pinhole);
    }
    let mut d = [0.0_f32; 5];
    for (slot, value) in d.iter_mut().zip(&info.d) {
        *slot = *value as f32;
    }
    pinhole.with_distortion(PlumbBob::from_ros(d))
}

/// A camera with no calibration yet: no distortion, and drawn in a view whose field of view is
/// the camera's own, its focal length cancels out and the image fills the view as sent.
pub fn uncalibrated((width, height): (u32, u32)) -> Result<CameraIntrinsics, RenderError> {
    let f = width.max(1) as f32;
    CameraIntrinsics::new(
        f,
        f,
        (width as f32 - 1.0) / 2.0,
        (height as f32 - 1.0) / 2.0,
        width,
        height,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn info(d: Vec<f64>, model: &str) -> CameraInfo {
        CameraInfo {
            width: 640,
            height: 480,
            k: [525.0, 0.0, 319.5, 0.0, 525.0, 239.5, 0.0, 0.0, 1.0],
            distortion_model: model.to_owned(),
            d,
        }
    }

    #[test]
    fn plumb_bob_coefficients_reach_the_renderer_in_ros_order() {
        let intrinsics =
            intrinsics_of(&info(vec![0.1, -0.2, 0.001, 0.002, 0.05], "plumb_bob")).unwrap();
        assert_eq!(
            intrinsics.distortion,
            PlumbBob::from_ros([0.1, -0.2, 0.001, 0.002, 0.05])
        );
        assert_eq!(intrinsics.pinhole.fx, 525.0);
        assert_eq!(intrinsics.pinhole.cy, 239.5);
        let other = intrinsics_of(&info(vec![0.1], "equidistant")).unwrap();
        assert_eq!(other.distortion, PlumbBob::default());
    }

    #[test]
    fn an_unknown_raw_encoding_is_an_error_naming_it() {
        let frame = CameraFrame {
            stamp_secs: 1.0,
            frame_id: "camera".to_owned(),
            encoding: ImageEncoding::Raw {
                encoding: "yuv422".to_owned(),
                width: 2,
                height: 1,
                step: 4,
            },
            data: std::sync::Arc::new(vec![0; 4]),
            info: None,
            head_pan_at_capture: Some(0.25),
        };
        let error = encoded_frame(&frame, 0.0).unwrap_err();
        assert!(error.to_string().contains("yuv422"), "{error}");
    }
}
