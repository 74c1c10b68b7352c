//! One recording as one episode: the robot's states and the commands sent, sampled on an exact
//! `1/fps` grid from the episode's start; each camera's image the last one recorded at or before
//! each instant. What a frame holds is what was known at its instant, as a policy sees it live.

use std::path::Path;

use super::error::ExportError;
use super::features::{ENDPOINTS, JOINTS, image_key};
use crate::{ARM_DOF, CameraFrame, JointCommand, Replay, RobotCommand, RobotState, Side};

/// How long before the episode's end a camera's last image may come: a second, or five frames
/// at the export's rate where that is longer. A camera whose images end earlier has stopped,
/// and its video would end on a frozen image. (A camera that pauses and goes on is not stopped:
/// its frames hold the last image, as a policy would have seen live; the simulator's cameras,
/// rendered on a loaded CPU, were seen silent for over two seconds.)
fn camera_silence_secs(fps: u32) -> f64 {
    (5.0 / f64::from(fps)).max(1.0)
}

/// Headroom on a measured rate (a camera's frames come with jitter): a 30 fps camera that
/// delivered 29.5 frames a second still gives 30 fps.
const RATE_TOLERANCE: f64 = 0.95;

/// The values of one frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct FrameValues {
    /// Both arms' joints and grippers as measured.
    pub(super) state: [f32; JOINTS],
    /// The joints and grippers as commanded.
    pub(super) action: [f32; JOINTS],
    /// Both endpoints' poses.
    pub(super) endpoints: [f32; ENDPOINTS],
}

/// One camera's part of an episode.
pub(super) struct CameraTrack<'a> {
    /// Its feature key.
    pub(super) key: String,
    /// The recorded frames, with when each was recorded.
    pub(super) frames: &'a [(f64, CameraFrame)],
    /// Per episode frame, the recorded frame it shows (an index into `frames`).
    pub(super) shown: Vec<usize>,
}

/// A recording sampled at the export's rate.
pub(super) struct Episode<'a> {
    /// The frames' values, one per `1/fps`.
    pub(super) frames: Vec<FrameValues>,
    /// The cameras, by feature key.
    pub(super) cameras: Vec<CameraTrack<'a>>,
}

impl<'a> Episode<'a> {
    /// Samples `replay` at `fps`, from the first instant every stream has begun to its last
    /// state; `path` names the recording in errors.
    pub(super) fn sample(replay: &'a Replay, fps: u32, path: &Path) -> Result<Self, ExportError> {
        let unusable = |reason: String| ExportError::Unusable {
            path: path.to_owned(),
            reason,
        };
        let states = replay.states();
        let (first, last) = (states[0].0, states[states.len() - 1].0);
        check_rate("the robot states", states.len(), last - first, fps).map_err(unusable)?;
        let mut start = first;
        for camera in replay.camera_names() {
            let frames = replay.camera_frames(&camera);
            start = start.max(frames[0].0);
        }
        if last <= start {
            return Err(unusable(format!(
                "the cameras' first images come after the last robot state ({last:.3} s)"
            )));
        }
        let count = grid_len(last - start, fps);
        let instants: Vec<f64> = (0..count).map(|k| start + grid_secs(k, fps)).collect();
        let mut cameras = Vec::new();
        for camera in replay.camera_names() {
            let frames = replay.camera_frames(&camera);
            check_camera(&camera, frames, start, last, fps).map_err(unusable)?;
            let shown = instants
                .iter()
                .map(|t| frames.partition_point(|(s, _)| *s <= *t).saturating_sub(1))
                .collect();
            cameras.push(CameraTrack {
                key: image_key(&camera),
                frames,
                shown,
            });
        }
        Ok(Self {
            frames: frame_values(replay, &instants),
            cameras,
        })
    }
}

/// Seconds from an episode's start to its frame `k`: `k / fps`, exactly as `f64` divides.
pub(super) fn grid_secs(k: usize, fps: u32) -> f64 {
    k as f64 / f64::from(fps)
}

/// Frames on the `1/fps` grid within `secs` (both ends included).
fn grid_len(secs: f64, fps: u32) -> usize {
    // A hair of slack: 2.0 s at 30 fps is 60 periods, not 59.999….
    (secs * f64::from(fps) + 1e-6).floor() as usize + 1
}

/// Whether `count` samples over `secs` come often enough for `fps`.
fn check_rate(what: &str, count: usize, secs: f64, fps: u32) -> Result<(), String> {
    let rate = if secs > 0.0 {
        (count - 1) as f64 / secs
    } else {
        0.0
    };
    if rate < f64::from(fps) * RATE_TOLERANCE {
        return Err(format!(
            "{what} come at {rate:.1} per second over {secs:.2} s: too few for {fps} fps"
        ));
    }
    Ok(())
}

/// Whether `camera`'s frames go on to `end` (its last image no more than
/// [`camera_silence_secs`] before it) and come often enough for `fps` over `start..=end`; a
/// pause within is logged.
fn check_camera(
    camera: &str,
    frames: &[(f64, CameraFrame)],
    start: f64,
    end: f64,
    fps: u32,
) -> Result<(), String> {
    let last = frames.last().map_or(start, |(t, _)| *t);
    if end - last > camera_silence_secs(fps) {
        return Err(format!(
            "camera {camera} stops: its last image is at {last:.3} s, and the robot states go \
             on to {end:.3} s"
        ));
    }
    let longest_pause = frames
        .windows(2)
        .map(|w| w[1].0 - w[0].0)
        .fold(0.0, f64::max);
    if longest_pause > camera_silence_secs(fps) {
        tracing::warn!(
            "camera {camera} paused for {longest_pause:.2} s: its frames hold the last image"
        );
    }
    let within: Vec<f64> = frames
        .iter()
        .map(|(t, _)| *t)
        .filter(|t| (start..=end).contains(t))
        .collect();
    let span = within
        .last()
        .zip(within.first())
        .map_or(0.0, |(l, f)| l - f);
    check_rate(
        &format!("camera {camera}'s images"),
        within.len(),
        span,
        fps,
    )
}

/// Each instant's state, command and poses: the last state and command at or before it.
fn frame_values(replay: &Replay, instants: &[f64]) -> Vec<FrameValues> {
    let commands = replay.commands();
    let mut next_command = 0;
    let mut command: Option<RobotCommand> = None;
    // A gripper command lasts until the next one: a frame's action holds the last given.
    let mut gripper_commanded: [Option<f64>; 2] = [None, None];
    instants
        .iter()
        .map(|&t| {
            while next_command < commands.len() && commands[next_command].0 <= t {
                let c = commands[next_command].1;
                for side in Side::BOTH {
                    if let Some(g) = c.arm(side).gripper {
                        gripper_commanded[side as usize] = Some(g.position);
                    }
                }
                command = Some(c);
                next_command += 1;
            }
            let state = replay.state_at(t);
            values(state, command.as_ref(), gripper_commanded)
        })
        .collect()
}

fn values(
    state: &RobotState,
    command: Option<&RobotCommand>,
    gripper_commanded: [Option<f64>; 2],
) -> FrameValues {
    let mut frame = FrameValues {
        state: [0.0; JOINTS],
        action: [0.0; JOINTS],
        endpoints: [0.0; ENDPOINTS],
    };
    for side in Side::BOTH {
        let arm = state.arm(side);
        let offset = side as usize * (ARM_DOF + 1);
        // Holding (or no command yet) commands where the arm is.
        let commanded = match command.map(|c| c.arm(side).joints) {
            Some(JointCommand::Position(joints)) => joints,
            Some(JointCommand::Hold) | None => arm.joints,
        };
        for i in 0..ARM_DOF {
            frame.state[offset + i] = arm.joints.as_vector()[i] as f32;
            frame.action[offset + i] = commanded.as_vector()[i] as f32;
        }
        frame.state[offset + ARM_DOF] = arm.gripper.position as f32;
        frame.action[offset + ARM_DOF] =
            gripper_commanded[side as usize].unwrap_or(arm.gripper.position) as f32;
        let pose = &arm.endpoint_in_base;
        let (p, q) = (pose.translation.vector, pose.rotation.quaternion());
        let pose_values = [p.x, p.y, p.z, q.i, q.j, q.k, q.w];
        for (i, v) in pose_values.into_iter().enumerate() {
            frame.endpoints[side as usize * 7 + i] = v as f32;
        }
    }
    frame
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_counts_both_ends_and_stays_exact() {
        assert_eq!(grid_len(2.0, 30), 61);
        assert_eq!(grid_len(1.999, 30), 60);
        assert_eq!(grid_secs(45, 30), 1.5);
    }

    #[test]
    fn a_rate_below_the_frame_rate_is_refused() {
        assert!(check_rate("states", 101, 1.0, 100).is_ok());
        let error = check_rate("states", 11, 1.0, 30).unwrap_err();
        assert!(error.contains("too few for 30 fps"), "{error}");
    }
}
