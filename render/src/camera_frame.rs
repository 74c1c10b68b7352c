//! Camera frames as they arrive (compressed or raw, with their capture stamp and head pan) and
//! as the GPU takes them (RGBA).

use image::RgbaImage;

use crate::RenderError;

/// Pixel layouts of `sensor_msgs/Image` that the camera plane takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum RawEncoding {
    /// `rgb8`.
    Rgb8,
    /// `bgr8`.
    Bgr8,
    /// `rgba8`.
    Rgba8,
    /// `bgra8`.
    Bgra8,
    /// `mono8`.
    Mono8,
}

impl RawEncoding {
    /// Bytes per pixel.
    pub fn bytes_per_pixel(self) -> u32 {
        match self {
            Self::Rgb8 | Self::Bgr8 => 3,
            Self::Rgba8 | Self::Bgra8 => 4,
            Self::Mono8 => 1,
        }
    }
}

/// An uncompressed image as `sensor_msgs/Image` carries it.
#[derive(Clone, Debug, PartialEq)]
pub struct RawImage {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// Pixel layout.
    pub encoding: RawEncoding,
    /// Bytes per row (at least `width * bytes_per_pixel`).
    pub step: u32,
    /// `height * step` bytes, rows top to bottom.
    pub data: Vec<u8>,
}

/// What a frame's bytes are.
#[derive(Clone, Debug, PartialEq)]
pub enum FramePayload {
    /// JPEG or PNG bytes (`sensor_msgs/CompressedImage`); the format is read from the bytes.
    Compressed(Vec<u8>),
    /// Uncompressed pixels (`sensor_msgs/Image`).
    Raw(RawImage),
}

/// A camera frame as received, before decoding.
#[derive(Clone, Debug, PartialEq)]
pub struct EncodedFrame {
    /// Capture time, seconds on the process's monotonic clock.
    pub stamp_secs: f64,
    /// The robot's head pan when the frame was captured (from joint states at `stamp_secs`),
    /// radians, positive to the left; the camera plane is placed at this pan.
    pub capture_pan_rad: f32,
    /// The image.
    pub payload: FramePayload,
}

/// A camera frame ready to upload.
#[derive(Clone, Debug, PartialEq)]
pub struct DecodedFrame {
    /// Capture time, seconds.
    pub stamp_secs: f64,
    /// Head pan at capture, radians, positive to the left.
    pub capture_pan_rad: f32,
    /// The pixels, sRGB.
    pub image: RgbaImage,
}

impl EncodedFrame {
    /// Decodes the image to RGBA.
    pub fn decode(&self) -> Result<DecodedFrame, RenderError> {
        let image = match &self.payload {
            FramePayload::Compressed(bytes) => image::load_from_memory(bytes)
                .map_err(|e| RenderError::Decode {
                    stamp_secs: self.stamp_secs,
                    reason: e.to_string(),
                })?
                .into_rgba8(),
            FramePayload::Raw(raw) => raw.to_rgba()?,
        };
        Ok(DecodedFrame {
            stamp_secs: self.stamp_secs,
            capture_pan_rad: self.capture_pan_rad,
            image,
        })
    }
}

impl RawImage {
    /// Converts to RGBA; fails when the buffer is shorter than `height` rows of `step` bytes.
    pub fn to_rgba(&self) -> Result<RgbaImage, RenderError> {
        let bpp = self.encoding.bytes_per_pixel();
        let row_bytes = self.width as usize * bpp as usize;
        let size_error = || RenderError::RawImageSize {
            width: self.width,
            height: self.height,
            step: self.step,
            bytes_per_pixel: bpp,
            len: self.data.len(),
        };
        let step = self.step as usize;
        if step < row_bytes || self.data.len() < step * self.height as usize {
            return Err(size_error());
        }
        let mut out = Vec::with_capacity(self.width as usize * self.height as usize * 4);
        for row in self.data.chunks(step.max(1)).take(self.height as usize) {
            for px in row[..row_bytes].chunks_exact(bpp as usize) {
                let rgba = match (self.encoding, px) {
                    (RawEncoding::Rgb8, &[r, g, b]) => [r, g, b, 255],
                    (RawEncoding::Bgr8, &[b, g, r]) => [r, g, b, 255],
                    (RawEncoding::Rgba8, &[r, g, b, a]) => [r, g, b, a],
                    (RawEncoding::Bgra8, &[b, g, r, a]) => [r, g, b, a],
                    (RawEncoding::Mono8, &[l]) => [l, l, l, 255],
                    _ => return Err(size_error()),
                };
                out.extend_from_slice(&rgba);
            }
        }
        RgbaImage::from_raw(self.width, self.height, out).ok_or_else(size_error)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn raw_bgr_with_padding_converts() {
        let raw = RawImage {
            width: 2,
            height: 2,
            encoding: RawEncoding::Bgr8,
            step: 8,
            data: vec![1, 2, 3, 4, 5, 6, 0, 0, 7, 8, 9, 10, 11, 12, 0, 0],
        };
        let rgba = raw.to_rgba().unwrap();
        assert_eq!(rgba.get_pixel(0, 0).0, [3, 2, 1, 255]);
        assert_eq!(rgba.get_pixel(1, 1).0, [12, 11, 10, 255]);
    }

    #[test]
    fn short_raw_buffer_is_an_error() {
        let raw = RawImage {
            width: 4,
            height: 4,
            encoding: RawEncoding::Rgb8,
            step: 12,
            data: vec![0; 40],
        };
        assert!(matches!(
            raw.to_rgba(),
            Err(RenderError::RawImageSize { len: 40, .. })
        ));
    }

    #[test]
    fn garbage_is_a_decode_error() {
        let frame = EncodedFrame {
            stamp_secs: 1.5,
            capture_pan_rad: 0.0,
            payload: FramePayload::Compressed(vec![0xFF, 0xD8, 0xFF, 0x00, 0x13, 0x37]),
        };
        assert!(matches!(
            frame.decode(),
            Err(RenderError::Decode { stamp_secs, .. }) if stamp_secs == 1.5
        ));
    }
}
