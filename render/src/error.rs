//! The crate's error type.

/// What can go wrong in `embody-render`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// No GPU adapter matched the requested backends.
    #[error("no GPU adapter found for backends {backends}: {reason}")]
    NoAdapter {
        /// The backends that were searched (from `WGPU_BACKEND`, or the default).
        backends: String,
        /// Why the request failed.
        reason: String,
    },
    /// The adapter refused to create a device.
    #[error("could not create a device on {adapter}: {reason}")]
    NoDevice {
        /// The adapter's name.
        adapter: String,
        /// Why the request failed.
        reason: String,
    },
    /// Camera intrinsics that cannot describe a camera (non-finite, non-positive focal length or size).
    #[error(
        "invalid camera intrinsics: fx {fx}, fy {fy}, cx {cx}, cy {cy}, {width}x{height} ({reason})"
    )]
    InvalidIntrinsics {
        /// Focal length in x, pixels.
        fx: f32,
        /// Focal length in y, pixels.
        fy: f32,
        /// Principal point x, pixels.
        cx: f32,
        /// Principal point y, pixels.
        cy: f32,
        /// Image width, pixels.
        width: u32,
        /// Image height, pixels.
        height: u32,
        /// Which check failed.
        reason: &'static str,
    },
    /// A field of view whose edges are not finite, not strictly inside ±90°, or not ordered.
    #[error(
        "invalid field of view: left {left_rad} right {right_rad} up {up_rad} down {down_rad} (radians)"
    )]
    InvalidFov {
        /// Left edge angle, radians (negative for a centred view).
        left_rad: f32,
        /// Right edge angle, radians.
        right_rad: f32,
        /// Upper edge angle, radians.
        up_rad: f32,
        /// Lower edge angle, radians (negative for a centred view).
        down_rad: f32,
    },
    /// A camera frame that could not be decoded.
    #[error("camera frame at {stamp_secs} s could not be decoded: {reason}")]
    Decode {
        /// The frame's capture stamp, seconds.
        stamp_secs: f64,
        /// The decoder's message.
        reason: String,
    },
    /// A raw image whose buffer does not hold `height` rows of `step` bytes.
    #[error(
        "raw image {width}x{height}, step {step} bytes, {bytes_per_pixel} bytes per pixel, has {len} bytes"
    )]
    RawImageSize {
        /// Width, pixels.
        width: u32,
        /// Height, pixels.
        height: u32,
        /// Bytes per row.
        step: u32,
        /// Bytes per pixel of the encoding.
        bytes_per_pixel: u32,
        /// Bytes in the buffer.
        len: usize,
    },
    /// A mesh file that could not be read or parsed.
    #[error("mesh {path}: {reason}")]
    MeshLoad {
        /// The file.
        path: String,
        /// What went wrong.
        reason: String,
    },
    /// A mesh with no triangles, or an index past its vertices, or a non-finite vertex.
    #[error("mesh {name}: {reason}")]
    InvalidMesh {
        /// The mesh's name.
        name: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A mesh handle from another renderer.
    #[error("mesh handle {index} is unknown (the renderer holds {count} meshes)")]
    UnknownMesh {
        /// The handle's index.
        index: usize,
        /// How many meshes the renderer holds.
        count: usize,
    },
    /// Reading a texture back from the GPU failed.
    #[error("GPU readback failed: {reason}")]
    Readback {
        /// What went wrong.
        reason: String,
    },
    /// JPEG encoding failed.
    #[error("JPEG encoding of a {width}x{height} image failed: {reason}")]
    Encode {
        /// Width, pixels.
        width: u32,
        /// Height, pixels.
        height: u32,
        /// The encoder's message.
        reason: String,
    },
    /// The decoder thread could not be started.
    #[error("could not start the decoder thread {name}: {reason}")]
    Thread {
        /// The thread's name.
        name: String,
        /// The OS error.
        reason: String,
    },
}
