//! Latency at every stage of the operator's path, measured where each stage runs: the control
//! thread times the command path (input age, input → IK, IK → wire, command → arm and head),
//! the front ends the camera frames they upload and show. The session keeps the last 10 s of
//! each stage for the figures a front end draws (median, 99th percentile) and hands every
//! sample to the recording in progress.

mod response;

use std::collections::VecDeque;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use embody_robot::{LatencySample, LatencyStage};
use parking_lot::Mutex;

pub(super) use response::ResponseMeter;

/// Seconds of samples the figures are taken over.
const WINDOW: Duration = Duration::from_secs(10);
/// How often the figures are taken again; a status read in between gets the last ones.
const REFRESH: Duration = Duration::from_millis(100);

/// One stage's figures over the last 10 s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StageFigures {
    /// The median, seconds.
    pub median_secs: f64,
    /// The 99th percentile, seconds.
    pub p99_secs: f64,
    /// How many samples they were taken over.
    pub samples: usize,
}

impl StageFigures {
    /// The figures of `secs`; `None` when there are none.
    fn of(mut secs: Vec<f64>) -> Option<Self> {
        if secs.is_empty() {
            return None;
        }
        secs.sort_by(f64::total_cmp);
        let at = |q: f64| secs[((secs.len() as f64 - 1.0) * q).round() as usize];
        Some(Self {
            median_secs: at(0.5),
            p99_secs: at(0.99),
            samples: secs.len(),
        })
    }
}

/// Every stage's figures over the last 10 s, indexed by [`LatencyStage::index`]; `None` for a
/// stage with no sample in that time (no motion yet, no camera, no headset).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LatencyFigures {
    stages: [Option<StageFigures>; LatencyStage::ALL.len()],
}

impl LatencyFigures {
    /// `stage`'s figures, if it had samples.
    pub fn stage(&self, stage: LatencyStage) -> Option<StageFigures> {
        self.stages[stage.index()]
    }
}

/// The samples of the last 10 s and the figures last taken from them.
pub(super) struct LatencyBoard {
    windows: Mutex<Windows>,
}

struct Windows {
    samples: [VecDeque<(Instant, f64)>; LatencyStage::ALL.len()],
    figures: LatencyFigures,
    taken: Option<Instant>,
}

impl Default for LatencyBoard {
    fn default() -> Self {
        Self {
            windows: Mutex::new(Windows {
                samples: std::array::from_fn(|_| VecDeque::new()),
                figures: LatencyFigures::default(),
                taken: None,
            }),
        }
    }
}

impl LatencyBoard {
    /// Adds `sample`, measured now (a non-finite or negative latency is left out).
    pub(super) fn add(&self, sample: LatencySample) {
        if !sample.latency_secs.is_finite() || sample.latency_secs < 0.0 {
            return;
        }
        let now = Instant::now();
        let mut windows = self.windows.lock();
        let window = &mut windows.samples[sample.stage.index()];
        window.push_back((now, sample.latency_secs));
        while window
            .front()
            .is_some_and(|(at, _)| now.duration_since(*at) > WINDOW)
        {
            window.pop_front();
        }
    }

    /// The figures over the last 10 s (taken again at most every 100 ms).
    pub(super) fn figures(&self) -> LatencyFigures {
        let now = Instant::now();
        let mut windows = self.windows.lock();
        if windows
            .taken
            .is_some_and(|taken| now.duration_since(taken) < REFRESH)
        {
            return windows.figures;
        }
        let stages = std::array::from_fn(|i| {
            let recent = windows.samples[i]
                .iter()
                .filter(|(at, _)| now.duration_since(*at) <= WINDOW)
                .map(|(_, secs)| *secs)
                .collect();
            StageFigures::of(recent)
        });
        windows.figures = LatencyFigures { stages };
        windows.taken = Some(now);
        windows.figures
    }
}

/// Seconds since the Unix epoch: what camera frames are stamped with (ROS time).
pub fn unix_now_secs() -> f64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figures_are_the_median_and_99th_percentile_of_each_stage() {
        let board = LatencyBoard::default();
        for ms in 1..=100 {
            board.add(LatencySample {
                stage: LatencyStage::InputAge,
                latency_secs: f64::from(ms) * 1e-3,
            });
        }
        board.add(LatencySample {
            stage: LatencyStage::IkToWire,
            latency_secs: f64::NAN,
        });
        let figures = board.figures();
        let input = figures.stage(LatencyStage::InputAge).unwrap();
        assert_eq!(input.samples, 100);
        assert!((input.median_secs - 0.051).abs() < 1e-9, "{input:?}");
        assert!((input.p99_secs - 0.099).abs() < 1e-9, "{input:?}");
        assert_eq!(figures.stage(LatencyStage::IkToWire), None);
    }
}
