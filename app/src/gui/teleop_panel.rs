//! Teleoperation: start and stop, the desktop operator's arm and keys, the headset's input,
//! each arm's state (streaming, fixed orientation, IK reach, the preview, gripper), the latency
//! table, and the plots of input against the robot ([`TeleopPlots`]).

use embody_robot::{ArmPreview, ArmTeleopStatus, LatencyStage, Reach, Side};
use embody_xr::{HandConfig, InputChoice};

use super::desk_keys::{
    self, GRIP_KEY, HEAD_LEFT_KEY, HEAD_RIGHT_KEY, MENU_KEY, TOUCHPAD_KEY, TRIGGER_KEY,
};
use super::headset_controls::{hand_filter_ui, headset_status, operator_input_ui};
use super::latency_table::latency_ui;
use super::teleop_plots::TeleopPlots;
use super::{Notice, PanelCx, show_notice};
use crate::headset_bridge::HeadsetBridge;
use crate::workstation::{Activity, Session, SessionStatus, TeleopLag};

/// Teleoperation: the desktop operator, the arms' state and the plots of input against robot.
pub(super) struct TeleopPanel {
    /// The arm the desk's drag and keys act on.
    pub(super) side: Side,
    /// What drives the arms from the headset.
    input: InputChoice,
    /// The bare hands' settings.
    hands: HandConfig,
    plots: TeleopPlots,
    pub(super) notice: Notice,
}

impl TeleopPanel {
    pub(super) fn new() -> Self {
        Self {
            side: Side::Right,
            input: InputChoice::default(),
            hands: HandConfig::default(),
            plots: TeleopPlots::default(),
            notice: None,
        }
    }

    /// Lets the session's desk operator drive while the desk does, with the keys held now (the
    /// session makes its frames at the command loop's rate), and samples the plots.
    pub(super) fn logic(
        &mut self,
        ui: &egui::Ui,
        session: &Session,
        status: &SessionStatus,
        desktop_drives: bool,
    ) {
        session.drive_from_desk(desktop_drives);
        let input = if ui.ctx().egui_wants_keyboard_input() {
            crate::workstation::DeskInput {
                side: self.side,
                ..Default::default()
            }
        } else {
            ui.input(|i| desk_keys::read(i, self.side))
        };
        session.desk_input(input);
        self.plots.sample(status);
    }

    pub(super) fn plots_ui(&self, ui: &mut egui::Ui, status: &SessionStatus) {
        let lag = matches!(status.activity, Activity::Teleoperating(_)).then(|| {
            let median = |stage| status.latency.stage(stage).map(|f| f.median_secs);
            TeleopLag {
                arms: [median(LatencyStage::CommandToState); 2],
                head: median(LatencyStage::HeadCommandToState),
            }
        });
        self.plots.show(ui, None, lag);
    }

    pub(super) fn ui(
        &mut self,
        ui: &mut egui::Ui,
        cx: &mut PanelCx<'_>,
        headset: Option<&HeadsetBridge>,
    ) {
        let teleop = match &cx.status.activity {
            Activity::Teleoperating(teleop) => Some(*teleop),
            _ => None,
        };
        ui.horizontal(|ui| {
            if teleop.is_none() {
                let idle = !cx.session.is_busy();
                if ui
                    .add_enabled(idle, egui::Button::new("Teleoperate"))
                    .clicked()
                {
                    self.notice = cx.session.teleoperate().err().map(|e| Err(e.to_string()));
                }
            } else if ui.button("Stop teleoperation").clicked() {
                cx.session.stop();
            }
            ui.label("Desktop hand:");
            ui.selectable_value(&mut self.side, Side::Left, "left");
            ui.selectable_value(&mut self.side, Side::Right, "right");
        });
        show_notice(ui, &self.notice);
        if let Some(headset) = headset {
            let status = headset.status();
            headset_status(ui, &status);
            operator_input_ui(ui, &mut self.input, headset, &status);
            hand_filter_ui(ui, &mut self.hands, headset);
        }
        let key = |k: egui::Key| k.name();
        ui.label(format!(
            "Keys (held): {} grip (toggles streaming) · {} touchpad (gripper down) · {} trigger \
             (close) · {} menu · {}/{} head; in the 3D view Ctrl-drag moves the hand across, \
             Ctrl-Shift-drag up and down.",
            key(GRIP_KEY),
            key(TOUCHPAD_KEY),
            key(TRIGGER_KEY),
            key(MENU_KEY),
            key(HEAD_LEFT_KEY),
            key(HEAD_RIGHT_KEY),
        ));
        let Some(teleop) = teleop else {
            return;
        };
        egui::Grid::new("teleop arms").striped(true).show(ui, |ui| {
            for heading in ["arm", "streaming", "fixed", "IK", "preview", "gripper"] {
                ui.strong(heading);
            }
            ui.end_row();
            for side in Side::BOTH {
                let arm = teleop.arms[side as usize];
                ui.label(side.name());
                ui.label(if arm.streaming { "on" } else { "off" });
                ui.label(if arm.fixed_orientation {
                    "down"
                } else {
                    "free"
                });
                ui.label(reach_text(
                    &teleop.reach[side as usize],
                    arm.streaming,
                    arm.clamped_to_workspace,
                ));
                preview_ui(ui, teleop.previews[side as usize].as_ref(), &arm);
                let gripper = cx.status.state.as_ref().map(|s| s.arm(side).gripper);
                ui.label(gripper.map_or("-".to_owned(), |g| {
                    format!(
                        "{:.0}%{}",
                        g.position,
                        if g.gripping { " holding" } else { "" }
                    )
                }));
                ui.end_row();
            }
        });
        ui.label(format!("{:.0} commands/s", teleop.command_rate_hz));
        latency_ui(ui, &cx.status.latency);
    }
}

/// The IK column: how the streaming arm's target was met (clamped: pulled back into the
/// workspace first).
fn reach_text(reach: &Reach, streaming: bool, clamped: bool) -> String {
    let clamped = if clamped { " (clamped)" } else { "" };
    match reach {
        Reach::NoTarget if streaming => format!("holding: no fresh target{clamped}"),
        Reach::NoTarget => "-".to_owned(),
        Reach::Reached {
            position_error_m, ..
        } => format!("reached, {:.1} mm{clamped}", position_error_m * 1000.0),
        Reach::Unreachable {
            position_error_m, ..
        } => format!(
            "UNREACHABLE, {:.0} mm off{clamped}",
            position_error_m * 1000.0
        ),
        Reach::NonFinite => "not a number: holding".to_owned(),
    }
}

/// The preview column: where a grip press would start streaming from, and how the arm gets
/// there (the safety filter limits every joint to its velocity limit).
fn preview_ui(ui: &mut egui::Ui, preview: Option<&ArmPreview>, arm: &ArmTeleopStatus) {
    let Some(preview) = preview else {
        ui.label(if arm.streaming { "-" } else { "no hand" });
        return;
    };
    let travel = format!(
        "moves there in {:.1} s at the safety filter's speed",
        preview.travel_secs
    );
    match preview.reach {
        Reach::Unreachable {
            position_error_m, ..
        } => {
            let refused = if arm.engage_refused {
                " (grip refused)"
            } else {
                ""
            };
            ui.colored_label(
                ui.visuals().error_fg_color,
                format!(
                    "OUT OF REACH, {:.0} mm off: the grip will not stream{refused}",
                    position_error_m * 1000.0
                ),
            );
        }
        _ if preview.target.outside_workspace => {
            ui.colored_label(
                ui.visuals().warn_fg_color,
                format!("hand outside the workspace: starts on its edge; {travel}"),
            );
        }
        _ => {
            ui.label(format!("grip streams from the preview; {travel}"));
        }
    }
}
