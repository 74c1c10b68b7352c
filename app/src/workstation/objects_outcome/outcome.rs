//! The task's outcome and each object's: where it goes, how often it was grasped and let go,
//! whether it was dropped, knocked or slipped, and whether it ended where it goes.

/// What the task's outcome was told from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Evidence {
    /// The simulator's objects: where the object is, whether a gripper holds it.
    Scene,
    /// The gripper's state (Baxter's `EndEffectorState.gripping`) and where the hand was when
    /// it let go: all a robot without a scene tells.
    Gripper,
}

/// What happened to the task.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TaskOutcome {
    /// Every object the task moves was held at some point: the simulator had it in the hand, or
    /// the gripper reported gripping.
    pub grasped: bool,
    /// Every object the task moves ended where it goes: the simulator's object lies in the box
    /// or on the object it goes onto, or the gripper let go of what it gripped with the hand
    /// over each release's spot.
    pub placed: bool,
    /// Times a gripper took hold of an object watched (the task's objects).
    pub grasps: usize,
    /// Times it let go of one.
    pub releases: usize,
    /// After being let go an object came to rest on the table or the floor (the scene), or it
    /// was let go of with the hand away from where it goes (the gripper).
    pub dropped: bool,
    /// An object the task moves was moved before its first grasp: the hand knocked it (the
    /// scene only).
    pub knocked: bool,
    /// Times an object left a gripper that had not opened: it slipped out (the scene only).
    pub slips: usize,
    /// Objects the task moves; told by the grippers, the releases it makes, each hand's apart (a
    /// handover is two).
    pub moved: usize,
    /// Per object of the task's frames, what happened to it (the scene only: empty from the
    /// gripper).
    pub objects: Vec<ObjectOutcome>,
    /// What told it.
    pub evidence: Evidence,
}

/// Where an object the task moves goes, by the scene's names.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Goes {
    /// Into the box.
    InBox,
    /// Onto the object of this name.
    On(String),
}

impl std::fmt::Display for Goes {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::InBox => f.write_str("in the box"),
            Self::On(name) => write!(f, "on `{name}`"),
        }
    }
}

/// What happened to one object of the scene that a task frame stands for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ObjectOutcome {
    /// The scene's name of it.
    pub name: String,
    /// Where the task puts it; `None`: the task does not move it.
    pub goes: Option<Goes>,
    /// Times a gripper took hold of it.
    pub grasps: usize,
    /// Times it was let go of.
    pub releases: usize,
    /// It came to rest on the table or the floor after being let go of.
    pub dropped: bool,
    /// It was moved before its first grasp (more than [`super::KNOCK_M`]).
    pub knocked: bool,
    /// Times it left a gripper that had not opened.
    pub slips: usize,
    /// It ended where it goes (or, one the task does not move, it was never taken).
    pub placed: bool,
}

impl ObjectOutcome {
    fn succeeded(&self) -> bool {
        let takes = usize::from(self.goes.is_some());
        self.placed && self.grasps == takes && self.releases == takes && !self.dropped
    }
}

impl TaskOutcome {
    /// The task succeeded: every object it moves ended where it goes (grab-and-place: the
    /// object in the box; stack: A on B, C on A), each grasped once and released once, none
    /// dropped, and no other object taken.
    pub fn succeeded(&self) -> bool {
        self.moved > 0
            && self.placed
            && self.grasps == self.moved
            && self.releases == self.moved
            && !self.dropped
    }

    /// Why the task failed, for the operator; `None` when it succeeded.
    pub fn failure(&self) -> Option<String> {
        if self.succeeded() {
            return None;
        }
        if self.moved > 1
            && let Some(object) = self.objects.iter().find(|o| !o.succeeded())
        {
            return Some(match &object.goes {
                None => format!("`{}`, which stays, was taken", object.name),
                Some(_) if object.grasps == 0 && object.knocked => {
                    format!("`{}` was knocked away before the grasp", object.name)
                }
                Some(_) if object.grasps == 0 => format!("`{}` was never grasped", object.name),
                Some(_) if object.slips > 0 => {
                    format!("`{}` slipped out of the gripper", object.name)
                }
                Some(_) if object.dropped => format!("`{}` was dropped on the way", object.name),
                Some(goes) if !object.placed => {
                    format!("`{}` did not end {goes}", object.name)
                }
                Some(_) => format!(
                    "`{}` was grasped {} times and released {} times",
                    object.name, object.grasps, object.releases
                ),
            });
        }
        Some(if !self.grasped {
            match self.evidence {
                Evidence::Scene if self.knocked => {
                    "the object was knocked away before the grasp".to_owned()
                }
                Evidence::Scene => "the object was never grasped".to_owned(),
                Evidence::Gripper => {
                    "the gripper never reported gripping: the object was not grasped".to_owned()
                }
            }
        } else if self.slips > 0 {
            "the object slipped out of the gripper".to_owned()
        } else if self.dropped {
            "the object was dropped on the way".to_owned()
        } else if !self.placed {
            match self.evidence {
                Evidence::Scene => "the object did not end in the box".to_owned(),
                Evidence::Gripper => {
                    "the gripper did not let go of the object over the box".to_owned()
                }
            }
        } else {
            format!(
                "the object was grasped {} times and released {} times",
                self.grasps, self.releases
            )
        })
    }
}
