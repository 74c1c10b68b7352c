//! The headset's part of the teleop panel: its session, what drives the arms (controllers,
//! bare hands, or controllers while they are held) and the bare hand's filter.

use embody_xr::{ArmInput, HandConfig, InputChoice, SessionState};

use crate::headset_bridge::{BridgeStatus, HeadsetBridge};

pub(super) fn headset_status(ui: &mut egui::Ui, status: &BridgeStatus) {
    let headset = &status.headset;
    let runtime = headset
        .runtime
        .as_ref()
        .map_or("no runtime".to_owned(), |r| {
            format!("{} {} ({})", r.name, r.version, r.system_name)
        });
    ui.label(format!(
        "Headset: {runtime}; {}; {} frames; controllers {}",
        headset_state_words(headset.state),
        headset.frames,
        if headset.controllers_located {
            "located"
        } else {
            "not located"
        }
    ));
    if headset.exited {
        ui.colored_label(
            ui.visuals().warn_fg_color,
            "The headset session ended: the desktop operator drives.",
        );
    }
    for error in [&headset.last_error, &status.camera_error]
        .into_iter()
        .flatten()
    {
        ui.colored_label(ui.visuals().error_fg_color, error);
    }
}

/// The operator's choice of what drives the arms from the headset, and what does now.
pub(super) fn operator_input_ui(
    ui: &mut egui::Ui,
    input: &mut InputChoice,
    headset: &HeadsetBridge,
    status: &BridgeStatus,
) {
    ui.horizontal(|ui| {
        ui.label("Headset input:");
        let before = *input;
        ui.selectable_value(input, InputChoice::Auto, "controllers, else hands");
        ui.selectable_value(input, InputChoice::Controllers, "controllers");
        ui.selectable_value(input, InputChoice::Hands, "hands");
        if *input != before {
            headset.set_input(*input);
        }
    });
    let name = |d: Option<ArmInput>| match d {
        Some(ArmInput::Controller) => "controller",
        Some(ArmInput::Hand) => "hand",
        None => "nothing",
    };
    let [left, right] = status.headset.driving;
    ui.label(format!(
        "Driving: left arm {}, right arm {}; hand tracking {}",
        name(left),
        name(right),
        if status.headset.hand_tracking {
            "offered"
        } else {
            "not offered by the runtime"
        }
    ));
}

/// The bare hand's filter: smoothing at rest against lag in motion.
pub(super) fn hand_filter_ui(ui: &mut egui::Ui, hands: &mut HandConfig, headset: &HeadsetBridge) {
    ui.horizontal(|ui| {
        ui.label("Hand filter:");
        let filter = &mut hands.filter;
        let cutoff = ui.add(
            egui::DragValue::new(&mut filter.min_cutoff_hz)
                .range(0.05..=30.0)
                .speed(0.05)
                .prefix("cutoff at rest ")
                .suffix(" Hz"),
        );
        let beta = ui.add(
            egui::DragValue::new(&mut filter.beta)
                .range(0.0..=20.0)
                .speed(0.05)
                .prefix("speed coefficient "),
        );
        if cutoff.changed() || beta.changed() {
            headset.set_hand_config(*hands);
        }
    });
}

/// The headset session's state in words.
fn headset_state_words(state: Option<SessionState>) -> &'static str {
    match state {
        None => "no session",
        Some(SessionState::Unknown) => "starting",
        Some(SessionState::Idle) => "idle",
        Some(SessionState::Ready) => "ready",
        Some(SessionState::Synchronized) => "synchronised, not shown yet",
        Some(SessionState::Visible) => "shown, input elsewhere",
        Some(SessionState::Focused) => "shown and focused",
        Some(SessionState::Stopping) => "stopping",
        Some(SessionState::LossPending) => "lost: retrying",
        Some(SessionState::Exiting) => "exiting",
    }
}
