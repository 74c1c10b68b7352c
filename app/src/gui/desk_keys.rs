//! The desk operator's keys: which key is which controller button, and what they hold down now
//! for the session's desk operator ([`DeskInput`]).

use embody_robot::Side;

use crate::workstation::DeskInput;

/// Keys of the virtual controller; the mapping turns their presses into toggles.
pub(super) const GRIP_KEY: egui::Key = egui::Key::G;
pub(super) const TOUCHPAD_KEY: egui::Key = egui::Key::T;
pub(super) const TRIGGER_KEY: egui::Key = egui::Key::Space;
pub(super) const MENU_KEY: egui::Key = egui::Key::M;
pub(super) const HEAD_LEFT_KEY: egui::Key = egui::Key::Q;
pub(super) const HEAD_RIGHT_KEY: egui::Key = egui::Key::E;

/// What the keys hold down now (held = pressed), acting on the `side` arm.
pub(super) fn read(input: &egui::InputState, side: Side) -> DeskInput {
    let down = |key| input.key_down(key);
    DeskInput {
        side,
        grip: down(GRIP_KEY),
        trigger: down(TRIGGER_KEY),
        touchpad: down(TOUCHPAD_KEY),
        menu: down(MENU_KEY),
        head_turn: f64::from(u8::from(down(HEAD_LEFT_KEY)))
            - f64::from(u8::from(down(HEAD_RIGHT_KEY))),
    }
}
