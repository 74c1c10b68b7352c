//! The demonstration CSV's columns and values: `time`, the thesis's ten (the right hand, its grip,
//! the task frames), then what else Baxter reports (the left arm, the head, the joints, and each
//! endpoint's orientation in both forms a task reads).

use nalgebra::{UnitQuaternion, Vector3};

use super::config::RecorderConfig;
use crate::{RobotState, Side, gripper_pointing_down};

/// The CSV columns after `time`: the thesis's ten, then what else Baxter reports.
pub(crate) fn csv_header(config: &RecorderConfig) -> String {
    let mut columns = vec!["time".to_owned()];
    for c in ["right_x", "right_y", "right_z", "right_grip"] {
        columns.push(c.to_owned());
    }
    for frame in &config.frames {
        columns.extend(["x", "y", "z"].map(|axis| format!("{}_{axis}", frame.name)));
    }
    for c in ["left_x", "left_y", "left_z", "left_grip", "head_pan"] {
        columns.push(c.to_owned());
    }
    for side in [Side::Right, Side::Left] {
        columns.extend(side.joint_names().iter().map(|n| (*n).to_owned()));
    }
    for side in [Side::Right, Side::Left] {
        let arm = side.name();
        columns.extend(ORIENTATION_SUFFIXES.map(|s| format!("{arm}_{s}")));
    }
    columns.join(",")
}

/// The endpoint orientation's columns after the joints, per arm: the quaternion, then the same
/// rotation as a rotation vector (axis times angle, rad), both in the base frame.
const ORIENTATION_SUFFIXES: [&str; 7] = ["qx", "qy", "qz", "qw", "rx", "ry", "rz"];

/// `rotation` as [`ORIENTATION_SUFFIXES`] has it, on one branch for all rows: the quaternion's
/// sign, and the rotation vector's angle (0 to 2π), that keep it within a half turn of the
/// gripper pointing down. The usual branch (angles up to π) jumps to the opposite vector at
/// pointing down itself; this one is continuous there, so rows interpolate and average soundly.
fn orientation_values(rotation: &UnitQuaternion<f64>) -> [f64; 7] {
    let down = gripper_pointing_down(0.0).into_inner();
    let q = rotation.into_inner();
    let q = if q.dot(&down) < 0.0 { -q } else { q };
    let axis = q.imag();
    let sine = axis.norm();
    let vector = if sine > 0.0 {
        axis * (2.0 * sine.atan2(q.w) / sine)
    } else {
        Vector3::zeros()
    };
    [q.i, q.j, q.k, q.w, vector.x, vector.y, vector.z]
}

/// The gripper as the learning reads it: 0 open, 1 closed (closing or holding something).
fn grip(state: &RobotState, side: Side) -> f64 {
    f64::from(u8::from(state.arm(side).gripper.is_closed()))
}

/// Columns of [`csv_values`] that are open or closed, never interpolated: the right gripper and,
/// after the frames, the left.
pub(super) fn discrete_columns(config: &RecorderConfig) -> [usize; 2] {
    [3, 4 + 3 * config.frames.len() + 3]
}

/// A CSV row's values after `time`.
pub(crate) fn csv_values(state: &RobotState, config: &RecorderConfig) -> Vec<f64> {
    let mut values = Vec::with_capacity(43);
    let right = state.right.endpoint_in_base.translation.vector;
    values.extend([right.x, right.y, right.z, grip(state, Side::Right)]);
    for frame in &config.frames {
        values.extend(frame.position_in_base.coords.iter());
    }
    let left = state.left.endpoint_in_base.translation.vector;
    values.extend([
        left.x,
        left.y,
        left.z,
        grip(state, Side::Left),
        state.head.pan,
    ]);
    values.extend(state.right.joints.to_array());
    values.extend(state.left.joints.to_array());
    for side in [Side::Right, Side::Left] {
        values.extend(orientation_values(
            &state.arm(side).endpoint_in_base.rotation,
        ));
    }
    values
}

pub(crate) fn csv_row(time: f64, values: &[f64]) -> String {
    let mut row = vec![format!("{time}")];
    row.extend(values.iter().map(|v| format!("{v}")));
    row.join(",")
}

#[cfg(test)]
mod tests {
    use nalgebra::Point3;

    use super::super::config::RecordedFrame;
    use super::super::fixtures::states;
    use super::super::handle::Recorder;
    use super::*;
    use crate::Baxter;

    #[test]
    fn orientations_stay_on_one_branch_through_pointing_down() {
        use nalgebra::Vector3;
        let config = RecorderConfig::new(Point3::origin(), Point3::origin());
        let header = csv_header(&config);
        let columns: Vec<&str> = header.split(',').collect();
        assert_eq!(
            columns[columns.len() - 14..columns.len() - 7],
            [
                "right_qx", "right_qy", "right_qz", "right_qw", "right_rx", "right_ry", "right_rz"
            ]
        );
        let baxter = Baxter::embedded().unwrap();
        let state = RobotState::at_rest(&baxter, 0.0);
        assert_eq!(csv_values(&state, &config).len(), columns.len() - 1);
        // Tilted a hundredth of a radian either way about y: the usual rotation vector would be
        // near +π x on one side and -π x on the other.
        let tilted = |a: f64| {
            UnitQuaternion::from_axis_angle(&Vector3::y_axis(), a) * gripper_pointing_down(0.0)
        };
        let (a, b) = (
            orientation_values(&tilted(0.01)),
            orientation_values(&tilted(-0.01)),
        );
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() < 0.04, "{a:?} {b:?}");
        }
        for values in [a, b] {
            let q = nalgebra::Quaternion::new(values[3], values[0], values[1], values[2]);
            let vector = Vector3::new(values[4], values[5], values[6]);
            let from_vector = UnitQuaternion::from_scaled_axis(vector);
            assert!(UnitQuaternion::from_quaternion(q).angle_to(&from_vector) < 1e-12);
        }
    }

    #[test]
    fn a_tasks_frames_are_its_columns() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("stack.mcap");
        let frame = |name: &str, x| RecordedFrame {
            name: name.to_owned(),
            position_in_base: Point3::new(x, 0.0, 0.0),
        };
        let config =
            RecorderConfig::with_frames(vec![frame("a", 1.0), frame("b", 2.0), frame("c", 3.0)]);
        assert_eq!(discrete_columns(&config), [3, 16]);
        let recorder = Recorder::create(&path, config).unwrap();
        for state in states(20) {
            recorder.record(&state).unwrap();
        }
        let csv = std::fs::read_to_string(recorder.finish().unwrap().csv).unwrap();
        let header: Vec<_> = csv.lines().next().unwrap().split(',').collect();
        assert_eq!(
            header[5..18],
            [
                "a_x",
                "a_y",
                "a_z",
                "b_x",
                "b_y",
                "b_z",
                "c_x",
                "c_y",
                "c_z",
                "left_x",
                "left_y",
                "left_z",
                "left_grip"
            ]
        );
        let row: Vec<f64> = csv
            .lines()
            .nth(5)
            .unwrap()
            .split(',')
            .map(|v| v.parse().unwrap())
            .collect();
        assert_eq!(row[5..14], [1.0, 0.0, 0.0, 2.0, 0.0, 0.0, 3.0, 0.0, 0.0]);
    }
}
