//! Fixed-rate loops that slow down when an iteration overruns, instead of bunching the next ones
//! to catch up: a late reproduction step delays the rest of the reproduction, it never skips.

use std::time::{Duration, Instant};

/// Paces a loop at one iteration per `period`.
#[derive(Debug)]
pub struct Pacer {
    period: Duration,
    next: Instant,
}

impl Pacer {
    /// A pacer whose first [`Self::wait`] returns at once.
    pub fn new(period: Duration) -> Self {
        Self {
            period,
            next: Instant::now(),
        }
    }

    /// Sleeps until the next iteration is due. After an overrun the schedule restarts from now.
    pub fn wait(&mut self) {
        let now = Instant::now();
        if self.next > now {
            std::thread::sleep(self.next - now);
        }
        self.next = self.next.max(now) + self.period;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_overrun_delays_instead_of_bunching() {
        let period = Duration::from_millis(20);
        let mut pacer = Pacer::new(period);
        pacer.wait();
        std::thread::sleep(Duration::from_millis(70)); // three periods late
        pacer.wait(); // returns at once: it is overdue
        let start = Instant::now();
        pacer.wait();
        // A full period follows the overrun, not an immediate catch-up iteration.
        assert!(
            start.elapsed() >= period - Duration::from_millis(1),
            "{:?}",
            start.elapsed()
        );
    }
}
