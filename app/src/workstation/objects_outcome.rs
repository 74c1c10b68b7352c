//! What happened to the task's objects during a reproduction, watched step by step and told at
//! the end: from the simulator's scene where the robot has one, else from the gripper's state.
//! Each object goes where the task's gripper events put it ([`embody_lbd::placements`]).

use embody_lbd::{Destination, FrameSource, Placement, Task};
use embody_robot::{RobotState, SceneObject, SceneState, Side};

use super::support_watch::SupportWatch;
use nalgebra::Point3;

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

/// One watched object: its scene name and where the task puts it.
#[derive(Debug)]
struct Watched {
    name: String,
    goes: Option<Goes>,
    support: SupportWatch,
}

/// Watches the objects of a task's frames in the simulator's scene, once per step.
#[derive(Debug)]
pub(super) struct SceneWatch {
    watched: Vec<Watched>,
}

impl SceneWatch {
    /// Watches the scene's object nearest each of the task's detected frames (at
    /// `frames_in_base`), to end as `placements` say.
    pub(super) fn new(
        scene: &SceneState,
        task: &Task,
        frames_in_base: &[Point3<f64>],
        placements: &[Placement],
    ) -> Self {
        let name_of = |frame: usize| {
            frames_in_base
                .get(frame)
                .and_then(|&p| nearest_object(scene, p))
                .map(|o| o.name.clone())
        };
        let mut watched: Vec<Watched> = Vec::new();
        for (frame, spec) in task.frames().iter().enumerate() {
            if spec.source != FrameSource::Detected {
                continue;
            }
            let Some(name) = name_of(frame) else {
                continue;
            };
            if watched.iter().any(|w| w.name == name) {
                continue;
            }
            // Where its last placement puts it: a handover passes it on.
            let goes = placements
                .iter()
                .rev()
                .find(|p| p.object == frame)
                .and_then(|p| match p.destination {
                    Destination::Box => Some(Goes::InBox),
                    Destination::OnObject(under) => name_of(under).map(Goes::On),
                    Destination::Hand(_) => None,
                });
            watched.push(Watched {
                name,
                goes,
                support: SupportWatch::default(),
            });
        }
        Self { watched }
    }

    /// Takes the scene now, and the robot's state where there is one (it tells slips).
    pub(super) fn observe(&mut self, scene: &SceneState, robot: Option<&RobotState>) {
        for w in &mut self.watched {
            let object = scene.object(&w.name).map(|o| (o.support, o.centre()));
            w.support.observe(object, robot);
        }
    }

    /// The outcome, given the scene at the end.
    pub(super) fn finish(mut self, scene: Option<&SceneState>) -> TaskOutcome {
        if let Some(scene) = scene {
            self.observe(scene, None);
        }
        let objects: Vec<ObjectOutcome> = self
            .watched
            .into_iter()
            .map(|w| {
                let placed = match &w.goes {
                    None => w.support.grasps == 0,
                    Some(Goes::InBox) => scene.is_some_and(|s| s.is_in_container(&w.name)),
                    Some(Goes::On(under)) => scene.is_some_and(|s| s.is_on(&w.name, under)),
                };
                let knocked = w.goes.is_some() && w.support.knocked;
                ObjectOutcome {
                    name: w.name,
                    goes: w.goes,
                    grasps: w.support.grasps,
                    releases: w.support.releases,
                    dropped: w.support.dropped,
                    knocked,
                    slips: w.support.slips,
                    placed,
                }
            })
            .collect();
        let moving = || objects.iter().filter(|o| o.goes.is_some());
        TaskOutcome {
            grasped: moving().all(|o| o.grasps > 0),
            placed: objects.iter().all(|o| o.placed),
            grasps: objects.iter().map(|o| o.grasps).sum(),
            releases: objects.iter().map(|o| o.releases).sum(),
            dropped: objects.iter().any(|o| o.dropped),
            knocked: objects.iter().any(|o| o.knocked),
            slips: objects.iter().map(|o| o.slips).sum(),
            moved: moving().count(),
            objects,
            evidence: Evidence::Scene,
        }
    }
}

/// The scene's object that started nearest `position` (the one a frame stands for).
fn nearest_object(scene: &SceneState, position: Point3<f64>) -> Option<&SceneObject> {
    scene.objects.iter().min_by(|a, b| {
        let d = |o: &SceneObject| (o.centre() - position).norm();
        d(a).total_cmp(&d(b))
    })
}

/// A release counts as over its spot within this horizontal distance of it: half the width of
/// the simulator's box (20 cm).
const RELEASE_RADIUS_M: f64 = 0.1;

/// The task's outcome as an arm's gripper tells it: it gripped something, and let go of it with
/// the hand over each release's spot, in order.
#[derive(Debug)]
pub(super) struct GripperWatch {
    side: Side,
    /// Where each placement is let go of, in order.
    spots: Vec<Point3<f64>>,
    gripping: bool,
    grasps: usize,
    releases: usize,
    /// Per spot: the last release matched to it was over it.
    over: Vec<bool>,
    released_elsewhere: bool,
}

impl GripperWatch {
    /// Watches `side`'s gripper let go at `spots` in order.
    pub(super) fn new(side: Side, spots: Vec<Point3<f64>>) -> Self {
        Self {
            side,
            over: vec![false; spots.len()],
            spots,
            gripping: false,
            grasps: 0,
            releases: 0,
            released_elsewhere: false,
        }
    }

    pub(super) fn observe(&mut self, state: &RobotState) {
        let arm = state.arm(self.side);
        let now = arm.gripper.gripping;
        if now && !self.gripping {
            self.grasps += 1;
        }
        if self.gripping && !now {
            // A release past the last spot is matched to the last spot.
            let i = self.releases.min(self.spots.len().saturating_sub(1));
            self.releases += 1;
            if let Some(spot) = self.spots.get(i) {
                let hand = arm.endpoint_in_base.translation.vector;
                let over_spot = (hand.xy() - spot.coords.xy()).norm() <= RELEASE_RADIUS_M;
                self.over[i] = over_spot;
                self.released_elsewhere |= !over_spot;
            }
        }
        self.gripping = now;
    }

    /// The outcome the grippers of `arms` tell together: each gripped, and let go over each of
    /// its spots. Each hand's releases count on their own, so a handover is two of them.
    pub(super) fn finish(arms: &[Self]) -> TaskOutcome {
        TaskOutcome {
            grasped: arms.iter().all(|a| a.spots.is_empty() || a.grasps > 0),
            placed: arms.iter().any(|a| !a.over.is_empty())
                && arms
                    .iter()
                    .all(|a| a.over.iter().all(|&o| o) && !a.gripping),
            grasps: arms.iter().map(|a| a.grasps).sum(),
            releases: arms.iter().map(|a| a.releases).sum(),
            dropped: arms.iter().any(|a| a.released_elsewhere),
            knocked: false,
            slips: 0,
            moved: arms.iter().map(|a| a.spots.len()).sum(),
            objects: Vec::new(),
            evidence: Evidence::Gripper,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use embody_lbd::placements;
    use embody_robot::{Container, ObjectColor, ObjectSupport, Pose, Table};
    use nalgebra::Vector3;
    use std::path::Path;

    fn cube(name: &str, x: f64, y: f64, z: f64, support: ObjectSupport) -> SceneObject {
        SceneObject {
            name: name.to_owned(),
            size: Vector3::new(0.04, 0.04, 0.05),
            pose_in_base: Pose::translation(x, y, z),
            support,
            color: ObjectColor::Green,
        }
    }

    fn scene(objects: Vec<SceneObject>) -> SceneState {
        SceneState {
            table: Table {
                top_center_in_base: Point3::new(0.75, 0.0, -0.2),
                size: Vector3::new(0.7, 1.4, 0.04),
            },
            container: Container {
                bottom_center_in_base: Point3::new(0.55, 0.4, -0.2),
                outer_size: Vector3::new(0.2, 0.2, 0.1),
                wall_m: 0.01,
            },
            objects,
            floor_z: -0.9,
        }
    }

    /// The outcome of the scenes in turn, watched as `task` with its frames where the first
    /// scene's objects stand.
    fn outcome(task: &Task, scenes: &[SceneState]) -> TaskOutcome {
        let (last, steps) = scenes.split_last().unwrap();
        let frames: Vec<Point3<f64>> = steps[0]
            .objects
            .iter()
            .map(SceneObject::centre)
            .chain([last.container.bottom_center_in_base])
            .collect();
        let mut watch = SceneWatch::new(&steps[0], task, &frames, &placements(task));
        for s in steps {
            watch.observe(s, None);
        }
        watch.finish(Some(last))
    }

    #[test]
    fn a_drop_and_a_second_grasp_are_told_apart_from_a_clean_place() {
        use ObjectSupport::{Container, Falling, Held, Table};
        let held = Held(Side::Right);
        let task = Task::grab_and_place();
        let at = |support| scene(vec![cube("cube", 0.65, -0.15, -0.175, support)]);
        let clean = outcome(&task, &[Table, held, held, Falling, Container].map(at));
        assert!(clean.succeeded(), "{clean:?}");
        // Dropped on the table on the way, picked up again, then put in the box.
        let regrasp = outcome(
            &task,
            &[Table, held, Falling, Table, held, Falling, Container].map(at),
        );
        assert_eq!((regrasp.grasps, regrasp.releases), (2, 2));
        assert!(regrasp.dropped && !regrasp.succeeded());
        // Never grasped.
        let missed = outcome(&task, &[Table, Table].map(at));
        assert!(!missed.grasped && !missed.succeeded());
    }

    #[test]
    fn a_stack_succeeds_only_with_a_on_b_and_c_on_a() {
        use ObjectSupport::{Falling, Held, OnObject, Table};
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/tasks/stack.toml");
        let task = Task::read(&path).unwrap();
        let held = Held(Side::Right);
        let (table_z, b_xy) = (-0.175, (0.56, -0.55));
        let b = || cube("b", b_xy.0, b_xy.1, table_z, Table);
        let a_at = |z, s| cube("a", b_xy.0, b_xy.1, z, s);
        let start = scene(vec![
            cube("a", 0.62, -0.28, table_z, Table),
            b(),
            cube("c", 0.74, -0.24, table_z, Table),
        ]);
        let a_held = scene(vec![
            a_at(0.0, held),
            b(),
            cube("c", 0.74, -0.24, table_z, Table),
        ]);
        let a_on_b = scene(vec![
            a_at(table_z + 0.05, OnObject),
            b(),
            cube("c", 0.74, -0.24, table_z, Table),
        ]);
        let c_held = scene(vec![
            a_at(table_z + 0.05, OnObject),
            b(),
            cube("c", b_xy.0, b_xy.1, 0.1, held),
        ]);
        let c_falls = scene(vec![
            a_at(table_z + 0.05, OnObject),
            b(),
            cube("c", b_xy.0, b_xy.1, 0.0, Falling),
        ]);
        let stacked = scene(vec![
            a_at(table_z + 0.05, OnObject),
            b(),
            cube("c", b_xy.0, b_xy.1, table_z + 0.1, OnObject),
        ]);
        let done = outcome(
            &task,
            &[
                start.clone(),
                a_held.clone(),
                a_on_b.clone(),
                c_held,
                c_falls,
                stacked,
            ],
        );
        assert!(done.succeeded(), "{done:?}");
        assert_eq!((done.moved, done.grasps, done.releases), (2, 2, 2));
        assert_eq!(
            done.objects
                .iter()
                .map(|o| o.goes.clone())
                .collect::<Vec<_>>(),
            [Some(Goes::On("b".into())), None, Some(Goes::On("a".into()))]
        );
        // C never picked: A on B alone is not the stack.
        let half = outcome(&task, &[start, a_held, a_on_b.clone(), a_on_b]);
        assert!(!half.succeeded(), "{half:?}");
        assert_eq!(half.failure().unwrap(), "`c` was never grasped");
    }

    fn handover() -> Task {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/tasks/handover.toml");
        Task::read(&path).unwrap()
    }

    #[test]
    fn a_handover_is_one_grasp_and_one_release_of_the_cube_as_the_scene_sees_it() {
        use ObjectSupport::{Container, Falling, Held, Table};
        let task = handover();
        let at = |support| scene(vec![cube("cube", 0.65, -0.25, -0.175, support)]);
        let steps = [
            Table,
            Held(Side::Right),
            Held(Side::Left),
            Falling,
            Container,
        ]
        .map(at);
        // Frames p_o, p_h, p_f: the cube, the handover point, the box.
        let frames = [
            Point3::new(0.65, -0.25, -0.175),
            Point3::new(0.68, -0.01, 0.05),
            steps[0].container.bottom_center_in_base,
        ];
        let mut watch = SceneWatch::new(&steps[0], &task, &frames, &placements(&task));
        for s in &steps {
            watch.observe(s, None);
        }
        let done = watch.finish(steps.last());
        assert!(done.succeeded(), "{done:?}");
        assert_eq!((done.moved, done.grasps, done.releases), (1, 1, 1));
        assert_eq!(done.objects[0].goes, Some(Goes::InBox));
    }

    #[test]
    fn without_a_scene_each_hand_must_let_go_over_its_own_spot() {
        let baxter = embody_robot::Baxter::embedded().unwrap();
        let task = handover();
        let (meet, box_bottom) = (Point3::new(0.68, -0.01, 0.05), Point3::new(0.55, 0.4, -0.2));
        let spots = |side| match side {
            Side::Right => vec![meet],
            Side::Left => vec![box_bottom],
        };
        // Each hand closes, goes to `release` and opens there.
        let run = |release: [Point3<f64>; 2]| {
            let mut watches: Vec<GripperWatch> = [Side::Right, Side::Left]
                .into_iter()
                .map(|side| GripperWatch::new(side, spots(side)))
                .collect();
            let mut state = RobotState::at_rest(&baxter, 0.0);
            for (side, release) in [Side::Right, Side::Left].into_iter().zip(release) {
                state.arm_mut(side).gripper.gripping = true;
                watches.iter_mut().for_each(|w| w.observe(&state));
                let arm = state.arm_mut(side);
                arm.endpoint_in_base = Pose::translation(release.x, release.y, release.z);
                arm.gripper.gripping = false;
                watches.iter_mut().for_each(|w| w.observe(&state));
            }
            GripperWatch::finish(&watches)
        };
        assert_eq!(placements(&task).len(), 2);
        let done = run([meet, box_bottom]);
        assert!(done.succeeded(), "{done:?}");
        assert_eq!((done.moved, done.grasps, done.releases), (2, 2, 2));
        // The left let go at the handover point, not over the box.
        let early = run([meet, meet]);
        assert!(early.dropped && !early.succeeded(), "{early:?}");
    }
}
