//! Decoding camera frames off the render thread, newest frame wins.
//!
//! Two latest-value slots: the receiver overwrites the pending encoded frame, the decoder thread
//! overwrites the decoded one. Neither side ever waits for the other, so a slow decoder costs
//! frames, never render-loop time, and there is never a backlog.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::thread::JoinHandle;

use parking_lot::{Condvar, Mutex};

use crate::{DecodedFrame, EncodedFrame, RenderError};

/// Counts since the decoder started.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DecoderStats {
    /// Frames submitted.
    pub submitted: u64,
    /// Frames replaced by a newer one before they were decoded.
    pub superseded: u64,
    /// Frames decoded and published.
    pub decoded: u64,
    /// Frames that failed to decode (logged, skipped; the last good frame stays).
    pub failed: u64,
}

type Waker = Box<dyn Fn() + Send + Sync>;

struct Shared {
    pending: Mutex<Option<EncodedFrame>>,
    wake: Condvar,
    decoded: Mutex<Option<DecodedFrame>>,
    stop: AtomicBool,
    submitted: AtomicU64,
    superseded: AtomicU64,
    decoded_count: AtomicU64,
    failed: AtomicU64,
    waker: Option<Waker>,
}

/// A cheap handle that hands frames to a [`FrameDecoder`]; give one to the ROS callback.
#[derive(Clone)]
pub struct FrameSender {
    shared: Arc<Shared>,
}

impl FrameSender {
    /// Replaces the frame waiting to be decoded, if any, with `frame`. Never blocks on decoding.
    pub fn submit(&self, frame: EncodedFrame) {
        let replaced = self.shared.pending.lock().replace(frame);
        self.shared.submitted.fetch_add(1, Ordering::Relaxed);
        if replaced.is_some() {
            self.shared.superseded.fetch_add(1, Ordering::Relaxed);
        }
        self.shared.wake.notify_one();
    }
}

/// A named thread that decodes the newest submitted frame; the render loop takes the newest
/// decoded one with [`FrameDecoder::take_latest`]. Stops and joins on drop.
pub struct FrameDecoder {
    sender: FrameSender,
    thread: Option<JoinHandle<()>>,
}

impl FrameDecoder {
    /// Starts the thread, named `name`.
    pub fn spawn(name: &str) -> Result<Self, RenderError> {
        Self::spawn_inner(name, None)
    }

    /// Starts the thread; `waker` runs after each decoded frame (e.g. egui's `request_repaint`).
    pub fn spawn_with_waker(
        name: &str,
        waker: impl Fn() + Send + Sync + 'static,
    ) -> Result<Self, RenderError> {
        Self::spawn_inner(name, Some(Box::new(waker)))
    }

    fn spawn_inner(name: &str, waker: Option<Waker>) -> Result<Self, RenderError> {
        let shared = Arc::new(Shared {
            pending: Mutex::new(None),
            wake: Condvar::new(),
            decoded: Mutex::new(None),
            stop: AtomicBool::new(false),
            submitted: AtomicU64::new(0),
            superseded: AtomicU64::new(0),
            decoded_count: AtomicU64::new(0),
            failed: AtomicU64::new(0),
            waker,
        });
        let thread_shared = Arc::clone(&shared);
        let thread = std::thread::Builder::new()
            .name(name.to_owned())
            .spawn(move || decode_loop(&thread_shared))
            .map_err(|e| RenderError::Thread {
                name: name.to_owned(),
                reason: e.to_string(),
            })?;
        Ok(Self {
            sender: FrameSender { shared },
            thread: Some(thread),
        })
    }

    /// A handle for the thread that receives frames.
    pub fn sender(&self) -> FrameSender {
        self.sender.clone()
    }

    /// Same as [`FrameSender::submit`].
    pub fn submit(&self, frame: EncodedFrame) {
        self.sender.submit(frame);
    }

    /// The newest decoded frame not taken yet, if any.
    pub fn take_latest(&self) -> Option<DecodedFrame> {
        self.sender.shared.decoded.lock().take()
    }

    /// Counts since start.
    pub fn stats(&self) -> DecoderStats {
        let s = &self.sender.shared;
        DecoderStats {
            submitted: s.submitted.load(Ordering::Relaxed),
            superseded: s.superseded.load(Ordering::Relaxed),
            decoded: s.decoded_count.load(Ordering::Relaxed),
            failed: s.failed.load(Ordering::Relaxed),
        }
    }
}

impl Drop for FrameDecoder {
    fn drop(&mut self) {
        let shared = &self.sender.shared;
        shared.stop.store(true, Ordering::Release);
        // Take the lock so the thread is either waiting (and gets the notification) or will see `stop`.
        drop(shared.pending.lock());
        shared.wake.notify_all();
        if let Some(thread) = self.thread.take()
            && thread.join().is_err()
        {
            tracing::error!("camera frame decoder thread panicked");
        }
    }
}

fn decode_loop(shared: &Shared) {
    loop {
        let frame = {
            let mut pending = shared.pending.lock();
            loop {
                if shared.stop.load(Ordering::Acquire) {
                    return;
                }
                if let Some(frame) = pending.take() {
                    break frame;
                }
                shared.wake.wait(&mut pending);
            }
        };
        match frame.decode() {
            Ok(decoded) => {
                *shared.decoded.lock() = Some(decoded);
                if let Some(waker) = &shared.waker {
                    waker();
                }
                // Counted last, so whoever sees the count also sees the frame and the wake.
                shared.decoded_count.fetch_add(1, Ordering::Relaxed);
            }
            Err(error) => {
                // The frame is lost; the plane keeps showing the last good one.
                shared.failed.fetch_add(1, Ordering::Relaxed);
                tracing::error!(%error, "skipping camera frame");
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::FramePayload;

    fn png_frame(stamp_secs: f64, value: u8) -> EncodedFrame {
        let image = image::RgbaImage::from_pixel(4, 2, image::Rgba([value, 0, 0, 255]));
        let mut bytes = Vec::new();
        image
            .write_to(
                &mut std::io::Cursor::new(&mut bytes),
                image::ImageFormat::Png,
            )
            .unwrap();
        EncodedFrame {
            stamp_secs,
            capture_pan_rad: 0.1,
            payload: FramePayload::Compressed(bytes),
        }
    }

    fn wait_for(decoder: &FrameDecoder, done: impl Fn(DecoderStats) -> bool) {
        let start = std::time::Instant::now();
        while !done(decoder.stats()) {
            assert!(
                start.elapsed().as_secs() < 10,
                "decoder stuck: {:?}",
                decoder.stats()
            );
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
    }

    #[test]
    fn newest_frame_wins_and_bad_frames_are_skipped() {
        let wakes = Arc::new(AtomicU64::new(0));
        let counter = Arc::clone(&wakes);
        let decoder = FrameDecoder::spawn_with_waker("test decoder", move || {
            counter.fetch_add(1, Ordering::Relaxed);
        })
        .unwrap();
        decoder.submit(png_frame(1.0, 10));
        wait_for(&decoder, |s| s.decoded == 1);
        let first = decoder.take_latest().unwrap();
        assert_eq!(
            (first.stamp_secs, first.image.get_pixel(0, 0).0[0]),
            (1.0, 10)
        );
        assert!(
            decoder.take_latest().is_none(),
            "a frame is handed out once"
        );

        decoder.submit(EncodedFrame {
            payload: FramePayload::Compressed(vec![1, 2, 3]),
            ..png_frame(2.0, 0)
        });
        wait_for(&decoder, |s| s.failed == 1);
        assert!(decoder.take_latest().is_none());

        let sender = decoder.sender();
        for i in 0..50 {
            sender.submit(png_frame(3.0 + f64::from(i), 20));
        }
        wait_for(&decoder, |s| s.decoded + s.superseded == 51);
        assert_eq!(decoder.take_latest().unwrap().stamp_secs, 52.0);
        // The waker ran once per decoded frame, never for the failed one.
        assert_eq!(wakes.load(Ordering::Relaxed), decoder.stats().decoded);
    }
}
