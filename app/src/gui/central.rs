//! The workstation's central area: the 3D view and the camera side by side, the plots' tabs
//! below them.

use nalgebra::Point3;

use super::Workstation;
use super::choices::PlotTab;
use super::replay_panel;
use super::robot_view::{DragHand, Overlay};
use crate::headset_bridge::HeadsetBridge;
use crate::workstation::Activity;

impl Workstation {
    pub(super) fn central(&mut self, ui: &mut egui::Ui) {
        let plots_height = (ui.available_height() * 0.38).max(160.0);
        egui::Panel::bottom("plots")
            .resizable(true)
            .default_size(plots_height)
            .show(ui, |ui| self.plots(ui));
        egui::CentralPanel::default().show(ui, |ui| {
            ui.columns(2, |columns| {
                self.robot_view(&mut columns[0]);
                self.camera_view(&mut columns[1]);
            });
        });
    }

    fn robot_view(&mut self, ui: &mut egui::Ui) {
        let Some(views) = &mut self.views else {
            ui.label("The 3D view needs eframe's wgpu renderer.");
            return;
        };
        let targets = match &self.status.activity {
            Activity::Teleoperating(teleop) if self.replay.player.is_none() => teleop.targets,
            _ => [None, None],
        };
        let overlay = Overlay {
            targets,
            paths: self.reproduce.plots.paths(),
            workspace: self.choices.show_workspace.then_some(&self.workspace),
            hands: hands_at_targets(self.headset.as_ref(), targets),
            previews: match &self.status.activity {
                Activity::Teleoperating(teleop) if self.replay.player.is_none() => teleop
                    .previews
                    .map(|p| p.map(|p| (p.joints, crate::theme::preview(&p)))),
                _ => [None; 2],
            },
        };
        let (state, world) = match &self.replay.player {
            Some(player) => (Some(player.state()), None),
            None => (self.status.state.as_ref(), self.world.as_ref()),
        };
        ui.weak(&self.drawn_from);
        let side = self.teleop.side as usize;
        let endpoint = self
            .status
            .state
            .as_ref()
            .map(|s| Point3::from(s.arm(self.teleop.side).endpoint_in_base.translation.vector));
        let hand = targets[side]
            .or(endpoint)
            .filter(|_| self.replay.player.is_none())
            .map(|at| DragHand {
                at,
                workspace: &self.workspace,
            });
        let moved = views.robot.show(
            ui,
            &views.render,
            &self.drawn,
            state,
            world,
            &overlay,
            hand.as_ref(),
        );
        if let Some(moved) = moved {
            self.session.drag_desk_hand(moved);
        }
    }

    fn camera_view(&mut self, ui: &mut egui::Ui) {
        let replay_cameras = self
            .replay
            .player
            .as_ref()
            .map(replay_panel::ReplayPlayer::cameras);
        let cameras: &dyn embody_robot::CameraSource =
            match (&replay_cameras, self.session.robot().cameras()) {
                (Some(recorded), _) => recorded,
                (None, Ok(live)) => live.as_ref(),
                (None, Err(_)) => {
                    ui.label("No camera: the robot offers none.");
                    return;
                }
            };
        let Some(views) = &mut self.views else {
            ui.label("The camera view needs eframe's wgpu renderer.");
            return;
        };
        let Some(view) = &mut views.camera else {
            ui.label("The camera view could not start.");
            return;
        };
        // A choice the robot does not offer (yet: a ROS master's image topics are listed a
        // moment after connecting) is kept while the first camera on offer is shown.
        let names = cameras.camera_names();
        let current = self
            .choices
            .camera
            .clone()
            .filter(|c| names.contains(c))
            .or_else(|| names.first().cloned());
        let Some(mut camera) = current else {
            ui.label("The robot offers no camera.");
            return;
        };
        egui::ComboBox::from_label("Camera")
            .selected_text(&camera)
            .show_ui(ui, |ui| {
                for name in &names {
                    if ui
                        .selectable_value(&mut camera, name.clone(), name)
                        .clicked()
                    {
                        self.choices.camera = Some(name.clone());
                    }
                }
            });
        cameras.choose_camera(&camera);
        let (pan, live) = match &self.replay.player {
            Some(player) => (player.state().head.pan, false),
            None => (self.status.state.as_ref().map_or(0.0, |s| s.head.pan), true),
        };
        for sample in view.show(ui, &views.render, cameras, &camera, pan, live) {
            self.session.latency_measured(sample);
        }
    }

    fn plots(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            for (tab, name) in [
                (PlotTab::Teleop, "Teleop plots"),
                (PlotTab::Demonstrations, "Demonstration plots"),
                (PlotTab::Learning, "Learning plots"),
                (PlotTab::Reproduction, "Reproduction plots"),
            ] {
                ui.selectable_value(&mut self.choices.plot_tab, tab, name);
            }
        });
        ui.separator();
        match self.choices.plot_tab {
            PlotTab::Teleop => match &self.replay.player {
                Some(player) => player.show_plots(ui),
                None => self.teleop.plots_ui(ui, &self.status),
            },
            PlotTab::Demonstrations => {
                let library = self.session.library();
                self.demos
                    .plots_ui(ui, &library, self.learning.aligned_curves());
            }
            PlotTab::Learning => self.learning.plots_ui(ui),
            PlotTab::Reproduction => self.reproduce.plots.show(ui),
        }
    }
}

/// Each tracked bare hand drawn at its arm's target, turned into the base frame and at its own
/// size around the palm, so the operator sees the hand the arm follows.
fn hands_at_targets(
    headset: Option<&HeadsetBridge>,
    targets: [Option<nalgebra::Point3<f64>>; 2],
) -> [Option<[nalgebra::Point3<f64>; embody_xr::HAND_JOINTS]>; 2] {
    let Some(headset) = headset else {
        return [None; 2];
    };
    let hands = headset.status().hands;
    let base_from_stage = embody_robot::base_from_stage();
    std::array::from_fn(|i| {
        let (hand, target) = (hands[i]?, targets[i]?);
        let palm = hand.joints[0];
        Some(hand.joints.map(|j| target + base_from_stage * (j - palm)))
    })
}
