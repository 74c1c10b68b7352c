//! `embody demo`: the whole mission on the simulated Baxter, through the real paths. A scripted
//! operator gives N grab-and-place demonstrations through the teleop mapping with the object at
//! random places, the session's recorder writes each (MCAP and CSV), the session trains on the
//! CSVs read back (K by the criterion), and M reproductions with new object positions run
//! through the command loop; each is judged by what the simulator saw happen to the object.
//!
//! The session runs on a lockstep clock ([`SimTime::Lockstep`]): the simulator, the command
//! loop and the operator take turns on one simulated clock, so the run takes the wall time its
//! computation takes, not the robot's time, and its stamps, rates and timeouts are all on that
//! clock. Over ROS ([`DemoSettings::ros`]) the robot is `embody sim` on a master, in real time,
//! its objects put down through the sim's scene-setup services, and each task judged by where
//! those services say the object ended.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use embody_lbd::{
    Demonstration, Model, ReadSettings, Task, Training, TrainingSettings, read_demonstration_for,
};
use embody_robot::{Arrangement, GrabAndPlace, Recording, SceneSetup, Side};
use nalgebra::Point3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use super::operator::{self, HandActions, HumanStyle};
use crate::workstation::{
    Ending, RecordRequest, ReproduceRequest, ReproductionResult, RobotChoice, RosChoice, Session,
    SessionError, SimChoice, SimTime, StepTiming, TrainRequest,
};

/// What to run.
#[derive(Clone, Debug)]
pub struct DemoSettings {
    /// Demonstrations to record. Default 8.
    pub demos: usize,
    /// Reproductions with new object positions. Default 20.
    pub trials: usize,
    /// Seed of the object positions and of the operator's variation. Default 1.
    pub seed: u64,
    /// Folder the recordings and the model go to (`demos/`, `model.json`).
    pub out: PathBuf,
    /// How to train. Default [`TrainingSettings::default`] (K by AIC over 1..10).
    pub training: TrainingSettings,
    /// Where the objects of the demonstrations are put down, base frame.
    pub area: ObjectArea,
    /// Where the objects of the reproductions are put down. Default the same area.
    pub trial_area: ObjectArea,
    /// Where the box is moved to (its bottom's centre) before each demonstration and each
    /// reproduction; `None` (the default) leaves it where the scene has it.
    pub box_area: Option<ObjectArea>,
    /// How far from the ready spot the operator brings the arm between tasks (each axis, metres):
    /// the start posture of the next demonstration or reproduction. Default 0.02.
    pub ready_spread_m: f64,
    /// `embody sim` on this ROS master instead of the simulator in this process (`None`, the
    /// default).
    pub ros: Option<RosChoice>,
}

impl DemoSettings {
    /// The defaults, writing to `out`.
    pub fn new(out: PathBuf) -> Self {
        Self {
            demos: 8,
            trials: 20,
            seed: 1,
            out,
            training: TrainingSettings::default(),
            area: ObjectArea::default(),
            trial_area: ObjectArea::default(),
            box_area: None,
            ready_spread_m: 0.02,
            ros: None,
        }
    }
}

/// A rectangle of the table where the object is put down, base frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ObjectArea {
    /// Forward, metres: from, to.
    pub x_m: [f64; 2],
    /// Left, metres: from, to.
    pub y_m: [f64; 2],
}

impl Default for ObjectArea {
    /// 16 × 16 cm in front of the right arm, right of centre and clear of the box (the default
    /// scene's box spans y -0.5 to -0.3).
    fn default() -> Self {
        Self {
            x_m: [0.58, 0.74],
            y_m: [-0.24, -0.08],
        }
    }
}

impl ObjectArea {
    /// The area grown by `margin_m` on every side.
    pub fn grown(&self, margin_m: f64) -> Self {
        Self {
            x_m: [self.x_m[0] - margin_m, self.x_m[1] + margin_m],
            y_m: [self.y_m[0] - margin_m, self.y_m[1] + margin_m],
        }
    }

    /// One spot: this point, every time.
    pub fn point(x_m: f64, y_m: f64) -> Self {
        Self {
            x_m: [x_m, x_m],
            y_m: [y_m, y_m],
        }
    }

    pub(super) fn draw(&self, rng: &mut impl Rng) -> [f64; 2] {
        // An empty range is one spot (a constant object).
        let mut within = |[lo, hi]: [f64; 2]| {
            if lo < hi {
                rng.random_range(lo..hi)
            } else {
                lo
            }
        };
        [within(self.x_m), within(self.y_m)]
    }
}

/// Why the mission could not run.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DemoError {
    /// The session refused or failed.
    #[error(transparent)]
    Session(#[from] SessionError),
    /// The scene lacks what the task needs.
    #[error("the scene: {0}")]
    Scene(String),
    /// A recorded demonstration could not be read back.
    #[error("reading the demonstration {path}: {reason}")]
    Demonstration {
        /// The CSV.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// The operator failed too many demonstrations in a row.
    #[error("the scripted operator failed {attempts} attempts at demonstration {demo}")]
    Operator {
        /// Which demonstration (from 1).
        demo: usize,
        /// Attempts made.
        attempts: usize,
    },
    /// Training outside the session failed.
    #[error("training: {0}")]
    Training(#[from] embody_lbd::TrainingError),
    /// The model's regression could not be formed (for the report's plots).
    #[error("the regression: {0}")]
    Regression(#[from] embody_lbd::GmrError),
    /// Writing the output folder failed.
    #[error("writing {path}: {reason}")]
    Io {
        /// What.
        path: PathBuf,
        /// Why.
        reason: String,
    },
}

/// One recorded demonstration.
#[derive(Clone, Debug, Serialize)]
pub struct DemoRecord {
    /// From 1.
    pub demo: usize,
    /// The object's position, base frame.
    pub object: [f64; 3],
    /// The box's bottom centre, base frame.
    pub r#box: [f64; 3],
    /// The MCAP file.
    pub mcap: PathBuf,
    /// The CSV file.
    pub csv: PathBuf,
    /// Robot states recorded.
    pub samples: usize,
    /// Seconds recorded (the session's clock).
    pub duration_secs: f64,
    /// Attempts the operator needed (a failed one is not kept).
    pub attempts: usize,
}

/// Why a reproduction failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FailureCause {
    /// It ran past its timeout.
    TimedOut,
    /// It was stopped.
    Stopped,
    /// The gripper never took hold of the object.
    NeverGrasped,
    /// The gripper never let go of it.
    NeverReleased,
    /// It was let go of outside the box.
    Dropped,
    /// Grasped more than once (dropped and picked up again).
    GraspedAgain,
    /// Released more than once.
    ReleasedAgain,
    /// It did not end in the box for another reason.
    NotInBox,
    /// The robot's states broke off (gone, a joint jump, a lost calibration): the arm held.
    Interrupted,
    /// An arm's way to its target left the workspace box and the safety filter held it.
    HeldOutside,
}

impl FailureCause {
    /// Why `result` failed, or `None` if it succeeded.
    pub fn of(result: &ReproductionResult) -> Option<Self> {
        match result.ending {
            Ending::TimedOut => return Some(Self::TimedOut),
            Ending::Stopped => return Some(Self::Stopped),
            Ending::Interrupted(_) => return Some(Self::Interrupted),
            Ending::HeldOutside(_) => return Some(Self::HeldOutside),
            Ending::Finished => {}
        }
        let task = &result.task;
        if task.succeeded() {
            None
        } else if task.grasps == 0 {
            Some(Self::NeverGrasped)
        } else if task.dropped {
            Some(Self::Dropped)
        } else if task.releases == 0 {
            Some(Self::NeverReleased)
        } else if task.grasps > 1 {
            Some(Self::GraspedAgain)
        } else if task.releases > 1 {
            Some(Self::ReleasedAgain)
        } else {
            Some(Self::NotInBox)
        }
    }

    /// A few words for the table.
    pub fn describe(self) -> &'static str {
        match self {
            Self::TimedOut => "timed out",
            Self::Stopped => "stopped",
            Self::NeverGrasped => "never grasped",
            Self::NeverReleased => "never released",
            Self::Dropped => "dropped outside the box",
            Self::GraspedAgain => "grasped more than once",
            Self::ReleasedAgain => "released more than once",
            Self::NotInBox => "not in the box",
            Self::Interrupted => "interrupted",
            Self::HeldOutside => "held at the workspace's edge",
        }
    }
}

/// One reproduction.
#[derive(Clone, Debug, Serialize)]
pub struct TrialRecord {
    /// From 1.
    pub trial: usize,
    /// The object's position, base frame.
    pub object: [f64; 3],
    /// The box's bottom centre, base frame.
    pub r#box: [f64; 3],
    /// `success` or `failure`.
    pub result: &'static str,
    /// Why it failed.
    pub cause: Option<FailureCause>,
    /// Policy steps run.
    pub steps: usize,
    /// Times the object was grasped.
    pub grasps: usize,
    /// Times it was released.
    pub releases: usize,
    /// It ended in the box.
    pub in_box: bool,
    /// It came to rest outside the box after being let go of.
    pub dropped: bool,
    /// Seconds the reproduction took on the session's clock.
    pub secs: f64,
    /// The hand's closest approach to the spot the demonstrations closed at (15 mm below the
    /// object's centre, between the finger pads), metres, over the policy's steps.
    pub closest_to_grasp_m: f64,
    /// The hand's closest approach to the spot the demonstrations opened at on average (the
    /// model's mean release relation to the box), metres.
    pub closest_to_release_m: f64,
    /// How far the last step's target is above that spot, metres (negative: below).
    pub end_target_above_release_m: f64,
    /// How far the hand is above it at the last step, metres.
    pub end_hand_above_release_m: f64,
    /// Per step: the hand target and the hand, base frame (for the plots).
    #[serde(skip)]
    pub trace: Vec<(Point3<f64>, Point3<f64>)>,
    /// Per step: where its computation's wall time went.
    #[serde(skip)]
    pub timings: Vec<StepTiming>,
}

/// Wall time of each phase, seconds.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct PhaseTimes {
    /// Recording the demonstrations (with the operator's returns).
    pub demonstrations_secs: f64,
    /// Training.
    pub training_secs: f64,
    /// The reproductions (with the returns between them).
    pub reproductions_secs: f64,
    /// The session's clock at the end: the robot's time the whole run took.
    pub robot_secs: f64,
}

/// What the mission did.
#[derive(Debug)]
pub struct DemoRun {
    /// The settings it ran with.
    pub settings: DemoSettings,
    /// Where the scene's box stood at the start, its bottom's centre, base frame (each
    /// demonstration and trial says where it stood then).
    pub box_bottom: Point3<f64>,
    /// The box's outer length (x), width (y) and height (z), metres.
    pub box_outer_size_m: [f64; 3],
    /// The reproductions' policy rate, steps per second.
    pub reproduction_rate_hz: f64,
    /// The demonstrations recorded.
    pub demos: Vec<DemoRecord>,
    /// The demonstrations as read back from their CSVs (what training saw).
    pub demonstrations: Vec<Demonstration>,
    /// The training (model, K table).
    pub training: Training,
    /// The reproductions.
    pub trials: Vec<TrialRecord>,
    /// Wall time per phase.
    pub times: PhaseTimes,
}

impl DemoRun {
    /// Reproductions that succeeded.
    pub fn successes(&self) -> usize {
        self.trials.iter().filter(|t| t.cause.is_none()).count()
    }

    /// Their share of all trials (0 with none).
    pub fn success_rate(&self) -> f64 {
        if self.trials.is_empty() {
            0.0
        } else {
            self.successes() as f64 / self.trials.len() as f64
        }
    }
}

/// Attempts the operator gets per demonstration.
const DEMO_ATTEMPTS: usize = 3;

/// Longest wait for an event that follows at once (a recording finishing, a reproduction in
/// lockstep), wall time.
pub(super) const EVENT_WAIT: Duration = Duration::from_secs(300);

/// Runs the mission; `progress` hears a line per step.
pub fn run(settings: DemoSettings, progress: &dyn Fn(&str)) -> Result<DemoRun, DemoError> {
    let session = match &settings.ros {
        None => lockstep_session(SimChoice::default())?,
        Some(ros) => ros_session(ros)?,
    };
    let scene = arrangement(&session)?;
    let object_name = first_object(&session)?;
    let box_bottom = scene.box_bottom_in_base;
    let box_outer_size_m = scene.box_outer_size.into();
    let demos_dir = settings.out.join("demos");
    std::fs::create_dir_all(&demos_dir).map_err(|e| DemoError::Io {
        path: demos_dir.clone(),
        reason: e.to_string(),
    })?;
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let mut times = PhaseTimes::default();

    let started = Instant::now();
    let spread = settings.ready_spread_m;
    return_to_ready(&session, &mut rng, spread, &[Side::Right])?;
    let mut demos = Vec::new();
    let mut demonstrations = Vec::new();
    for demo in 1..=settings.demos {
        let mut attempts = 0;
        let (record, demonstration) = loop {
            attempts += 1;
            let box_bottom = put_box_down(&session, settings.box_area, &mut rng)?;
            let object = put_object_down(&session, &object_name, settings.area.draw(&mut rng))?;
            let file = demos_dir.join(format!("demo{demo}.mcap"));
            let recording = demonstrate(&session, &mut rng, &file, object, box_bottom)?;
            let in_box = arrangement(&session)?.is_in_box(&object_name);
            return_to_ready(&session, &mut rng, spread, &[Side::Right])?;
            if in_box {
                let demonstration = read_back(&Task::grab_and_place(), &recording.csv)?;
                break (
                    DemoRecord {
                        demo,
                        object: object.into(),
                        r#box: box_bottom.into(),
                        mcap: recording.mcap,
                        csv: recording.csv,
                        samples: recording.samples,
                        duration_secs: recording.duration_secs,
                        attempts,
                    },
                    demonstration,
                );
            }
            progress(&format!(
                "demonstration {demo}, attempt {attempts}: the object did not end in the box"
            ));
            if attempts >= DEMO_ATTEMPTS {
                return Err(DemoError::Operator { demo, attempts });
            }
        };
        progress(&format!(
            "demonstration {demo}: object at {}, {} states over {:.1} s",
            point_text(record.object.into()),
            record.samples,
            record.duration_secs
        ));
        demos.push(record);
        demonstrations.push(demonstration);
    }
    times.demonstrations_secs = started.elapsed().as_secs_f64();

    let started = Instant::now();
    progress("training");
    let training = session.train_here(&TrainRequest {
        demos: demonstrations.clone(),
        settings: settings.training.clone(),
        out: Some(settings.out.join("model.json")),
    })?;
    times.training_secs = started.elapsed().as_secs_f64();
    let model = Arc::new(training.model.clone());
    progress(&format!("K = {}", model.selection.k));
    let reproduction = ReproduceRequest::new(Arc::clone(&model));

    let started = Instant::now();
    let mut trials = Vec::new();
    for trial in 1..=settings.trials {
        let box_bottom = put_box_down(&session, settings.box_area, &mut rng)?;
        let xy = settings.trial_area.draw(&mut rng);
        let record = reproduce_trial(&session, &reproduction, &object_name, xy, box_bottom, trial)?;
        progress(&format!(
            "trial {trial}: object at {}, {}",
            point_text(record.object.into()),
            record.cause.map_or("success", FailureCause::describe)
        ));
        trials.push(record);
        return_to_ready(&session, &mut rng, spread, &[Side::Right])?;
    }
    times.reproductions_secs = started.elapsed().as_secs_f64();
    times.robot_secs = session.clock().now_secs();
    Ok(DemoRun {
        settings,
        box_bottom,
        box_outer_size_m,
        reproduction_rate_hz: reproduction.rate_hz,
        demos,
        demonstrations,
        training,
        trials,
        times,
    })
}

/// A session on the simulator in lockstep, with `sim`'s scene and arms, once its first state
/// has arrived.
pub(super) fn lockstep_session(sim: SimChoice) -> Result<Session, DemoError> {
    let session = Session::start(&RobotChoice::Sim(SimChoice {
        camera_fps: 0.0,
        time: SimTime::Lockstep,
        ..sim
    }))?;
    session.wait_for_state(Duration::from_secs(10))?;
    Ok(session)
}

/// Longest wait for `embody sim`'s first state over ROS: the node registers, subscribes and
/// connects in the background.
const ROS_STATE_WAIT: Duration = Duration::from_secs(30);

/// A session on `embody sim` over ROS as `ros` says, once its first state has arrived.
fn ros_session(ros: &RosChoice) -> Result<Session, DemoError> {
    let session = Session::start(&RobotChoice::Ros(ros.clone()))?;
    session.wait_for_state(ROS_STATE_WAIT)?;
    Ok(session)
}

/// One reproduction of `request` with the object `name` put down at `xy` and the box at
/// `box_bottom`, judged by what the simulator saw.
pub(super) fn reproduce_trial(
    session: &Session,
    request: &ReproduceRequest,
    name: &str,
    xy: [f64; 2],
    box_bottom: Point3<f64>,
    trial: usize,
) -> Result<TrialRecord, DemoError> {
    let object = put_object_down(session, name, xy)?;
    let began = session.clock().now_secs();
    let mut result = reproduced(
        session,
        ReproduceRequest {
            object: Some(object),
            goal: Some(box_bottom),
            ..request.clone()
        },
    )?;
    // Over ROS the reproduction tells the task from the gripper alone, which lets go over the box
    // whether or not the object falls in; where the object ended is the simulator's to say.
    result.task.placed &= arrangement(session)?.is_in_box(name);
    Ok(trial_record(
        result,
        &request.model,
        trial,
        session.clock().now_secs() - began,
    ))
}

/// The result of `request`, run to its end.
pub(super) fn reproduced(
    session: &Session,
    request: ReproduceRequest,
) -> Result<ReproductionResult, DemoError> {
    Ok(session.reproduce(request)?.wait(EVENT_WAIT)?)
}

/// The record of one reproduction of `model`, `trial`, which took `secs` on the session's
/// clock.
pub(super) fn trial_record(
    result: ReproductionResult,
    model: &Model,
    trial: usize,
    secs: f64,
) -> TrialRecord {
    let object = result.object;
    let box_bottom = result.goal;
    let cause = FailureCause::of(&result);
    let task = &result.task;
    let grasp_spot = object - nalgebra::Vector3::new(0.0, 0.0, GrabAndPlace::GRASP_BELOW_CENTRE_M);
    let closest_to_grasp_m = result.closest_approach_m(grasp_spot);
    // Grab-and-place's last gripper event is the release, in the box's frame.
    let release_spot = box_bottom
        + model
            .gripper
            .last()
            .map_or_else(nalgebra::Vector3::zeros, |release| release.mean);
    let closest_to_release_m = result.closest_approach_m(release_spot);
    let above_release = |p: &Point3<f64>| p.z - release_spot.z;
    // Grab-and-place moves one arm.
    let trace = result.arms.first().map_or(&[][..], |arm| &arm.trace);
    let (end_target_above_release_m, end_hand_above_release_m) =
        trace.last().map_or((f64::NAN, f64::NAN), |(target, hand)| {
            (above_release(target), above_release(hand))
        });
    TrialRecord {
        trial,
        object: object.into(),
        r#box: box_bottom.into(),
        result: if cause.is_none() {
            "success"
        } else {
            "failure"
        },
        cause,
        steps: result.steps,
        grasps: task.grasps,
        releases: task.releases,
        in_box: task.placed,
        dropped: task.dropped,
        secs,
        closest_to_grasp_m,
        closest_to_release_m,
        end_target_above_release_m,
        end_hand_above_release_m,
        trace: trace.to_vec(),
        timings: result.timings,
    }
}

/// The robot's scene setup (the simulator's, in this process or over ROS).
fn scene_setup(session: &Session) -> Result<&Arc<dyn SceneSetup>, DemoError> {
    Ok(session.robot().scene_setup().map_err(SessionError::from)?)
}

/// Where the box and the objects are now.
pub(super) fn arrangement(session: &Session) -> Result<Arrangement, DemoError> {
    scene_setup(session)?
        .arrangement()
        .map_err(|e| DemoError::Scene(e.to_string()))
}

/// The name of the scene's first object.
pub(super) fn first_object(session: &Session) -> Result<String, DemoError> {
    arrangement(session)?
        .objects
        .first()
        .map(|o| o.name.clone())
        .ok_or_else(|| DemoError::Scene("no object on the table".to_owned()))
}

/// Moves the box to a place drawn in `area`, if any; returns where its bottom's centre is.
pub(super) fn put_box_down(
    session: &Session,
    area: Option<ObjectArea>,
    rng: &mut impl Rng,
) -> Result<Point3<f64>, DemoError> {
    match area {
        Some(area) => scene_setup(session)?.place_box(area.draw(rng)),
        None => scene_setup(session)?
            .arrangement()
            .map(|a| a.box_bottom_in_base),
    }
    .map_err(|e| DemoError::Scene(e.to_string()))
}

/// Puts the object down at `xy` and returns where its centre is.
pub(super) fn put_object_down(
    session: &Session,
    name: &str,
    xy: [f64; 2],
) -> Result<Point3<f64>, DemoError> {
    scene_setup(session)?
        .place_object(name, xy)
        .map_err(|e| DemoError::Scene(e.to_string()))
}

/// Records one demonstration: recording starts, the operator does the task, recording stops.
fn demonstrate(
    session: &Session,
    rng: &mut impl Rng,
    file: &Path,
    object: Point3<f64>,
    box_bottom: Point3<f64>,
) -> Result<Recording, DemoError> {
    let request = RecordRequest {
        object: Some(object),
        goal: Some(box_bottom),
        ..RecordRequest::new(file.to_owned())
    };
    let style = HumanStyle::draw(rng);
    let task = style.grab_and_place(rng, object, box_bottom);
    record_performed(session, &request, &style, task.actions())
}

/// Records `request` while the operator of `style` does `actions`: recording starts, the
/// operator does them, recording stops.
pub(super) fn record_performed(
    session: &Session,
    request: &RecordRequest,
    style: &HumanStyle,
    actions: impl Into<HandActions>,
) -> Result<Recording, DemoError> {
    let recorded = session.start_recording(request)?;
    let performed = operator::perform(session, style, actions);
    session.stop_recording()?;
    let recording = recorded.wait(EVENT_WAIT)?;
    performed?;
    Ok(recording)
}

/// The operator brings the arms on `sides` back to within `spread_m` of their ready spots, both
/// hands at once.
pub(super) fn return_to_ready(
    session: &Session,
    rng: &mut impl Rng,
    spread_m: f64,
    sides: &[Side],
) -> Result<(), DemoError> {
    let state = session.wait_for_state(Duration::from_secs(10))?;
    let style = HumanStyle::draw(rng);
    let mut actions = HandActions::default();
    for &side in sides {
        let arm = state.arm(side);
        let endpoint = arm.endpoint_in_base.translation.vector.into();
        *actions.of_mut(side) =
            style.return_to_ready(rng, side, endpoint, arm.gripper.is_closed(), spread_m);
    }
    operator::perform(session, &style, actions)?;
    Ok(())
}

/// The demonstration of `task` recorded to `csv`.
pub(super) fn read_back(task: &Task, csv: &Path) -> Result<Demonstration, DemoError> {
    read_demonstration_for(task, csv, &ReadSettings::default())
        .map(|read| read.demonstration)
        .map_err(|e| DemoError::Demonstration {
            path: csv.to_owned(),
            reason: e.to_string(),
        })
}

/// `x,y,z` in metres, to the millimetre.
pub fn point_text(p: Point3<f64>) -> String {
    format!("{:.3},{:.3},{:.3}", p.x, p.y, p.z)
}
