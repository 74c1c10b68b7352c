//! Where a task's frames are for a recording: given by the operator, or found by the robot.

use embody_lbd::{FrameSource, Task};
use embody_robot::RecordedFrame;
use nalgebra::Point3;

use super::SessionError;
use super::context::{Ctx, detected_objects, known_box};

/// Each of `task`'s frames with its position: the one `given` by its name, else `object` for
/// `p_o` and `goal` for `p_f` (the grab-and-place fields of a request), else by its source: a
/// detected frame takes the robot's next detection (in the detector's order), a typed one the
/// box the robot knows (the simulator's); a column frame must be given.
pub(super) fn resolve(
    ctx: &Ctx,
    task: &Task,
    given: &[(String, Point3<f64>)],
    object: Option<Point3<f64>>,
    goal: Option<Point3<f64>>,
) -> Result<Vec<RecordedFrame>, SessionError> {
    if let Some((unknown, _)) = given.iter().find(|(n, _)| task.frame_index(n).is_none()) {
        return Err(SessionError::Request(format!(
            "the task `{}` has no frame `{unknown}`",
            task.name()
        )));
    }
    let mut detections: Option<Vec<Point3<f64>>> = None;
    let mut next_detection = 0;
    let mut frames = Vec::with_capacity(task.frames().len());
    for frame in task.frames() {
        let name = frame.name.as_str();
        let alias = match name {
            "p_o" => object,
            "p_f" => goal,
            _ => None,
        };
        let named = given.iter().rev().find(|(n, _)| n == name).map(|(_, p)| *p);
        let position = match (named.or(alias), frame.source) {
            (Some(p), _) => p,
            (None, FrameSource::Detected) => {
                if detections.is_none() {
                    detections = Some(detected_objects(ctx)?);
                }
                let found = detections
                    .as_ref()
                    .and_then(|d| d.get(next_detection))
                    .copied();
                next_detection += 1;
                found.ok_or_else(|| {
                    SessionError::Request(format!(
                        "no object detected for the frame `{name}`: give its position{}",
                        flag(name)
                    ))
                })?
            }
            (None, FrameSource::Typed) => known_box(ctx).ok_or_else(|| {
                SessionError::Request(format!(
                    "the robot does not know where `{name}` is: give its position{}",
                    flag(name)
                ))
            })?,
            (None, FrameSource::Column) => {
                return Err(SessionError::Request(format!(
                    "the frame `{name}` comes from the files only: give its position{}",
                    flag(name)
                )));
            }
        };
        frames.push(RecordedFrame {
            name: name.to_owned(),
            position_in_base: position,
        });
    }
    Ok(frames)
}

/// How the command line gives a frame's position.
fn flag(name: &str) -> String {
    match name {
        "p_o" => " (--p-o)".to_owned(),
        "p_f" => " (--p-f)".to_owned(),
        _ => format!(" (--frame {name}=X,Y,Z)"),
    }
}
