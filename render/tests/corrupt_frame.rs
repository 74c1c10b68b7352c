//! A corrupt JPEG between good ones is skipped with a logged error, and the plane keeps showing
//! the last good frame. Its own binary: it installs a global log subscriber to read the log.

// Helpers outside `#[test]` fns unwrap too: in a test, a failed unwrap is a failed test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::sync::Arc;

use embody_render::{
    CameraIntrinsics, CameraPlaneRenderer, CameraPlaneSettings, EncodedFrame, Eye, EyeView, Fov,
    FrameDecoder, FramePayload, OffscreenTarget, encode_jpeg,
};
use image::{Rgba, RgbaImage};
use parking_lot::Mutex;

/// Collects everything logged, from any thread.
#[derive(Clone, Default)]
struct LogBuffer(Arc<Mutex<Vec<u8>>>);

impl std::io::Write for LogBuffer {
    fn write(&mut self, bytes: &[u8]) -> std::io::Result<usize> {
        self.0.lock().extend_from_slice(bytes);
        Ok(bytes.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

fn wait_until(decoder: &FrameDecoder, done: impl Fn(embody_render::DecoderStats) -> bool) {
    let start = std::time::Instant::now();
    while !done(decoder.stats()) {
        assert!(
            start.elapsed().as_secs() < 20,
            "decoder stuck: {:?}",
            decoder.stats()
        );
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
}

#[test]
fn corrupt_jpeg_is_skipped_and_the_last_good_frame_stays() {
    let log = LogBuffer::default();
    let writer = log.clone();
    tracing_subscriber::fmt()
        .with_writer(move || writer.clone())
        .with_ansi(false)
        .init();
    let Some(gpu) = common::device("corrupt_jpeg") else {
        return;
    };
    let (device, queue) = (&gpu.device, &gpu.queue);
    let mut renderer = CameraPlaneRenderer::new(device, OffscreenTarget::COLOR_FORMAT, None);
    let target = OffscreenTarget::new(device, "corrupt jpeg test", 32, 24);
    let cam = CameraIntrinsics::new(40.0, 40.0, 31.5, 19.5, 64, 40).unwrap();
    let view = EyeView {
        eye: Eye::Left,
        fov: Fov::symmetric(1.0, 0.8),
        head_yaw_rad: 0.0,
    };
    let decoder = FrameDecoder::spawn("camera decoder").unwrap();

    let draw_latest = |renderer: &mut CameraPlaneRenderer| {
        if let Some(frame) = decoder.take_latest() {
            renderer.upload(device, queue, Eye::Left, &frame);
        }
        assert!(
            renderer
                .prepare(queue, &view, &cam, &CameraPlaneSettings::default())
                .unwrap()
        );
        target.draw(
            device,
            queue,
            "corrupt jpeg test",
            wgpu::Color::BLACK,
            false,
            |pass| {
                renderer.paint(pass, Eye::Left);
            },
        );
        target.read_rgba(device, queue).unwrap()
    };

    let good = encode_jpeg(&RgbaImage::from_pixel(64, 40, Rgba([200, 40, 40, 255])), 95).unwrap();
    decoder.submit(EncodedFrame {
        stamp_secs: 1.0,
        capture_pan_rad: 0.0,
        payload: FramePayload::Compressed(good.clone()),
    });
    wait_until(&decoder, |s| s.decoded == 1);
    let before = draw_latest(&mut renderer);
    let centre = before.get_pixel(16, 12).0;
    assert!(
        centre[0].abs_diff(200) < 4 && centre[1].abs_diff(40) < 4,
        "good frame shows {centre:?}"
    );

    // A JPEG cut short inside its entropy-coded data, then one with its header overwritten.
    let mut garbled = good.clone();
    for b in garbled.iter_mut().skip(2).take(200) {
        *b = 0x5A;
    }
    for (i, bytes) in [good[..good.len() / 3].to_vec(), garbled]
        .into_iter()
        .enumerate()
    {
        // Counted before submitting: the decoder may finish before we look again.
        let n = decoder.stats().failed + decoder.stats().decoded;
        decoder.submit(EncodedFrame {
            stamp_secs: 2.0 + i as f64,
            capture_pan_rad: 0.0,
            payload: FramePayload::Compressed(bytes),
        });
        wait_until(&decoder, |s| s.failed + s.decoded > n);
    }
    let stats = decoder.stats();
    let after = draw_latest(&mut renderer);
    assert_eq!(
        before, after,
        "the image changed after corrupt frames ({stats:?})"
    );
    assert_eq!(renderer.frame_stamp_secs(Eye::Left), Some(1.0));
    let text = String::from_utf8_lossy(&log.0.lock()).into_owned();
    assert_eq!((stats.decoded, stats.failed), (1, 2), "{stats:?}");
    let logged = text.matches("skipping camera frame").count() as u64;
    assert_eq!(logged, stats.failed, "log: {text}");
    assert!(text.contains("ERROR"), "log: {text}");
}
