//! The headset's preview on a thread of its own (`embody-headset-preview`): drawing it over a
//! camera frame takes a render and a read-back, which must not hold up the headset bridge's
//! 100 Hz loop (head-up status, haptics, and the frames shown without a preview).

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;
use std::time::Duration;

use embody_render::{CameraIntrinsics, DecodedFrame};
use embody_robot::{ArmPreview, Baxter, RobotState};
use parking_lot::{Condvar, Mutex};

use crate::preview_overlay::PreviewOverlay;

/// A camera frame to draw the previews over.
pub struct PreviewJob {
    /// The decoded frame.
    pub image: DecodedFrame,
    /// Its camera's calibration.
    pub intrinsics: CameraIntrinsics,
    /// Its camera's frame, which says where it sits on the robot.
    pub frame_id: String,
    /// The robot when it was taken.
    pub state: RobotState,
    /// Each arm's preview (left, right).
    pub previews: [Option<ArmPreview>; 2],
}

/// A frame with its previews drawn, or why they could not be.
pub type Drawn = Result<(DecodedFrame, CameraIntrinsics), String>;

#[derive(Default)]
struct Slots {
    stop: AtomicBool,
    job: Mutex<Option<PreviewJob>>,
    wake: Condvar,
    drawn: Mutex<Option<Drawn>>,
}

/// The thread and its latest-value slots: the newest job replaces one not started.
pub struct HeadsetPreview {
    slots: Arc<Slots>,
    thread: Option<JoinHandle<()>>,
}

impl HeadsetPreview {
    /// Starts the thread on a device of its own; `None` (said once) without a GPU adapter: the
    /// headset then shows the camera alone.
    pub fn start(baxter: &Baxter) -> Option<Self> {
        let made = embody_render::HeadlessGpu::from_env().and_then(|gpu| {
            let (device, queue) = gpu.request_device("headset preview")?;
            Ok(PreviewOverlay::new(device, queue, baxter))
        });
        let mut overlay = made
            .inspect_err(|e| tracing::warn!("no preview in the headset: {e}"))
            .ok()?;
        let slots = Arc::new(Slots::default());
        let thread_slots = Arc::clone(&slots);
        let thread = std::thread::Builder::new()
            .name("embody-headset-preview".to_owned())
            .spawn(move || {
                while let Some(job) = next_job(&thread_slots) {
                    *thread_slots.drawn.lock() = Some(draw(&mut overlay, job));
                }
            })
            .inspect_err(|e| tracing::warn!("no preview in the headset: {e}"))
            .ok()?;
        Some(Self {
            slots,
            thread: Some(thread),
        })
    }

    /// Draws the previews over `job`'s frame, after the one being drawn now.
    pub fn submit(&self, job: PreviewJob) {
        *self.slots.job.lock() = Some(job);
        self.slots.wake.notify_one();
    }

    /// The newest frame drawn since the last call.
    pub fn take_drawn(&self) -> Option<Drawn> {
        self.slots.drawn.lock().take()
    }
}

/// Waits for a job; `None` once stopped.
fn next_job(slots: &Slots) -> Option<PreviewJob> {
    let mut job = slots.job.lock();
    loop {
        if slots.stop.load(Ordering::Acquire) {
            return None;
        }
        if let Some(job) = job.take() {
            return Some(job);
        }
        slots.wake.wait_for(&mut job, Duration::from_millis(100));
    }
}

fn draw(overlay: &mut PreviewOverlay, mut job: PreviewJob) -> Drawn {
    overlay
        .draw(
            &mut job.image.image,
            &job.intrinsics,
            &job.frame_id,
            &job.state,
            &job.previews,
        )
        .map_err(|e| format!("the preview over the camera: {e:#}"))?;
    Ok((job.image, job.intrinsics))
}

impl Drop for HeadsetPreview {
    fn drop(&mut self) {
        self.slots.stop.store(true, Ordering::Release);
        self.slots.wake.notify_one();
        if let Some(thread) = self.thread.take()
            && thread.join().is_err()
        {
            tracing::error!("the headset's preview thread panicked");
        }
    }
}
