//! Replay: a recording (MCAP) played back in the 3D view, the camera view and the teleop plots
//! (the commands and the operator's input against the robot), with a timeline to scrub, play,
//! pause and step.

use embody_robot::{Baxter, CameraFrame, CameraSource, Replay, RobotState};

use super::teleop_panel::TeleopPlots;
use super::{Workstation, show_notice};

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
        self.plots.show(ui, Some(self.t));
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
                    "{}: {:.1} s, {} states, {} operator frames, {} commands, cameras: \
                     {}{skipped}",
                    path.display(),
                    replay.duration_secs(),
                    replay.states().len(),
                    replay.operator().len(),
                    replay.commands().len(),
                    replay.camera_names().join(", ")
                )));
                self.replay = Some(ReplayPlayer::new(replay, self.session.baxter()));
            }
            Err(e) => self.notices.replay = Some(Err(e.to_string())),
        }
    }
}
