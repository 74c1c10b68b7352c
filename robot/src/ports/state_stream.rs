//! The port that hands over every robot state as it arrives, for a recorder: a demonstration
//! is data, so nothing is skipped in silence. Each receiver has its own bounded queue; a state
//! that finds it full is counted and warned about, never waited for (the robot's 100 Hz does
//! not wait for a slow disk).

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, RecvTimeoutError, SyncSender, TrySendError};
use std::time::Duration;

use parking_lot::Mutex;

use crate::RobotState;
use crate::warn_limit::WarnLimiter;

/// Every robot state, in the order the robot sent them, stamped with the robot's time.
pub trait StateStream: Send + Sync {
    /// Every state from now on, in a queue `capacity` states deep.
    fn stream_states(&self, capacity: usize) -> StateReceiver;
}

/// The receiving end of a [`StateStream`].
#[derive(Debug)]
pub struct StateReceiver {
    receiver: Receiver<RobotState>,
    dropped: Arc<AtomicU64>,
    upstream: Option<(Arc<AtomicU64>, u64)>,
}

impl StateReceiver {
    /// The next state, waiting at most `timeout`.
    pub fn recv_timeout(&self, timeout: Duration) -> Result<RobotState, RecvTimeoutError> {
        self.receiver.recv_timeout(timeout)
    }

    /// The next state if one is waiting.
    pub fn try_recv(&self) -> Option<RobotState> {
        self.receiver.try_recv().ok()
    }

    /// States lost since this receiver was made: its own queue was full, or (over ROS) the
    /// adapter's subscriber queue overflowed.
    pub fn dropped(&self) -> u64 {
        let upstream = self.upstream.as_ref().map_or(0, |(total, at_start)| {
            total.load(Ordering::Relaxed) - at_start
        });
        self.dropped.load(Ordering::Relaxed) + upstream
    }
}

struct Sink {
    sender: SyncSender<RobotState>,
    dropped: Arc<AtomicU64>,
}

/// The sending side an adapter keeps: hands each state to every live receiver.
#[derive(Default)]
pub struct StateFanout {
    sinks: Mutex<Vec<Sink>>,
    /// States the adapter lost before they reached the fan-out (a subscriber queue).
    upstream_dropped: Option<Arc<AtomicU64>>,
    warnings: Mutex<WarnLimiter>,
}

impl std::fmt::Debug for StateFanout {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("StateFanout")
            .field("receivers", &self.sinks.lock().len())
            .finish_non_exhaustive()
    }
}

impl StateFanout {
    /// A fan-out whose receivers also count what the adapter's `upstream_dropped` counts.
    pub fn with_upstream(upstream_dropped: Arc<AtomicU64>) -> Self {
        Self {
            upstream_dropped: Some(upstream_dropped),
            ..Self::default()
        }
    }

    /// A new receiver of every state from now on.
    pub fn receiver(&self, capacity: usize) -> StateReceiver {
        let (sender, receiver) = std::sync::mpsc::sync_channel(capacity.max(1));
        let dropped = Arc::new(AtomicU64::new(0));
        self.sinks.lock().push(Sink {
            sender,
            dropped: Arc::clone(&dropped),
        });
        StateReceiver {
            receiver,
            dropped,
            upstream: self
                .upstream_dropped
                .as_ref()
                .map(|total| (Arc::clone(total), total.load(Ordering::Relaxed))),
        }
    }

    /// Hands `state` to every receiver; forgets receivers that are gone.
    pub fn send(&self, state: &RobotState) {
        let mut sinks = self.sinks.lock();
        if sinks.is_empty() {
            return;
        }
        sinks.retain(|sink| match sink.sender.try_send(*state) {
            Ok(()) => true,
            Err(TrySendError::Full(_)) => {
                let total = sink.dropped.fetch_add(1, Ordering::Relaxed) + 1;
                self.warnings.lock().warn("full", || {
                    format!(
                        "a state receiver (the recorder) is behind: its queue is full, \
                         {total} robot states dropped so far"
                    )
                });
                true
            }
            Err(TrySendError::Disconnected(_)) => false,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Baxter;

    #[test]
    fn every_state_reaches_each_receiver_and_overflow_is_counted() {
        let state = RobotState::at_rest(&Baxter::embedded().unwrap(), 0.0);
        let upstream = Arc::new(AtomicU64::new(5));
        let fanout = StateFanout::with_upstream(Arc::clone(&upstream));
        let big = fanout.receiver(10);
        let small = fanout.receiver(2);
        for _ in 0..4 {
            fanout.send(&state);
        }
        upstream.fetch_add(3, Ordering::Relaxed);
        let got = std::iter::from_fn(|| big.recv_timeout(Duration::ZERO).ok()).count();
        assert_eq!((got, big.dropped()), (4, 3));
        assert_eq!(small.dropped(), 2 + 3);
        drop(small);
        fanout.send(&state);
        assert_eq!(
            fanout.sinks.lock().len(),
            1,
            "a dropped receiver is forgotten"
        );
    }
}
