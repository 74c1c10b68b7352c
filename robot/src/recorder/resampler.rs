//! The CSV's rows from the robot's stamps: every `1 / rate_hz` from the first stamp, linear
//! between the two states around each row (the grippers, which are open or closed, from the
//! earlier one); a pause longer than the longest gap is a [`Gap`] with no rows inside it.

use super::config::RecorderConfig;
use super::csv_schema::discrete_columns;
use super::recording::Gap;

/// Turns states at the robot's stamps into rows every `period` from the first stamp.
pub(crate) struct Resampler {
    period: f64,
    max_gap: f64,
    /// The previous state: its time from the start and its values.
    previous: Option<(f64, Vec<f64>)>,
    /// The next row's index.
    next_row: u64,
    /// Columns that are open or closed.
    discrete: [usize; 2],
}

impl Resampler {
    /// Rows at `config`'s rate.
    pub(crate) fn new(config: &RecorderConfig) -> Self {
        Self {
            period: 1.0 / config.rate_hz,
            max_gap: config.max_gap.as_secs_f64(),
            previous: None,
            next_row: 0,
            discrete: discrete_columns(config),
        }
    }

    /// The rows (time, values) that fall in `(previous, time]`, and the gap if there was one.
    pub(crate) fn push(
        &mut self,
        time: f64,
        values: Vec<f64>,
    ) -> (Vec<(f64, Vec<f64>)>, Option<Gap>) {
        let mut rows = Vec::new();
        let mut gap = None;
        let row_time = |k: u64| k as f64 * self.period;
        match &self.previous {
            None => {
                rows.push((0.0, values.clone()));
                self.next_row = 1;
            }
            Some((t0, _)) if time <= *t0 => return (rows, None),
            Some((t0, _)) if time - t0 > self.max_gap => {
                gap = Some(Gap {
                    from_secs: *t0,
                    to_secs: time,
                });
                // Rows resume at the first grid time at or after the new state, from it alone.
                let k = (time / self.period - 1e-9).ceil().max(0.0) as u64;
                self.next_row = k.max(self.next_row);
                while row_time(self.next_row) <= time + 1e-9 {
                    rows.push((row_time(self.next_row), values.clone()));
                    self.next_row += 1;
                }
            }
            Some((t0, before)) => {
                while row_time(self.next_row) <= time + 1e-9 {
                    let t = row_time(self.next_row);
                    let f = ((t - t0) / (time - t0)).clamp(0.0, 1.0);
                    let row = before
                        .iter()
                        .zip(&values)
                        .enumerate()
                        .map(|(i, (a, b))| {
                            if self.discrete.contains(&i) {
                                // A row on the new state's stamp (to rounding: a stamp read
                                // back from a ROS time) is that state's.
                                if f >= 1.0 - 1e-9 { *b } else { *a }
                            } else {
                                a + (b - a) * f
                            }
                        })
                        .collect();
                    rows.push((t, row));
                    self.next_row += 1;
                }
            }
        }
        self.previous = Some((time, values));
        (rows, gap)
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Point3;

    use super::super::handle::Recorder;
    use super::*;
    use crate::{Baxter, JointPositions, RobotState, Side};

    #[test]
    fn jittered_stamps_are_resampled_to_the_rate_and_a_pause_is_a_gap() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("jitter.mcap");
        let config = RecorderConfig::new(Point3::origin(), Point3::origin());
        let recorder = Recorder::create(&path, config).unwrap();
        let baxter = Baxter::embedded().unwrap();
        // Stamps 7 and 13 ms apart; s0 moves 1 rad per second; then nothing for 0.3 s.
        let mut stamps: Vec<f64> = (0..40)
            .map(|i| i as f64 * 0.01 + [0.0, 0.003][i % 2])
            .collect();
        stamps.extend((0..20).map(|i| 0.7 + i as f64 * 0.01));
        for &t in &stamps {
            let mut state = RobotState::at_rest(&baxter, 100.0 + t);
            let mut q = Baxter::neutral(Side::Right).to_array();
            q[0] = t;
            state.right.joints = JointPositions::from_array(q);
            recorder.record(&state).unwrap();
        }
        recorder.dropped(3).unwrap();
        let recording = recorder.finish().unwrap();
        assert_eq!(recording.samples, 60);
        assert_eq!(recording.dropped, 3);
        assert!((recording.duration_secs - 0.89).abs() < 1e-9);
        assert!((recording.longest_pause_secs - 0.307).abs() < 1e-9);
        assert_eq!(recording.gaps.len(), 1, "{:?}", recording.gaps);
        let gap = recording.gaps[0];
        assert!((gap.from_secs - 0.393).abs() < 1e-9 && (gap.to_secs - 0.7).abs() < 1e-9);
        let csv = std::fs::read_to_string(&recording.csv).unwrap();
        let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
        let s0 = header.iter().position(|c| *c == "right_s0").unwrap();
        let rows: Vec<Vec<f64>> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        assert_eq!(rows.len(), recording.rows);
        let times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
        assert_eq!(times.len(), 40 + 20, "0.00..0.39, then 0.70..0.89");
        for (row, t) in rows.iter().zip(&times) {
            assert!(
                (t * 100.0 - (t * 100.0).round()).abs() < 1e-6,
                "on the grid: {t}"
            );
            assert!(
                (row[s0] - t).abs() < 1e-9,
                "interpolated at {t}: {}",
                row[s0]
            );
        }
        assert!((times[40] - 0.7).abs() < 1e-9, "rows resume after the gap");
        let bytes = std::fs::read(&path).unwrap();
        let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
        assert_eq!(
            summary.metadata_indexes.len(),
            3,
            "the CSV's settings, the gap and the summary"
        );
    }
}
