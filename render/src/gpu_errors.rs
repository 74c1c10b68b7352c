//! GPU validation errors, logged once each: a broken draw repeats every frame, and the log
//! must not drown in it.

use std::collections::HashMap;
use std::sync::Arc;

use parking_lot::Mutex;

/// At most this many distinct messages are remembered; past it every error is logged.
const MAX_DISTINCT: usize = 64;

/// Counts and logs a device's uncaptured errors.
#[derive(Default)]
pub struct GpuErrorTracker {
    seen: Mutex<HashMap<String, u64>>,
}

impl GpuErrorTracker {
    /// Installs a tracker as `device`'s uncaptured-error handler (instead of wgpu's, which
    /// panics) and returns it.
    pub fn install(device: &wgpu::Device) -> Arc<Self> {
        let tracker = Arc::new(Self::default());
        let handler = Arc::clone(&tracker);
        device.on_uncaptured_error(Arc::new(move |error: wgpu::Error| {
            handler.report(&error.to_string());
        }));
        tracker
    }

    /// Logs `message` the first time it is seen, and counts every time.
    pub fn report(&self, message: &str) {
        let mut seen = self.seen.lock();
        let full = seen.len() >= MAX_DISTINCT;
        match seen.get_mut(message) {
            Some(count) => *count += 1,
            None if full => tracing::error!(message, "GPU error"),
            None => {
                tracing::error!(
                    message,
                    "GPU error (further repeats are counted, not logged)"
                );
                seen.insert(message.to_owned(), 1);
            }
        }
    }

    /// How many times each distinct message came, sorted by message.
    pub fn counts(&self) -> Vec<(String, u64)> {
        let mut counts: Vec<_> = self
            .seen
            .lock()
            .iter()
            .map(|(m, c)| (m.clone(), *c))
            .collect();
        counts.sort();
        counts
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn repeats_are_counted_once() {
        let tracker = GpuErrorTracker::default();
        for _ in 0..5 {
            tracker.report("bad bind group");
        }
        tracker.report("bad pipeline");
        assert_eq!(
            tracker.counts(),
            [
                ("bad bind group".to_owned(), 5),
                ("bad pipeline".to_owned(), 1)
            ]
        );
    }
}
