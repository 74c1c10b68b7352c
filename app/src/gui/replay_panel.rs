//! Replay: a recording (MCAP) played back in the 3D view, the camera view and the teleop plots
//! (the commands and the operator's input against the robot), with a timeline to scrub, play,
//! pause and step.

use embody_robot::{Baxter, CameraFrame, CameraSource, Replay, RobotState};

use super::teleop_plots::TeleopPlots;
use super::{Notice, show_notice};

/// Replay: the recording open, its file name as typed, and what opening it said.
#[derive(Default)]
pub(super) struct ReplayPanel {
    pub(super) player: Option<ReplayPlayer>,
    file: String,
    notice: Notice,
}

/// An open recording and where in it the panels are.
pub(super) struct ReplayPlayer {
    replay: Replay,
    /// Seconds from the recording's start.
    t: f64,
    playing: bool,
    /// The teleop plots of the whole recording.
    plots: TeleopPlots,
}

impl ReplayPlayer {
    fn new(replay: Replay, baxter: &Baxter) -> Self {
        Self {
            plots: TeleopPlots::of_recording(&replay, baxter),
            replay,
            t: 0.0,
            playing: false,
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
        self.plots.show(ui, Some(self.t), None);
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

impl ReplayPanel {
    /// Plays on by the frame's time, and keeps frames coming while it plays.
    pub(super) fn logic(&mut self, ui: &egui::Ui) {
        if let Some(player) = &mut self.player {
            player.advance(f64::from(ui.input(|i| i.stable_dt)));
            if player.playing {
                ui.ctx().request_repaint();
            }
        }
    }

    pub(super) fn ui(&mut self, ui: &mut egui::Ui, baxter: &Baxter) {
        ui.horizontal(|ui| {
            let label = ui.label("Recording");
            ui.text_edit_singleline(&mut self.file)
                .labelled_by(label.id);
            if ui.button("Open recording").clicked() {
                let path = std::path::PathBuf::from(self.file.trim());
                self.open(&path, baxter);
            }
        });
        show_notice(ui, &self.notice);
        let Some(player) = &mut self.player else {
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
            self.player = None;
        }
    }

    /// Opens `path` for replay; an error is shown in the replay section.
    pub(super) fn open(&mut self, path: &std::path::Path, baxter: &Baxter) {
        self.file = path.display().to_string();
        match Replay::open(path, baxter) {
            Ok(replay) => {
                let skipped = if replay.undecoded > 0 {
                    format!(
                        "; {} messages did not decode and are left out",
                        replay.undecoded
                    )
                } else {
                    String::new()
                };
                self.notice = Some(Ok(format!(
                    "{}: {:.1} s, {} states, {} operator frames, {} commands, cameras: \
                     {}{skipped}",
                    path.display(),
                    replay.duration_secs(),
                    replay.states().len(),
                    replay.operator().len(),
                    replay.commands().len(),
                    replay.camera_names().join(", ")
                )));
                self.player = Some(ReplayPlayer::new(replay, baxter));
            }
            Err(e) => self.notice = Some(Err(e.to_string())),
        }
    }
}
