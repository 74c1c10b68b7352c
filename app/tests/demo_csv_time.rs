//! A demonstration CSV's time column, checked like every other column: a real recording with a
//! gap (the recorder leaves no rows inside it) reads back, and the same file with a time stamp
//! out of place is refused with `file:line:column`.

#![allow(clippy::unwrap_used, clippy::expect_used)] // Tests: a failed set-up step should fail them.

use embody_lbd::{ReadSettings, read_demonstration};
use embody_robot::{Baxter, Recorder, RecorderConfig, RobotState};
use nalgebra::Point3;

/// Records 2 s of states at 100 Hz with a 0.5 s pause after the first second (the gripper
/// closing halfway); returns the CSV.
fn record_with_a_gap(dir: &std::path::Path) -> std::path::PathBuf {
    let baxter = Baxter::embedded().unwrap();
    let config = RecorderConfig::new(Point3::new(0.7, -0.2, -0.1), Point3::new(0.6, -0.4, -0.15));
    let recorder = Recorder::create(&dir.join("gap.mcap"), config).unwrap();
    let stamps = (0..100)
        .map(|i| 50.0 + f64::from(i) * 0.01)
        .chain((0..100).map(|i| 51.5 + f64::from(i) * 0.01));
    for (i, stamp) in stamps.enumerate() {
        let mut state = RobotState::at_rest(&baxter, stamp);
        state.right.gripper.position = if i < 100 { 100.0 } else { 0.0 };
        recorder.record(&state).unwrap();
    }
    let recording = recorder.finish().unwrap();
    assert_eq!(recording.gaps.len(), 1, "{:?}", recording.gaps);
    recording.csv
}

#[test]
fn a_recording_with_a_gap_reads_back_and_a_stamp_out_of_place_is_named_by_line() {
    let dir = tempfile::tempdir().unwrap();
    let csv = record_with_a_gap(dir.path());
    let demo = read_demonstration(&csv, &ReadSettings::default())
        .unwrap()
        .demonstration;
    let steps: Vec<f64> = demo.time().windows(2).map(|p| p[1] - p[0]).collect();
    let longest = steps.iter().copied().fold(0.0, f64::max);
    assert!(longest > 0.4, "the gap is in the file: {longest} s");

    // The last time stamp 1e300, then one far past any gap: each named by file, line and column.
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let last_line = lines.len();
    for (stamp, says) in [("1e300", "beyond the limit"), ("5000", "apart")] {
        let mut edited = lines.clone();
        let last = edited[last_line - 1];
        let rest = last.split_once(',').unwrap().1;
        let changed = format!("{stamp},{rest}");
        edited[last_line - 1] = &changed;
        let bad = dir.path().join("bad.csv");
        std::fs::write(&bad, edited.join("\n") + "\n").unwrap();
        let error = read_demonstration(&bad, &ReadSettings::default())
            .unwrap_err()
            .to_string();
        let place = format!("{}:{last_line}:1", bad.display());
        assert!(
            error.contains(&place) && error.contains(says),
            "{stamp}: {error}"
        );
    }
}
