//! What a mission run is told: the task and its scene, how many demonstrations and
//! reproductions, and where the objects are put down for each.

use std::path::PathBuf;

use embody_lbd::{Task, TrainingSettings};
use embody_robot::{SceneConfig, SimWorld};
use rand::Rng;
use serde::Serialize;

use crate::workstation::{RecordRequest, RosChoice, SimChoice};

/// What to run.
#[derive(Clone, Debug)]
pub struct DemoSettings {
    /// The task: its placements (by either hand, or handed over from the right to the left)
    /// are what the scripted operator does. Default the thesis's grab-and-place.
    pub task: Task,
    /// The simulator's scene: one object per detected frame, in the frames' order. Default
    /// [`SceneConfig::default`].
    pub scene: SceneConfig,
    /// Demonstrations to record. Default 8.
    pub demos: usize,
    /// Reproductions with new object positions. Default 20.
    pub trials: usize,
    /// Seed of the object positions and of the operator's variation. Default 1.
    pub seed: u64,
    /// Folder the recordings and the model go to (`demos/`, `model.json`).
    pub out: PathBuf,
    /// How to train; its task is [`Self::task`]. Default [`TrainingSettings::default`] (K by
    /// AIC over 1..10).
    pub training: TrainingSettings,
    /// Where the objects of the demonstrations are put down.
    pub placing: Placing,
    /// Where the objects of the reproductions are put down. Default as the demonstrations'.
    pub trial_placing: Placing,
    /// Where the box is moved to (its bottom's centre) before each demonstration and each
    /// reproduction; `None` (the default) leaves it where the scene has it.
    pub box_area: Option<ObjectArea>,
    /// How far from the ready spot the operator brings the arm between tasks (each axis, metres):
    /// the start posture of the next demonstration or reproduction. Default 0.02.
    pub ready_spread_m: f64,
    /// Samples per second of the recorded CSVs. Default 100, the recorder's.
    pub record_rate_hz: f64,
    /// `embody sim` on this ROS master instead of the simulator in this process (`None`, the
    /// default).
    pub ros: Option<RosChoice>,
    /// The in-process simulator's world. Default [`SimWorld::default`].
    pub world: SimWorld,
}

impl DemoSettings {
    /// The thesis's grab-and-place on the default scene, writing to `out`.
    pub fn new(out: PathBuf) -> Self {
        Self::for_task(Task::grab_and_place(), SceneConfig::default(), out)
    }

    /// The defaults for `task` in `scene`, writing to `out`: the thesis's grab-and-place puts
    /// its object down in [`ObjectArea::default`] (drawn for the default scene), every other
    /// task each object within 3 cm of where its scene has it.
    pub fn for_task(task: Task, scene: SceneConfig, out: PathBuf) -> Self {
        let placing = if task == Task::grab_and_place() {
            Placing::InArea(ObjectArea::default())
        } else {
            Placing::NearHome { spread_m: 0.03 }
        };
        Self {
            training: TrainingSettings::for_task(task.clone()),
            task,
            scene,
            demos: 8,
            trials: 20,
            seed: 1,
            out,
            placing,
            trial_placing: placing,
            box_area: None,
            ready_spread_m: 0.02,
            record_rate_hz: RecordRequest::new(PathBuf::new()).rate_hz,
            ros: None,
            world: SimWorld::default(),
        }
    }

    /// The in-process simulator these settings run on: their scene in their world.
    pub fn sim_choice(&self) -> SimChoice {
        SimChoice {
            scene: self.scene.clone(),
            world: self.world,
            ..SimChoice::default()
        }
    }
}

/// Where the objects are put down before a demonstration or a reproduction, each apart from
/// the others.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Placing {
    /// Each object anywhere in this area.
    InArea(ObjectArea),
    /// Each object within this distance of where the scene has it, each axis.
    NearHome {
        /// Metres.
        spread_m: f64,
    },
}

impl Placing {
    /// The placing reaching `margin_m` further on every side.
    pub fn grown(&self, margin_m: f64) -> Self {
        match *self {
            Self::InArea(area) => Self::InArea(area.grown(margin_m)),
            Self::NearHome { spread_m } => Self::NearHome {
                spread_m: spread_m + margin_m,
            },
        }
    }

    /// One spot, (x, y) in the base frame, for an object whose scene has it at `home`.
    pub(super) fn draw(&self, home: [f64; 2], rng: &mut impl Rng) -> [f64; 2] {
        match *self {
            Self::InArea(area) => area.draw(rng),
            Self::NearHome { spread_m } => {
                let spread = spread_m.abs();
                home.map(|c| c + rng.random_range(-spread..=spread))
            }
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
