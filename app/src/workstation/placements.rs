//! Where a one-arm task's gripper events take the objects, read from the task: each close at a
//! detected frame picks that frame's object, and the next open lets it go into the box (an open
//! at a typed frame: the box the robot knows) or onto the top of what stands at a detected
//! frame's object by then. Grab-and-place is one placement into the box; stack
//! (`assets/tasks/stack.toml`) is A onto B, then C onto A, since A stands on B when C is let go
//! "at b".

use embody_lbd::{FrameSource, GripAction, Task};

/// Where a placed object goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Destination {
    /// Into the box.
    Box,
    /// Onto the object of this frame (an index into the task's frames).
    OnObject(usize),
}

/// One object the task moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Placement {
    /// The frame whose object is picked (an index into the task's frames).
    pub object: usize,
    /// The frame of the open that lets it go.
    pub released_at: usize,
    /// Where it ends.
    pub destination: Destination,
}

/// The task's placements in order. A close at a frame that is no object, or an open with nothing
/// held, moves nothing: the gripper rule still plays it, there is just nothing to judge.
pub fn placements(task: &Task) -> Vec<Placement> {
    let frames = task.frames();
    // Per frame, the object standing highest on the pile founded on its object.
    let mut top: Vec<usize> = (0..frames.len()).collect();
    let mut held = None;
    let mut placements = Vec::new();
    for event in &task.arm().events {
        let Some(frame) = task.frame_index(&event.at) else {
            continue;
        };
        match event.grip {
            GripAction::Close => {
                held = (frames[frame].source == FrameSource::Detected).then_some(frame);
            }
            GripAction::Open => {
                let Some(object) = held.take() else {
                    continue;
                };
                let destination = match frames[frame].source {
                    FrameSource::Detected => {
                        let under = top[frame];
                        // Every pile whose top was `under` now has `object` on top.
                        for t in top.iter_mut().filter(|t| **t == under) {
                            *t = object;
                        }
                        Destination::OnObject(under)
                    }
                    FrameSource::Typed | FrameSource::Column => Destination::Box,
                };
                placements.push(Placement {
                    object,
                    released_at: frame,
                    destination,
                });
            }
        }
    }
    placements
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn grab_and_place_puts_the_object_in_the_box_and_stack_piles_c_on_a_on_b() {
        let one = placements(&Task::grab_and_place());
        assert_eq!(
            one,
            [Placement {
                object: 0,
                released_at: 1,
                destination: Destination::Box
            }]
        );
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/tasks/stack.toml");
        let stack = placements(&Task::read(&path).unwrap());
        // Frames a, b, c: A onto B, then C, let go "at b", onto A.
        assert_eq!(
            stack,
            [
                Placement {
                    object: 0,
                    released_at: 1,
                    destination: Destination::OnObject(1)
                },
                Placement {
                    object: 2,
                    released_at: 1,
                    destination: Destination::OnObject(0)
                },
            ]
        );
    }
}
