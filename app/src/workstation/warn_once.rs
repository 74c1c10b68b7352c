//! Warnings from a loop, once per cause: the first is logged, the rest counted and summed up.

use std::collections::BTreeMap;

/// Counts repeats of each cause.
#[derive(Debug, Default)]
pub(super) struct WarnOnce {
    seen: BTreeMap<String, u64>,
}

impl WarnOnce {
    /// Logs `cause` the first time; afterwards only counts it.
    pub(super) fn warn(&mut self, cause: String) {
        let count = self.seen.entry(cause.clone()).or_insert(0);
        *count += 1;
        if *count == 1 {
            tracing::warn!("{cause}");
        }
    }

    /// Logs how often each cause repeated.
    pub(super) fn summarize(&self, context: &str) {
        for (cause, count) in self.seen.iter().filter(|(_, n)| **n > 1) {
            tracing::warn!("{context}: {cause} ({count} times)");
        }
    }
}
