//! Where a task's frames are for a recording or a reproduction: given by the operator, or found
//! by the robot. Which given position is which frame is lbd's ([`Task::frame_positions`]); what
//! the robot finds is the session's.

use embody_lbd::{FrameError, FrameSource, GivenFrames, Task};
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
    let given = GivenFrames {
        named: given,
        object,
        goal,
    };
    let mut detections: Option<Vec<Point3<f64>>> = None;
    let mut next_detection = 0;
    let positions = task.frame_positions(&given, |frame| {
        Ok::<_, SessionError>(match frame.source {
            FrameSource::Detected => {
                if detections.is_none() {
                    detections = Some(detected_objects(ctx)?);
                }
                let found = detections
                    .as_ref()
                    .and_then(|d| d.get(next_detection))
                    .copied();
                next_detection += 1;
                found
            }
            FrameSource::Typed => known_box(ctx),
            FrameSource::Column => None,
        })
    })?;
    Ok(task
        .frames()
        .iter()
        .zip(positions)
        .map(|(frame, position_in_base)| RecordedFrame {
            name: frame.name.clone(),
            position_in_base,
        })
        .collect())
}

impl From<FrameError> for SessionError {
    fn from(e: FrameError) -> Self {
        Self::Request(e.to_string())
    }
}
