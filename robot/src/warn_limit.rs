//! Warnings rate-limited per cause: the first at once, then one every
//! [`WARN_INTERVAL`] with how many were held back, so a fault that repeats at 100 Hz reads as
//! a few lines rather than a flood; at a loop's end, what is still held back is summed up.

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

/// The shortest time between two warnings of one cause.
pub const WARN_INTERVAL: Duration = Duration::from_secs(5);

/// Rate limits per cause (any key: a field name, a topic, the message itself).
#[derive(Clone, Debug, Default)]
pub struct WarnLimiter {
    /// Sorted, so that a summary lists its causes in one order.
    causes: BTreeMap<String, Cause>,
}

#[derive(Clone, Debug)]
struct Cause {
    warned_at: Instant,
    held_back: u64,
}

impl WarnLimiter {
    /// One more occurrence of `cause` at `now`: `Some(n)` when it should be logged now, `n`
    /// being how many occurrences were held back since the last line; `None` to hold it back.
    pub fn occurred(&mut self, cause: &str, now: Instant) -> Option<u64> {
        match self.causes.get_mut(cause) {
            None => {
                self.causes.insert(
                    cause.to_owned(),
                    Cause {
                        warned_at: now,
                        held_back: 0,
                    },
                );
                Some(0)
            }
            Some(c) if now.duration_since(c.warned_at) >= WARN_INTERVAL => {
                let held_back = c.held_back;
                c.warned_at = now;
                c.held_back = 0;
                Some(held_back)
            }
            Some(c) => {
                c.held_back += 1;
                None
            }
        }
    }

    /// Logs `message` as a warning under `cause`, rate-limited.
    pub fn warn(&mut self, cause: &str, message: impl FnOnce() -> String) {
        if let Some(held_back) = self.occurred(cause, Instant::now()) {
            if held_back == 0 {
                tracing::warn!("{}", message());
            } else {
                tracing::warn!(
                    "{} ({held_back} more like it since the last warning)",
                    message()
                );
            }
        }
    }

    /// Logs `message` as a warning, rate-limited, with the message as its own cause (for a
    /// message that carries its cause's numbers, e.g. a link error).
    pub fn warn_message(&mut self, message: String) {
        let cause = message.clone();
        self.warn(&cause, || message);
    }

    /// Logs, under `context`, each cause with occurrences held back since its last line, and
    /// how many: a loop's end, so no repeat goes unsaid.
    pub fn summarize(&self, context: &str) {
        for (cause, c) in self.causes.iter().filter(|(_, c)| c.held_back > 0) {
            tracing::warn!("{context}: {cause} ({} more times)", c.held_back);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_then_one_per_interval_with_the_count_per_cause() {
        let mut limiter = WarnLimiter::default();
        let t0 = Instant::now();
        assert_eq!(limiter.occurred("a", t0), Some(0));
        assert_eq!(limiter.occurred("b", t0), Some(0), "causes are apart");
        for i in 1..=71 {
            assert_eq!(
                limiter.occurred("a", t0 + Duration::from_millis(i * 10)),
                None
            );
        }
        assert_eq!(limiter.occurred("a", t0 + WARN_INTERVAL), Some(71));
        assert_eq!(limiter.occurred("a", t0 + WARN_INTERVAL), None);
    }
}
