//! Pixels of a rendered image that show a colour, for the render tests.

#![allow(dead_code)] // Each test file uses what it needs.

use image::RgbaImage;
use nalgebra::{Point2, Vector3};

/// The linear value of an sRGB-encoded channel.
pub fn srgb_to_linear(c: u8) -> f32 {
    let c = f32::from(c) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Whether a pixel shows `color` in some shade. The renderer scales a colour by its shading and
/// encodes it as sRGB, so a pixel of that colour is, linearised, a multiple of it: within 2
/// degrees here (8-bit rounding moves a mid-grey shade by less than 1 degree); too dark a pixel
/// (under 5 % linear) tells nothing.
pub fn shows(pixel: [u8; 4], color: [f32; 4]) -> bool {
    let p = Vector3::new(
        srgb_to_linear(pixel[0]),
        srgb_to_linear(pixel[1]),
        srgb_to_linear(pixel[2]),
    );
    let c = Vector3::new(color[0], color[1], color[2]);
    p.max() > 0.05 && p.angle(&c) < 2.0_f32.to_radians()
}

/// The pixels of one colour: how many, their centroid and bounding box (pixel centres at
/// integers, as the pinhole's).
#[derive(Debug)]
pub struct Blob {
    pub count: usize,
    pub centroid: Point2<f64>,
    pub min: Point2<f64>,
    pub max: Point2<f64>,
}

pub fn blob(image: &RgbaImage, color: [f32; 4]) -> Option<Blob> {
    let (mut count, mut sum) = (0, Vector3::<f64>::zeros());
    let mut min = Point2::new(f64::MAX, f64::MAX);
    let mut max = Point2::new(f64::MIN, f64::MIN);
    for (x, y, px) in image.enumerate_pixels() {
        if shows(px.0, color) {
            let p = Point2::new(f64::from(x), f64::from(y));
            count += 1;
            sum += Vector3::new(p.x, p.y, 0.0);
            min = min.inf(&p);
            max = max.sup(&p);
        }
    }
    (count > 0).then(|| Blob {
        count,
        centroid: Point2::new(sum.x / count as f64, sum.y / count as f64),
        min,
        max,
    })
}
