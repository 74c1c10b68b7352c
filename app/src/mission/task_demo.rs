//! `embody demo --task FILE`: the mission for a task of picks and places other than
//! grab-and-place (stack, `assets/tasks/stack.toml`; handover, `assets/tasks/handover.toml`), on
//! the simulated Baxter in lockstep as [`super::demo`]. Each detected frame is one of the
//! scene's objects (the detector's order), a typed frame the box or, where one hand lets go and
//! the other closes, the handover point. Before each demonstration and each reproduction every
//! object is put down near where the scene has it (the scene-setup port) and the handover point
//! is drawn near its home; the scripted operator does the task's placements ([`placements`]) in
//! order, with both hands for a handover; the session records, trains on the CSVs read back, and
//! reproduces with new positions, each reproduction judged by what the simulator saw
//! ([`crate::workstation::TaskOutcome`]).

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use embody_lbd::{Demonstration, FrameSource, Task, Training, TrainingSettings};
use embody_robot::{GrabAndPlace, OperatorAction, SceneConfig, SceneState, Side};
use nalgebra::{Point3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use super::demo::{
    DemoError, PhaseTimes, lockstep_session, point_text, put_object_down, read_back,
    record_performed, reproduced, return_to_ready,
};
use super::operator::{HandActions, HumanStyle};
use crate::workstation::{
    Destination, Placement, RecordRequest, ReproduceRequest, Session, SimChoice, TrainRequest,
    arm_side, placements,
};

/// What to run.
#[derive(Clone, Debug)]
pub struct TaskDemoSettings {
    /// The task: placements of the right hand, or a handover from the right hand to the left
    /// and into the box (what the scripted operator does).
    pub task: Task,
    /// The simulator's scene: one object per detected frame, in the frames' order.
    pub scene: SceneConfig,
    /// Demonstrations to record. Default 8.
    pub demos: usize,
    /// Reproductions with new object positions. Default 10.
    pub trials: usize,
    /// Seed of the object positions and of the operator's variation. Default 1.
    pub seed: u64,
    /// Folder the recordings and the model go to (`demos/`, `model.json`).
    pub out: PathBuf,
    /// How to train; its task is [`Self::task`]. Default [`TrainingSettings::default`].
    pub training: TrainingSettings,
    /// How far from where the scene has it (each axis, metres) each object is put down.
    /// Default 0.03.
    pub spread_m: f64,
    /// How far from the ready spot the operator brings the arm between tasks (each axis,
    /// metres). Default 0.02.
    pub ready_spread_m: f64,
    /// Samples per second of the recorded CSVs. Default 100, the recorder's.
    pub record_rate_hz: f64,
}

impl TaskDemoSettings {
    /// The defaults for `task` in `scene`, writing to `out`.
    pub fn new(task: Task, scene: SceneConfig, out: PathBuf) -> Self {
        Self {
            training: TrainingSettings {
                task: task.clone(),
                ..TrainingSettings::default()
            },
            task,
            scene,
            demos: 8,
            trials: 10,
            seed: 1,
            out,
            spread_m: 0.03,
            ready_spread_m: 0.02,
            record_rate_hz: RecordRequest::new(PathBuf::new()).rate_hz,
        }
    }
}

/// A frame's position, base frame, by name.
#[derive(Clone, Debug, Serialize)]
pub struct FramePosition {
    /// The frame's name.
    pub name: String,
    /// Where it is, metres.
    pub position: [f64; 3],
}

/// One recorded demonstration.
#[derive(Clone, Debug, Serialize)]
pub struct TaskDemoRecord {
    /// From 1.
    pub demo: usize,
    /// The task's frames.
    pub frames: Vec<FramePosition>,
    /// The CSV file.
    pub csv: PathBuf,
    /// Robot states recorded.
    pub samples: usize,
    /// Seconds recorded (the session's clock).
    pub duration_secs: f64,
    /// Attempts the operator needed (a failed one is not kept).
    pub attempts: usize,
}

/// One reproduction.
#[derive(Clone, Debug, Serialize)]
pub struct TaskTrialRecord {
    /// From 1.
    pub trial: usize,
    /// The task's frames.
    pub frames: Vec<FramePosition>,
    /// Why it failed; `None`: it succeeded.
    pub failure: Option<String>,
    /// Policy steps run.
    pub steps: usize,
    /// Times an object of the task was grasped.
    pub grasps: usize,
    /// Times one was released.
    pub releases: usize,
    /// Per object moved, any hand's closest approach to the spot the operator grasped it at on
    /// the table (15 mm below its centre, between the finger pads), metres, over the policy's
    /// steps.
    pub closest_to_grasp_m: Vec<f64>,
    /// Seconds the reproduction took on the session's clock.
    pub secs: f64,
}

/// What the mission did.
#[derive(Debug)]
pub struct TaskDemoRun {
    /// The settings it ran with.
    pub settings: TaskDemoSettings,
    /// The demonstrations recorded.
    pub demos: Vec<TaskDemoRecord>,
    /// The training (model, K table).
    pub training: Training,
    /// The reproductions.
    pub trials: Vec<TaskTrialRecord>,
    /// Wall time per phase.
    pub times: PhaseTimes,
}

impl TaskDemoRun {
    /// Reproductions that succeeded.
    pub fn successes(&self) -> usize {
        self.trials.iter().filter(|t| t.failure.is_none()).count()
    }
}

/// Attempts the operator gets per demonstration.
const DEMO_ATTEMPTS: usize = 3;

/// Objects are put down at least this far apart (centre to centre, metres): a 4 cm cube's
/// diagonal and a finger's room.
const OBJECT_CLEARANCE_M: f64 = 0.07;

/// Draws of a layout before giving up on keeping the objects apart.
const LAYOUT_DRAWS: usize = 100;

/// Where the right hand holds the object's centre at the handover, at the middle of its spread:
/// in front of the robot, a little to the right of the midline so that the left closes beside
/// it on the midline, 25 cm over the table.
const HANDOVER_IN_BASE: [f64; 3] = [0.70, -0.015, 0.05];

/// How far from its home (each axis, metres) the handover point is drawn. Narrow across: with
/// the gripper pointing down, teleoperation's IK (no restarts) brings a hand only a little past
/// the midline. Measured: 2.75 mm short for the left at y = -0.01, 0.93 mm for the right at
/// y = 0.01 (x 0.70, endpoint z 0.035, carried there from the arm's start).
const HANDOVER_SPREAD_M: [f64; 3] = [0.03, 0.005, 0.02];

/// What each of the task's frames stands for in the scene.
#[derive(Clone, Debug)]
enum FrameObject {
    /// The scene's object of this name, this tall.
    Object { name: String, height_m: f64 },
    /// The box.
    Box,
    /// A point in the air where the hands meet.
    Handover,
}

/// Runs the mission; `progress` hears a line per step.
pub fn run(settings: TaskDemoSettings, progress: &dyn Fn(&str)) -> Result<TaskDemoRun, DemoError> {
    let task = settings.task.clone();
    let plan = placements(&task);
    let sides = operator_sides(&task, &plan)?;
    let session = lockstep_session(SimChoice {
        scene: settings.scene.clone(),
        ..SimChoice::default()
    })?;
    let scene = session
        .robot()
        .scene()
        .ok_or_else(|| DemoError::Scene("the robot reports no scene".to_owned()))?;
    let objects = frame_objects(&task, &plan, &scene)?;
    let home: Vec<[f64; 2]> = objects
        .iter()
        .filter_map(|o| match o {
            FrameObject::Object { name, .. } => scene.object(name).map(|o| {
                let p = o.pose_in_base.translation.vector;
                [p.x, p.y]
            }),
            FrameObject::Box | FrameObject::Handover => None,
        })
        .collect();
    let demos_dir = settings.out.join("demos");
    std::fs::create_dir_all(&demos_dir).map_err(|e| DemoError::Io {
        path: demos_dir.clone(),
        reason: e.to_string(),
    })?;
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let mut times = PhaseTimes::default();
    let spread = settings.ready_spread_m;

    let started = Instant::now();
    return_to_ready(&session, &mut rng, spread, &sides)?;
    let mut demos = Vec::new();
    let mut demonstrations: Vec<Demonstration> = Vec::new();
    for demo in 1..=settings.demos {
        let mut attempts = 0;
        let record = loop {
            attempts += 1;
            let frames = put_objects_down(&session, &objects, &home, settings.spread_m, &mut rng)?;
            let request = RecordRequest {
                task: task.clone(),
                frames: named(&task, &frames),
                rate_hz: settings.record_rate_hz,
                ..RecordRequest::new(demos_dir.join(format!("demo{demo}.mcap")))
            };
            let style = HumanStyle::draw(&mut rng);
            let actions = operator_actions(&style, &mut rng, &task, &plan, &objects, &frames);
            let recording = record_performed(&session, &request, &style, actions)?;
            let scene = session.robot().scene();
            let done = scene
                .as_ref()
                .is_some_and(|s| all_placed(s, &plan, &objects));
            return_to_ready(&session, &mut rng, spread, &sides)?;
            if done {
                demonstrations.push(read_back(&task, &recording.csv)?);
                break TaskDemoRecord {
                    demo,
                    frames: frame_positions(&task, &frames),
                    csv: recording.csv,
                    samples: recording.samples,
                    duration_secs: recording.duration_secs,
                    attempts,
                };
            }
            let supports: Vec<String> = scene
                .iter()
                .flat_map(|s| &s.objects)
                .map(|o| format!("`{}` {:?}", o.name, o.support))
                .collect();
            progress(&format!(
                "demonstration {demo}, attempt {attempts}: the objects did not end as the task puts them ({})",
                supports.join(", ")
            ));
            if attempts >= DEMO_ATTEMPTS {
                return Err(DemoError::Operator { demo, attempts });
            }
        };
        progress(&format!(
            "demonstration {demo}: {} states over {:.1} s",
            record.samples, record.duration_secs
        ));
        demos.push(record);
    }
    times.demonstrations_secs = started.elapsed().as_secs_f64();

    let started = Instant::now();
    progress("training");
    let training = session.train_here(&TrainRequest {
        demos: demonstrations,
        settings: TrainingSettings {
            task: task.clone(),
            ..settings.training.clone()
        },
        out: Some(settings.out.join("model.json")),
    })?;
    times.training_secs = started.elapsed().as_secs_f64();
    let model = Arc::new(training.model.clone());
    progress(&format!("K = {}", model.selection.k));

    let started = Instant::now();
    let mut trials = Vec::new();
    for trial in 1..=settings.trials {
        let frames = put_objects_down(&session, &objects, &home, settings.spread_m, &mut rng)?;
        let began = session.clock().now_secs();
        let result = reproduced(
            &session,
            ReproduceRequest {
                frames: named(&task, &frames),
                ..ReproduceRequest::new(Arc::clone(&model))
            },
        )?;
        let closest_to_grasp_m = moved_objects(&plan)
            .filter_map(|object| frames.get(object))
            .map(|&object| {
                result
                    .closest_approach_m(object - Vector3::z() * GrabAndPlace::GRASP_BELOW_CENTRE_M)
            })
            .collect();
        let record = TaskTrialRecord {
            trial,
            frames: frame_positions(&task, &frames),
            failure: result.failure(),
            steps: result.steps,
            grasps: result.task.grasps,
            releases: result.task.releases,
            closest_to_grasp_m,
            secs: session.clock().now_secs() - began,
        };
        progress(&format!(
            "trial {trial}: {}",
            record.failure.as_deref().unwrap_or("success")
        ));
        trials.push(record);
        return_to_ready(&session, &mut rng, spread, &sides)?;
    }
    times.reproductions_secs = started.elapsed().as_secs_f64();
    times.robot_secs = session.clock().now_secs();
    Ok(TaskDemoRun {
        settings,
        demos,
        training,
        trials,
        times,
    })
}

/// Per task frame, what it stands for: the detected frames the scene's objects in order, a
/// typed one the handover point where one hand lets go into the other, else the box.
fn frame_objects(
    task: &Task,
    plan: &[Placement],
    scene: &SceneState,
) -> Result<Vec<FrameObject>, DemoError> {
    let mut objects = scene.objects.iter();
    task.frames()
        .iter()
        .enumerate()
        .map(|(i, frame)| match frame.source {
            FrameSource::Detected => objects
                .next()
                .map(|o| FrameObject::Object {
                    name: o.name.clone(),
                    height_m: o.size.z,
                })
                .ok_or_else(|| {
                    DemoError::Scene(format!(
                        "the scene has {} objects, too few for the task `{}`",
                        scene.objects.len(),
                        task.name()
                    ))
                }),
            FrameSource::Typed => Ok(
                if plan
                    .iter()
                    .any(|p| p.released_at == i && matches!(p.destination, Destination::Hand(_)))
                {
                    FrameObject::Handover
                } else {
                    FrameObject::Box
                },
            ),
            FrameSource::Column => Err(DemoError::Scene(format!(
                "the frame `{}` comes from files only: the simulator cannot set it",
                frame.name
            ))),
        })
        .collect()
}

/// The arms the scripted operator moves for `plan`, checking that it can: placements by either
/// hand, each handover from the right hand to the left followed by the left's placement of the
/// same object into the box.
fn operator_sides(task: &Task, plan: &[Placement]) -> Result<Vec<Side>, DemoError> {
    let side = |arm: usize| arm_side(task.arms()[arm].name);
    let mut placements = plan.iter();
    while let Some(p) = placements.next() {
        let fits = match p.destination {
            Destination::Hand(_) => {
                side(p.arm) == Side::Right
                    && placements.next().is_some_and(|then| {
                        side(then.arm) == Side::Left
                            && then.object == p.object
                            && then.destination == Destination::Box
                    })
            }
            Destination::Box | Destination::OnObject(_) => true,
        };
        if !fits {
            return Err(DemoError::Scene(format!(
                "the task `{}`: the scripted operator places with either hand, or hands over \
                 from the right to the left and the left puts it in the box",
                task.name()
            )));
        }
    }
    Ok(task.arms().iter().map(|a| arm_side(a.name)).collect())
}

/// Puts every object down within `spread_m` of its `home` (each axis), apart from each other,
/// and draws the handover point near its home; returns each frame's position (an
/// object's centre, the box's bottom centre, the handover point).
fn put_objects_down(
    session: &Session,
    objects: &[FrameObject],
    home: &[[f64; 2]],
    spread_m: f64,
    rng: &mut impl Rng,
) -> Result<Vec<Point3<f64>>, DemoError> {
    let spread = spread_m.abs();
    let mut draw = || -> Vec<[f64; 2]> {
        home.iter()
            .map(|h| h.map(|c| c + rng.random_range(-spread..=spread)))
            .collect()
    };
    let apart = |spots: &[[f64; 2]]| {
        spots.iter().enumerate().all(|(i, a)| {
            spots[i + 1..]
                .iter()
                .all(|b| (a[0] - b[0]).hypot(a[1] - b[1]) >= OBJECT_CLEARANCE_M)
        })
    };
    let spots = std::iter::repeat_with(&mut draw)
        .take(LAYOUT_DRAWS)
        .find(|s| apart(s))
        .ok_or_else(|| {
            DemoError::Scene(format!(
                "no layout with the objects {OBJECT_CLEARANCE_M} m apart in {LAYOUT_DRAWS} draws"
            ))
        })?;
    let box_bottom = session.known_box();
    let mut spots = spots.into_iter();
    objects
        .iter()
        .map(|o| match o {
            FrameObject::Object { name, .. } => {
                let xy = spots
                    .next()
                    .ok_or_else(|| DemoError::Scene(format!("no spot for `{name}`")))?;
                put_object_down(session, name, xy)
            }
            FrameObject::Box => box_bottom
                .ok_or_else(|| DemoError::Scene("the robot does not know the box".to_owned())),
            FrameObject::Handover => Ok(Point3::from(HANDOVER_IN_BASE)
                + Vector3::from_fn(|i, _| {
                    let spread = HANDOVER_SPREAD_M[i];
                    rng.random_range(-spread..=spread)
                })),
        })
        .collect()
}

/// The operator's actions for the placements in order, with the objects at `frames`: each
/// object onto the top of what it goes on by then, or into the box, or handed from the right
/// hand to the left and into the box (`plan` as [`operator_sides`] accepts it).
fn operator_actions(
    style: &HumanStyle,
    rng: &mut impl Rng,
    task: &Task,
    plan: &[Placement],
    objects: &[FrameObject],
    frames: &[Point3<f64>],
) -> HandActions {
    let arms = task.arms();
    // Where each frame's object stands now, as the placements move them.
    let mut centres = frames.to_vec();
    let height = |i: usize| match objects.get(i) {
        Some(FrameObject::Object { height_m, .. }) => *height_m,
        _ => 0.0,
    };
    let mut actions = HandActions::default();
    let mut placements = plan.iter();
    while let Some(p) = placements.next() {
        let (Some(&object), Some(&onto)) = (
            centres.get(p.object),
            centres.get(match p.destination {
                Destination::OnObject(under) => under,
                Destination::Box | Destination::Hand(_) => p.released_at,
            }),
        ) else {
            continue;
        };
        let hand = actions.of_mut(arm_side(arms[p.arm].name));
        match p.destination {
            Destination::Box => hand.extend(style.grab_and_place(rng, object, onto).actions()),
            Destination::OnObject(under) => {
                let top = onto + Vector3::z() * (height(under) / 2.0);
                let carried = height(p.object);
                if let Some(c) = centres.get_mut(p.object) {
                    *c = top + Vector3::z() * (carried / 2.0);
                }
                hand.extend(style.place_onto(rng, object, carried, top).actions());
            }
            Destination::Hand(_) => {
                let Some(&box_bottom) =
                    placements.next().and_then(|to| centres.get(to.released_at))
                else {
                    continue;
                };
                // Both hands start the handover together.
                let secs = |a: &[OperatorAction]| a.iter().map(OperatorAction::secs).sum::<f64>();
                let behind = secs(&actions.right) - secs(&actions.left);
                actions.left.push(OperatorAction::Hold {
                    secs: behind.max(0.0),
                });
                actions.right.push(OperatorAction::Hold {
                    secs: (-behind).max(0.0),
                });
                let (right, left) = style.handover(rng, object, onto, box_bottom).actions();
                actions.right.extend(right);
                actions.left.extend(left);
            }
        }
    }
    actions
}

/// Each object `plan` moves, once, in order.
fn moved_objects(plan: &[Placement]) -> impl Iterator<Item = usize> + '_ {
    plan.iter()
        .enumerate()
        .filter(|(i, p)| plan[..*i].iter().all(|q| q.object != p.object))
        .map(|(_, p)| p.object)
}

/// Whether every placement's object ends where it goes in `scene` (a handover: where the next
/// placement puts it).
fn all_placed(scene: &SceneState, plan: &[Placement], objects: &[FrameObject]) -> bool {
    let name = |i: usize| match objects.get(i) {
        Some(FrameObject::Object { name, .. }) => Some(name.as_str()),
        _ => None,
    };
    plan.iter().all(|p| match (name(p.object), p.destination) {
        (Some(object), Destination::Box) => scene.is_in_container(object),
        (Some(object), Destination::OnObject(under)) => {
            name(under).is_some_and(|under| scene.is_on(object, under))
        }
        (Some(_), Destination::Hand(_)) => true,
        (None, _) => false,
    })
}

fn named(task: &Task, frames: &[Point3<f64>]) -> Vec<(String, Point3<f64>)> {
    task.frames()
        .iter()
        .zip(frames)
        .map(|(f, p)| (f.name.clone(), *p))
        .collect()
}

fn frame_positions(task: &Task, frames: &[Point3<f64>]) -> Vec<FramePosition> {
    task.frames()
        .iter()
        .zip(frames)
        .map(|(f, p)| FramePosition {
            name: f.name.clone(),
            position: (*p).into(),
        })
        .collect()
}

/// The run as one JSON object: the task, K, the demonstrations, the trials, the successes and
/// the phases' times.
pub fn json(run: &TaskDemoRun) -> serde_json::Value {
    serde_json::json!({
        "task": run.settings.task.name(),
        "seed": run.settings.seed,
        "k": run.training.model.selection.k,
        "demos": run.demos,
        "trials": run.trials,
        "successes": run.successes(),
        "times": run.times,
    })
}

/// The run as a table for the terminal.
pub fn text(run: &TaskDemoRun) -> String {
    let mut out = format!(
        "task {}: {} demonstrations, K = {}, {}/{} reproductions succeeded\n",
        run.settings.task.name(),
        run.demos.len(),
        run.training.model.selection.k,
        run.successes(),
        run.trials.len()
    );
    for t in &run.trials {
        let frames: Vec<String> = t
            .frames
            .iter()
            .map(|f| format!("{} {}", f.name, point_text(f.position.into())))
            .collect();
        let closest: Vec<String> = t
            .closest_to_grasp_m
            .iter()
            .map(|m| format!("{:.1}", m * 1e3))
            .collect();
        out += &format!(
            "trial {:>2}  {}  closest to each grasp {} mm  {}\n",
            t.trial,
            frames.join("  "),
            closest.join("/"),
            t.failure.as_deref().unwrap_or("success")
        );
    }
    out += &format!(
        "wall time: demonstrations {:.1} s, training {:.1} s, reproductions {:.1} s; robot time {:.1} s\n",
        run.times.demonstrations_secs,
        run.times.training_secs,
        run.times.reproductions_secs,
        run.times.robot_secs
    );
    out
}

/// Writes `report.json` and `report.md` (the table) into `dir`; returns their paths.
pub fn write(run: &TaskDemoRun, dir: &Path) -> Result<Vec<PathBuf>, DemoError> {
    let io = |path: &Path| {
        let path = path.to_owned();
        move |e: std::io::Error| DemoError::Io {
            path,
            reason: e.to_string(),
        }
    };
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let json_path = dir.join("report.json");
    let md_path = dir.join("report.md");
    let json_text = serde_json::to_string_pretty(&json(run)).map_err(|e| DemoError::Io {
        path: json_path.clone(),
        reason: e.to_string(),
    })?;
    std::fs::write(&json_path, json_text).map_err(io(&json_path))?;
    std::fs::write(&md_path, format!("```\n{}```\n", text(run))).map_err(io(&md_path))?;
    Ok(vec![json_path, md_path])
}
