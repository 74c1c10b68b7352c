//! Where a task's gripper events take the objects, read from the task: each close at a detected
//! frame picks that frame's object, and the next open lets it go into the box (an open at a
//! typed frame: the box the robot knows), onto the top of what stands at a detected frame's
//! object by then, or into the other hand (an open at a typed frame where another arm closes: a
//! handover point). Grab-and-place is one placement into the box; stack
//! (`assets/tasks/stack.toml`) is A onto B, then C onto A, since A stands on B when C is let go
//! "at b"; handover (`assets/tasks/handover.toml`) is the object from the right hand into the
//! left at `p_h`, then into the box.

use super::Task;
use super::spec::{FrameSource, GripAction};

/// Where a placed object goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Destination {
    /// Into the box.
    Box,
    /// Onto the object of this frame (an index into the task's frames).
    OnObject(usize),
    /// Into the hand of this arm (an index into the task's arms), which closes on it at the
    /// frame it is let go at.
    Hand(usize),
}

/// One object the task moves, from one hand to where it is let go.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Placement {
    /// The arm that lets it go (an index into the task's arms).
    pub arm: usize,
    /// The frame whose object is moved (an index into the task's frames).
    pub object: usize,
    /// The frame of the open that lets it go.
    pub released_at: usize,
    /// Where it goes.
    pub destination: Destination,
}

/// The task's placements: each arm's in its order, a handover before the receiving arm's next.
/// A close at a frame that is no object, or an open with nothing held, moves nothing: the
/// gripper rule still plays it, there is just nothing to judge.
pub fn placements(task: &Task) -> Vec<Placement> {
    let frames = task.frames().len();
    let arms = task.arms();
    let mut play = Play {
        task,
        top: (0..frames).collect(),
        handed: vec![None; frames],
        held: vec![None; arms.len()],
        placements: Vec::new(),
    };
    let mut next = vec![0; arms.len()];
    // Arm after arm, each as far as it can go: a hand that takes an object over waits until the
    // other has let it go.
    loop {
        let mut progressed = false;
        for (a, arm) in arms.iter().enumerate() {
            while let Some(event) = arm.events.get(next[a]) {
                let frame = task.frame_index(&event.at);
                if frame.is_some_and(|frame| !play.event(a, event.grip, frame)) {
                    break;
                }
                next[a] += 1;
                progressed = true;
            }
        }
        if !progressed {
            return play.placements;
        }
    }
}

/// Where the task's objects are as its events are played.
struct Play<'a> {
    task: &'a Task,
    /// Per frame, the object standing highest on the pile founded on its object.
    top: Vec<usize>,
    /// Per frame, the object let go there into another hand and not yet taken.
    handed: Vec<Option<usize>>,
    /// Per arm, the object it holds.
    held: Vec<Option<usize>>,
    placements: Vec<Placement>,
}

impl Play<'_> {
    /// Plays arm `arm`'s `grip` at `frame`; `false` when it must wait: a hand that takes an
    /// object over before the other has let it go.
    fn event(&mut self, arm: usize, grip: GripAction, frame: usize) -> bool {
        let detected = self.task.frames()[frame].source == FrameSource::Detected;
        match grip {
            GripAction::Close if detected => self.held[arm] = Some(frame),
            GripAction::Close if other_arm(self.task, arm, GripAction::Open, frame).is_some() => {
                let Some(object) = self.handed[frame].take() else {
                    return false;
                };
                self.held[arm] = Some(object);
            }
            GripAction::Close => self.held[arm] = None,
            GripAction::Open => {
                if let Some(object) = self.held[arm].take() {
                    let destination = self.destination(arm, object, frame);
                    self.placements.push(Placement {
                        arm,
                        object,
                        released_at: frame,
                        destination,
                    });
                }
            }
        }
        true
    }

    /// Where `object`, let go by arm `arm` at `frame`, goes; updates the piles and the
    /// handed-over objects.
    fn destination(&mut self, arm: usize, object: usize, frame: usize) -> Destination {
        if self.task.frames()[frame].source == FrameSource::Detected {
            let under = self.top[frame];
            // Every pile whose top was `under` now has `object` on top.
            for t in self.top.iter_mut().filter(|t| **t == under) {
                *t = object;
            }
            return Destination::OnObject(under);
        }
        match other_arm(self.task, arm, GripAction::Close, frame) {
            Some(b) => {
                self.handed[frame] = Some(object);
                Destination::Hand(b)
            }
            None => Destination::Box,
        }
    }
}

/// An arm other than `arm` that does `grip` at `frame`, a frame that is no object: the other
/// side of a handover there.
fn other_arm(task: &Task, arm: usize, grip: GripAction, frame: usize) -> Option<usize> {
    if task.frames()[frame].source == FrameSource::Detected {
        return None;
    }
    task.arms().iter().enumerate().position(|(b, other)| {
        b != arm
            && other
                .events
                .iter()
                .any(|e| e.grip == grip && task.frame_index(&e.at) == Some(frame))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn asset(name: &str) -> Task {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../assets/tasks")
            .join(name);
        Task::read(&path).unwrap()
    }

    #[test]
    fn grab_and_place_puts_the_object_in_the_box_and_stack_piles_c_on_a_on_b() {
        let one = placements(&Task::grab_and_place());
        assert_eq!(
            one,
            [Placement {
                arm: 0,
                object: 0,
                released_at: 1,
                destination: Destination::Box
            }]
        );
        // Frames a, b, c: A onto B, then C, let go "at b", onto A.
        assert_eq!(
            placements(&asset("stack.toml")),
            [
                Placement {
                    arm: 0,
                    object: 0,
                    released_at: 1,
                    destination: Destination::OnObject(1)
                },
                Placement {
                    arm: 0,
                    object: 2,
                    released_at: 1,
                    destination: Destination::OnObject(0)
                },
            ]
        );
    }

    #[test]
    fn the_handover_passes_the_object_to_the_left_hand_which_puts_it_in_the_box() {
        // Frames p_o, p_h, p_f; arms right, left.
        assert_eq!(
            placements(&asset("handover.toml")),
            [
                Placement {
                    arm: 0,
                    object: 0,
                    released_at: 1,
                    destination: Destination::Hand(1)
                },
                Placement {
                    arm: 1,
                    object: 0,
                    released_at: 2,
                    destination: Destination::Box
                },
            ]
        );
    }
}
