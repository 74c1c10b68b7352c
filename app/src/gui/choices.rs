//! What the operator chose, kept between runs in eframe's storage.

use std::collections::BTreeMap;
use std::path::PathBuf;

use embody_lbd::{Criterion, KChoice, Task, TrainingSettings};
use embody_robot::MappingMode;
use nalgebra::Point3;
use serde::{Deserialize, Serialize};

/// Where a task frame's position comes from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub(super) enum PointSource {
    /// The robot's: the simulator's object and box, or detection.
    #[default]
    Robot,
    /// Typed in the panel.
    Typed,
}

/// An object or box position and where it comes from.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub(super) struct PointChoice {
    pub(super) source: PointSource,
    /// The typed position, base frame, metres.
    pub(super) typed: [f64; 3],
}

impl PointChoice {
    fn new(typed: [f64; 3]) -> Self {
        Self {
            source: PointSource::Robot,
            typed,
        }
    }

    /// The typed point, or `None` to let the session take the robot's.
    pub(super) fn resolve(&self) -> Option<Point3<f64>> {
        (self.source == PointSource::Typed).then(|| self.typed.into())
    }
}

/// How K is chosen, as the panel offers it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub(super) enum KMode {
    /// By a criterion over 1..=k_max.
    Auto,
    /// This K.
    Fixed,
}

/// Which plots the lower half shows.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub(super) enum PlotTab {
    /// Operator input against the robot, per axis, and the head.
    #[default]
    Teleop,
    /// The demonstrations, raw and aligned.
    Demonstrations,
    /// The K sweep, the GMM and the GMR.
    Learning,
    /// A reproduction's target against the hand.
    Reproduction,
}

/// Everything the operator set.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub(super) struct Choices {
    pub(super) demos_dir: PathBuf,
    pub(super) model_file: PathBuf,
    pub(super) k_mode: KMode,
    pub(super) criterion: Criterion,
    pub(super) k_max: usize,
    /// How far the sweep may go past `k_max` while the criterion still falls there.
    pub(super) k_cap: usize,
    pub(super) fixed_k: usize,
    pub(super) leave_one_out: bool,
    /// Each task frame's choice by the frame's name; a frame not here takes the robot's.
    pub(super) frames: BTreeMap<String, PointChoice>,
    pub(super) rate_hz: f64,
    pub(super) adaptive: bool,
    pub(super) camera: Option<String>,
    pub(super) plot_tab: PlotTab,
    pub(super) show_workspace: bool,
    /// How teleoperation maps hand motion onto the arms.
    pub(super) mapping_mode: MappingMode,
}

impl Default for Choices {
    fn default() -> Self {
        Self {
            demos_dir: PathBuf::from("demos"),
            model_file: PathBuf::from("model.json"),
            k_mode: KMode::Auto,
            criterion: Criterion::Aic,
            k_max: 10,
            k_cap: 20,
            fixed_k: 8,
            leave_one_out: true,
            frames: BTreeMap::new(),
            rate_hz: 10.0,
            adaptive: true,
            camera: None,
            plot_tab: PlotTab::default(),
            show_workspace: true,
            mapping_mode: MappingMode::default(),
        }
    }
}

impl Choices {
    /// The key under which eframe stores them.
    pub(super) const STORAGE_KEY: &str = "embody.choices";

    /// The choice for the frame `name`, made (the robot's, a place on the default scene's
    /// table typed) when there is none.
    pub(super) fn frame_mut(&mut self, name: &str) -> &mut PointChoice {
        self.frames.entry(name.to_owned()).or_insert_with(|| {
            PointChoice::new(match name {
                "p_f" => [0.55, -0.4, -0.2],
                _ => [0.65, -0.2, -0.175],
            })
        })
    }

    /// The typed positions of `task`'s frames, by name: what a request gives the session.
    pub(super) fn typed_frames(&self, task: &Task) -> Vec<(String, Point3<f64>)> {
        task.frames()
            .iter()
            .filter_map(|f| {
                let point = self.frames.get(&f.name)?.resolve()?;
                Some((f.name.clone(), point))
            })
            .collect()
    }

    /// Training settings for `task` from these choices.
    pub(super) fn training_settings(&self, task: &Task) -> TrainingSettings {
        let k = match self.k_mode {
            KMode::Auto => KChoice::Auto {
                criterion: self.criterion,
                k_max: self.k_max.max(1),
            },
            KMode::Fixed => KChoice::Fixed(self.fixed_k.max(1)),
        };
        TrainingSettings {
            k,
            leave_one_out: self.leave_one_out,
            k_cap: self.k_cap,
            ..TrainingSettings::for_task(task.clone())
        }
    }
}
