//! The robot's assembly state as Baxter keeps it: enabled, stopped, and what `set_super_enable`,
//! `set_super_reset` and `set_super_stop` do to it, as the SDK's `RobotEnable` expects.

use crate::ros::msg::baxter_core_msgs::AssemblyState;

/// Enabled or not, stopped (e-stopped) or not. The simulated robot starts enabled, as
/// `embody sim` always has, so that a client that never enables it still drives it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Assembly {
    enabled: bool,
    stopped: bool,
}

impl Default for Assembly {
    fn default() -> Self {
        Self {
            enabled: true,
            stopped: false,
        }
    }
}

/// Why an enable request was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub(super) enum EnableRefused {
    /// Baxter stays disabled while stopped, until `set_super_reset`.
    #[error("set_super_enable: the robot is stopped; reset it (robot/set_super_reset) first")]
    Stopped,
}

impl Assembly {
    /// Whether the arms and head take commands.
    pub(super) fn is_enabled(self) -> bool {
        self.enabled
    }

    /// `set_super_enable`: enable (true) or disable (false).
    pub(super) fn set_enabled(&mut self, enable: bool) -> Result<(), EnableRefused> {
        if enable && self.stopped {
            return Err(EnableRefused::Stopped);
        }
        self.enabled = enable;
        Ok(())
    }

    /// `set_super_reset`: clears the stop and leaves the robot disabled, as Baxter does.
    pub(super) fn reset(&mut self) {
        self.stopped = false;
        self.enabled = false;
    }

    /// `set_super_stop`: a software e-stop; disabled until reset.
    pub(super) fn stop(&mut self) {
        self.stopped = true;
        self.enabled = false;
    }

    /// `/robot/state`. A software stop has no button behind it: Baxter reports the button and
    /// the source as unknown then.
    pub(super) fn msg(self) -> AssemblyState {
        let (estop_button, estop_source) = if self.stopped {
            (
                AssemblyState::ESTOP_BUTTON_UNKNOWN,
                AssemblyState::ESTOP_SOURCE_UNKNOWN,
            )
        } else {
            (
                AssemblyState::ESTOP_BUTTON_UNPRESSED,
                AssemblyState::ESTOP_SOURCE_NONE,
            )
        };
        AssemblyState {
            ready: self.enabled && !self.stopped,
            enabled: self.enabled,
            stopped: self.stopped,
            error: false,
            estop_button,
            estop_source,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stop_disables_until_reset_and_reset_leaves_it_disabled() {
        let mut assembly = Assembly::default();
        assert!(assembly.msg().enabled && assembly.msg().ready);
        assembly.stop();
        let state = assembly.msg();
        assert!(state.stopped && !state.enabled && !state.ready);
        assert_eq!(assembly.set_enabled(true), Err(EnableRefused::Stopped));
        assembly.reset();
        let state = assembly.msg();
        assert!(!state.stopped && !state.enabled);
        assert_eq!((state.estop_button, state.estop_source), (0, 0));
        assert_eq!(assembly.set_enabled(true), Ok(()));
        assert!(assembly.is_enabled());
        assert_eq!(assembly.set_enabled(false), Ok(()));
        assert!(!assembly.msg().ready);
    }
}
