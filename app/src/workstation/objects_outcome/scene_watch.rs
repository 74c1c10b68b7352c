//! The outcome as the simulator's scene tells it: the objects of the task's detected frames
//! watched once per step, judged where they rest at the end.

use embody_lbd::{Destination, FrameSource, Placement, Task};
use embody_robot::{ObjectSupport, RobotState, SceneObject, SceneState};
use nalgebra::Point3;

use super::outcome::{Evidence, Goes, ObjectOutcome, TaskOutcome};
use super::support_watch::SupportWatch;

/// One watched object: its scene name and where the task puts it.
#[derive(Debug)]
struct Watched {
    name: String,
    goes: Option<Goes>,
    support: SupportWatch,
}

/// Watches the objects of a task's frames in the simulator's scene, once per step.
#[derive(Debug)]
pub(in crate::workstation) struct SceneWatch {
    watched: Vec<Watched>,
}

impl SceneWatch {
    /// Watches the scene's object nearest each of the task's detected frames (at
    /// `frames_in_base`), to end as `placements` say.
    pub(in crate::workstation) fn new(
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
    pub(in crate::workstation) fn observe(
        &mut self,
        scene: &SceneState,
        robot: Option<&RobotState>,
    ) {
        for w in &mut self.watched {
            let object = scene.object(&w.name).map(|o| (o.support, o.centre()));
            w.support.observe(object, robot);
        }
    }

    /// Whether a watched object is falling in `scene` (let go of, or bounced, and not yet
    /// landed).
    pub(in crate::workstation) fn any_falling(&self, scene: &SceneState) -> bool {
        self.watched.iter().any(|w| {
            scene
                .object(&w.name)
                .is_some_and(|o| o.support == ObjectSupport::Falling)
        })
    }

    /// The outcome, given the scene at the end.
    pub(in crate::workstation) fn finish(mut self, scene: Option<&SceneState>) -> TaskOutcome {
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

#[cfg(test)]
mod tests {
    use super::*;
    use embody_lbd::placements;
    use embody_robot::{Container, ObjectColor, ObjectSupport, Pose, Side, Table};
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
}
