//! Fixed-rate loops that slow down when an iteration overruns, instead of bunching the next ones
//! to catch up: a late reproduction step delays the rest of the reproduction, it never skips.
//! They pace on a session's [`Clock`]: real time, or lockstep with the simulator, where the loop
//! drives time ([`SleeperRole::Drives`]).

use std::time::Duration;

use embody_robot::{Clock, Sleeper, SleeperRole};

/// Paces a loop at one iteration per `period`.
#[derive(Debug)]
pub struct Pacer {
    period_secs: f64,
    next_secs: f64,
    sleeper: Sleeper,
}

impl Pacer {
    /// A pacer on the wall clock whose first [`Self::wait`] returns at once.
    pub fn new(period: Duration) -> Self {
        Self::on_clock(&Clock::real_time(), period)
    }

    /// A pacer on `clock` whose first [`Self::wait`] returns at once.
    pub fn on_clock(clock: &Clock, period: Duration) -> Self {
        Self {
            period_secs: period.as_secs_f64(),
            next_secs: clock.now_secs(),
            sleeper: clock.sleeper(SleeperRole::Drives),
        }
    }

    /// Sleeps until the next iteration is due. After an overrun the schedule restarts from now.
    pub fn wait(&mut self) {
        let now = self.sleeper.clock().now_secs();
        if self.next_secs > now {
            self.sleeper.sleep_until(self.next_secs);
        }
        self.next_secs = self.next_secs.max(now) + self.period_secs;
    }
}
#[cfg(test)]
mod tests {
    use std::time::Instant;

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
