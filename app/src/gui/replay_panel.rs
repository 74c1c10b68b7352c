//! Replay: a recording (MCAP) played back in the 3D view, the camera view and the plots, with a
//! timeline to scrub, play, pause and step.

use embody_robot::{CameraFrame, CameraSource, Replay, RobotState, Side};

use super::{Workstation, show_notice};

/// Points per curve in the replay plots.
const CURVE_POINTS: usize = 600;

/// An open recording and where in it the panels are.
pub(super) struct ReplayPlayer {
    replay: Replay,
    /// Seconds from the recording's start.
    t: f64,
    playing: bool,
    /// Per arm (left, right) and axis the endpoint over the whole recording, then the head pan.
    endpoint: [[Vec<[f64; 2]>; 3]; 2],
    head: Vec<[f64; 2]>,
}

impl ReplayPlayer {
    fn new(replay: Replay) -> Self {
        let states = replay.states();
        let stride = states.len().div_ceil(CURVE_POINTS).max(1);
        let curve = |f: &dyn Fn(&RobotState) -> f64| -> Vec<[f64; 2]> {
            states
                .iter()
                .step_by(stride)
                .map(|(t, s)| [*t, f(s)])
                .collect()
        };
        let endpoint = Side::BOTH.map(|side| {
            std::array::from_fn(|axis| {
                curve(&|s| s.arm(side).endpoint_in_base.translation.vector[axis])
            })
        });
        let head = curve(&|s| s.head.pan);
        Self {
            replay,
            t: 0.0,
            playing: false,
            endpoint,
            head,
        }
    }

    /// The recorded state now.
    pub(super) fn state(&self) -> &RobotState {
        self.replay.state_at(self.t)
    }

    /// The recorded cameras, at the replay's time.
    pub(super) fn cameras(&self) -> ReplayCameras<'_> {
        ReplayCameras {
            replay: &self.replay,
            t: self.t,
        }
    }

    /// Moves on by `dt` seconds while playing; stops at the end.
    pub(super) fn advance(&mut self, dt: f64) {
        if self.playing {
            self.t += dt;
            if self.t >= self.replay.duration_secs() {
                self.t = self.replay.duration_secs();
                self.playing = false;
            }
        }
    }

    /// To the next (`forward`) or previous recorded state.
    fn step(&mut self, forward: bool) {
        self.playing = false;
        let states = self.replay.states();
        let i = states.partition_point(|(t, _)| *t <= self.t);
        let next = if forward { i } else { i.saturating_sub(2) };
        if let Some((t, _)) = states.get(next.min(states.len() - 1)) {
            self.t = *t;
        }
    }

    pub(super) fn show_plots(&self, ui: &mut egui::Ui) {
        ui.columns(4, |columns| {
            for (axis, name) in ["x", "y", "z"].iter().enumerate() {
                let ui = &mut columns[axis];
                ui.label(format!("Recorded endpoint {name}, m"));
                egui_plot::Plot::new(format!("replay {name}"))
                    .legend(egui_plot::Legend::default())
                    .x_axis_label("s")
                    .show(ui, |plot| {
                        for side in Side::BOTH {
                            plot.line(egui_plot::Line::new(
                                format!("{side:?} arm").to_lowercase(),
                                self.endpoint[side as usize][axis].clone(),
                            ));
                        }
                        plot.vline(egui_plot::VLine::new("now", self.t));
                    });
            }
            let ui = &mut columns[3];
            ui.label("Recorded head pan, rad");
            egui_plot::Plot::new("replay head")
                .x_axis_label("s")
                .show(ui, |plot| {
                    plot.line(egui_plot::Line::new("head pan", self.head.clone()));
                    plot.vline(egui_plot::VLine::new("now", self.t));
                });
        });
    }
}

/// A recording's cameras seen at one instant, as the camera view reads a live robot's.
pub(super) struct ReplayCameras<'a> {
    replay: &'a Replay,
    t: f64,
}

impl CameraSource for ReplayCameras<'_> {
    fn camera_names(&self) -> Vec<String> {
        self.replay.camera_names()
    }

    fn latest_frame(&self, camera: &str) -> Option<CameraFrame> {
        self.replay.frame_at(camera, self.t).cloned()
    }
}

impl Workstation {
    pub(super) fn replay_section(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            let label = ui.label("Recording");
            ui.text_edit_singleline(&mut self.replay_file)
                .labelled_by(label.id);
            if ui.button("Open recording").clicked() {
                let path = std::path::PathBuf::from(self.replay_file.trim());
                self.open_replay(&path);
            }
        });
        show_notice(ui, &self.notices.replay);
        let Some(player) = &mut self.replay else {
            ui.label("Open a recording (MCAP) to play it back in the views and plots.");
            return;
        };
        let duration = player.replay.duration_secs();
        ui.add(
            egui::Slider::new(&mut player.t, 0.0..=duration)
                .text("s")
                .fixed_decimals(2),
        );
        let mut close = false;
        ui.horizontal(|ui| {
            if ui.button("Step back").clicked() {
                player.step(false);
            }
            let play = if player.playing { "Pause" } else { "Play" };
            if ui.button(play).clicked() {
                if !player.playing && player.t >= duration {
                    player.t = 0.0;
                }
                player.playing = !player.playing;
            }
            if ui.button("Step forward").clicked() {
                player.step(true);
            }
            close = ui.button("Close recording").clicked();
        });
        if close {
            self.replay = None;
        }
    }

    /// Opens `path` for replay; an error is shown in the replay section.
    pub(super) fn open_replay(&mut self, path: &std::path::Path) {
        self.replay_file = path.display().to_string();
        match Replay::open(path, self.session.baxter()) {
            Ok(replay) => {
                let skipped = if replay.undecoded > 0 {
                    format!(
                        "; {} messages did not decode and are left out",
                        replay.undecoded
                    )
                } else {
                    String::new()
                };
                self.notices.replay = Some(Ok(format!(
                    "{}: {:.1} s, {} states, cameras: {}{skipped}",
                    path.display(),
                    replay.duration_secs(),
                    replay.states().len(),
                    replay.camera_names().join(", ")
                )));
                self.replay = Some(ReplayPlayer::new(replay));
            }
            Err(e) => self.notices.replay = Some(Err(e.to_string())),
        }
    }
}
