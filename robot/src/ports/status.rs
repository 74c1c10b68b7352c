//! The health of the connection to a robot: whether it is up and how fast its messages come.

use std::time::{Duration, Instant};

use parking_lot::Mutex;

/// Whether the robot is reachable and its state current.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Connection {
    /// Not connected yet.
    Connecting,
    /// Connected, and the robot's state is current.
    Connected,
    /// Connected, but the newest joint state is this old: the robot (or its node) is silent.
    Stale {
        /// Age of the newest joint state, seconds.
        age_secs: f64,
    },
    /// Lost or never reached; it keeps retrying.
    Down {
        /// Why, for the user.
        reason: String,
    },
}

/// How often one kind of message arrives.
#[derive(Clone, Debug, PartialEq)]
pub struct MessageRate {
    /// The topic or stream (`/robot/joint_states`, `state`).
    pub name: String,
    /// Messages per second over the last second or so.
    pub per_sec: f64,
}

/// A connection's health, for a status bar.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkStatus {
    /// Which robot: `sim` or the master's URI.
    pub endpoint: String,
    /// Up or not.
    pub connection: Connection,
    /// The incoming message rates.
    pub rates: Vec<MessageRate>,
}

/// A robot that reports its connection's health.
pub trait StatusSource: Send + Sync {
    /// The health now.
    fn link_status(&self) -> LinkStatus;
}

/// Counts events and gives their rate over the last completed window (about a second).
#[derive(Debug)]
pub struct RateMeter {
    window: Mutex<Window>,
}

#[derive(Debug)]
struct Window {
    start: Instant,
    count: u32,
    per_sec: f64,
}

/// How long one window counts.
const WINDOW: Duration = Duration::from_secs(1);

impl RateMeter {
    /// A meter that has counted nothing.
    pub fn new() -> Self {
        Self {
            window: Mutex::new(Window {
                start: Instant::now(),
                count: 0,
                per_sec: 0.0,
            }),
        }
    }

    /// Counts one event now.
    pub fn tick(&self) {
        let mut window = self.window.lock();
        window.roll(Instant::now());
        window.count += 1;
    }

    /// Events per second over the last completed window; 0 when nothing came for a window.
    pub fn per_sec(&self) -> f64 {
        let mut window = self.window.lock();
        window.roll(Instant::now());
        window.per_sec
    }
}

impl Default for RateMeter {
    fn default() -> Self {
        Self::new()
    }
}

impl Window {
    fn roll(&mut self, now: Instant) {
        let elapsed = now.duration_since(self.start);
        if elapsed < WINDOW {
            return;
        }
        // A window with no events after it (the source went silent) reads as 0.
        self.per_sec = if elapsed < WINDOW * 2 {
            f64::from(self.count) / elapsed.as_secs_f64()
        } else {
            0.0
        };
        self.start = now;
        self.count = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rate_of_a_window_and_silence() {
        let meter = RateMeter::new();
        let start = Instant::now();
        let mut window = meter.window.lock();
        window.start = start;
        window.count = 50;
        window.roll(start + Duration::from_millis(1000));
        assert!((window.per_sec - 50.0).abs() < 1e-9);
        window.roll(start + Duration::from_millis(3500));
        assert_eq!(window.per_sec, 0.0, "nothing in the last window");
    }
}
