//! Baxter's digital I/O as the SDK's `DigitalIO` and `Navigator` see it: the cuffs' and arm
//! buttons' inputs (nobody presses them in the simulator: they read unpressed), the navigators'
//! lights as outputs that `/robot/digital_io/command` switches, and each navigator's state.

use std::collections::BTreeMap;

use crate::ros::msg::baxter_core_msgs::{DigitalIOState, DigitalOutputCommand, NavigatorState};

/// Where Baxter has navigators (the SDK's `Navigator` locations).
pub(super) const NAVIGATORS: [&str; 4] = ["left", "right", "torso_left", "torso_right"];

/// Each arm's inputs: the cuff's squeeze sensor and its two buttons, the shoulder button.
const ARM_INPUTS: [&str; 4] = [
    "lower_cuff",
    "lower_button",
    "upper_button",
    "shoulder_button",
];

/// The digital components: inputs, and the lights with their state.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) struct DigitalIo {
    inputs: Vec<String>,
    lights: BTreeMap<String, bool>,
}

/// Why a digital output command was refused.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub(super) enum OutputRefused {
    /// No component of that name.
    #[error("no digital component {0:?}")]
    Unknown(String),
    /// An input (Baxter refuses to set those too).
    #[error("{0} is an input, not an output")]
    Input(String),
}

impl Default for DigitalIo {
    fn default() -> Self {
        let inputs = ["left", "right"]
            .iter()
            .flat_map(|side| ARM_INPUTS.map(|input| format!("{side}_{input}")))
            .collect();
        let lights = NAVIGATORS
            .iter()
            .flat_map(|at| ["inner", "outer"].map(|light| (format!("{at}_{light}_light"), false)))
            .collect();
        Self { inputs, lights }
    }
}

impl DigitalIo {
    /// Every component's name.
    pub(super) fn names(&self) -> Vec<String> {
        self.inputs
            .iter()
            .chain(self.lights.keys())
            .cloned()
            .collect()
    }

    /// `/robot/digital_io/command`.
    pub(super) fn command(&mut self, msg: &DigitalOutputCommand) -> Result<(), OutputRefused> {
        if self.inputs.contains(&msg.name) {
            return Err(OutputRefused::Input(msg.name.clone()));
        }
        let light = self
            .lights
            .get_mut(&msg.name)
            .ok_or_else(|| OutputRefused::Unknown(msg.name.clone()))?;
        *light = msg.value;
        Ok(())
    }

    /// `/robot/digital_io/<name>/state`; `None` for a name that is not a component.
    pub(super) fn state_msg(&self, name: &str) -> Option<DigitalIOState> {
        let (on, input) = match self.lights.get(name) {
            Some(on) => (*on, false),
            None if self.inputs.iter().any(|i| i == name) => (false, true),
            None => return None,
        };
        Some(DigitalIOState {
            state: if on {
                DigitalIOState::ON
            } else {
                DigitalIOState::OFF
            },
            isInputOnly: input,
        })
    }

    /// `/robot/navigators/<at>_navigator/state`: buttons in the SDK's order (the wheel's press,
    /// above it, below it), none pressed, the wheel at 0, and its two lights.
    pub(super) fn navigator_msg(&self, at: &str) -> NavigatorState {
        let light = |which: &str| {
            self.lights
                .get(&format!("{at}_{which}_light"))
                .copied()
                .unwrap_or(false)
        };
        NavigatorState {
            button_names: ["wheel", "above_wheel", "below_wheel"]
                .map(str::to_owned)
                .to_vec(),
            buttons: vec![false; 3],
            wheel: 0,
            light_names: vec!["inner".to_owned(), "outer".to_owned()],
            lights: vec![light("inner"), light("outer")],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lights_switch_inputs_refuse_and_navigators_show_their_lights() {
        let mut io = DigitalIo::default();
        let command = |name: &str, value| DigitalOutputCommand {
            name: name.to_owned(),
            value,
        };
        assert_eq!(io.command(&command("torso_left_inner_light", true)), Ok(()));
        assert_eq!(io.state_msg("torso_left_inner_light").unwrap().state, 1);
        assert_eq!(io.navigator_msg("torso_left").lights, [true, false]);
        assert_eq!(
            io.command(&command("left_lower_cuff", true)),
            Err(OutputRefused::Input("left_lower_cuff".into()))
        );
        let cuff = io.state_msg("left_lower_cuff").unwrap();
        assert!(cuff.isInputOnly && cuff.state == 0);
        assert!(io.command(&command("laser", true)).is_err());
        assert_eq!(io.state_msg("laser"), None);
        assert_eq!(io.names().len(), 16);
    }
}
