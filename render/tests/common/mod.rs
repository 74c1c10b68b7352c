//! Shared by the render tests: [`embody_render::testing`] with this crate's snapshot folder, and
//! image measurements.

#![allow(dead_code)] // Each test binary uses its own part of this module.

use std::path::PathBuf;

use image::RgbaImage;

pub use embody_render::testing::{Tolerance, device};

/// Compares with `render/tests/snapshots/{name}.png` (see [`embody_render::testing::assert_snapshot`]).
pub fn assert_snapshot(name: &str, image: &RgbaImage, tolerance: Tolerance) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots");
    embody_render::testing::assert_snapshot(&dir, name, image, tolerance);
}

/// sRGB byte to linear light.
pub fn srgb_to_linear(value: u8) -> f32 {
    let c = f32::from(value) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Where a profile crosses `level`, sub-pixel, in edge coordinates (pixel `i` spans `[i, i+1]`).
pub fn crossings(profile: &[f32], level: f32) -> Vec<f32> {
    profile
        .windows(2)
        .enumerate()
        .filter(|(_, w)| (w[0] - level) * (w[1] - level) < 0.0)
        .map(|(i, w)| i as f32 + 0.5 + (level - w[0]) / (w[1] - w[0]))
        .collect()
}
