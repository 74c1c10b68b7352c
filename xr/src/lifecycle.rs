//! The session lifecycle as a pure state machine: which call each state change asks for. The
//! session applies it to the runtime; tests drive it through every path without one.

/// An OpenXR session state, in the order a session normally moves through them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "SCREAMING_SNAKE_CASE")]
pub enum SessionState {
    /// No session yet, or the runtime has not said anything.
    Unknown,
    /// Created, not ready to begin.
    Idle,
    /// The runtime wants `xrBeginSession`.
    Ready,
    /// Frames are synchronised with the compositor; nothing is shown yet.
    Synchronized,
    /// Frames are shown.
    Visible,
    /// Frames are shown and input is ours.
    Focused,
    /// The runtime wants `xrEndSession`.
    Stopping,
    /// The session is going away (headset unplugged): tear down, retry later.
    LossPending,
    /// The runtime (or the user) wants the app to leave XR.
    Exiting,
}

impl SessionState {
    /// From the runtime's state; `None` for a state this crate does not know.
    pub(crate) fn from_xr(state: openxr::SessionState) -> Option<Self> {
        use openxr::SessionState as S;
        Some(match state {
            S::IDLE => Self::Idle,
            S::READY => Self::Ready,
            S::SYNCHRONIZED => Self::Synchronized,
            S::VISIBLE => Self::Visible,
            S::FOCUSED => Self::Focused,
            S::STOPPING => Self::Stopping,
            S::LOSS_PENDING => Self::LossPending,
            S::EXITING => Self::Exiting,
            _ => return None,
        })
    }

    /// The state's name as OpenXR spells it without its prefix: `FOCUSED`, `LOSS_PENDING`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Unknown => "UNKNOWN",
            Self::Idle => "IDLE",
            Self::Ready => "READY",
            Self::Synchronized => "SYNCHRONIZED",
            Self::Visible => "VISIBLE",
            Self::Focused => "FOCUSED",
            Self::Stopping => "STOPPING",
            Self::LossPending => "LOSS_PENDING",
            Self::Exiting => "EXITING",
        }
    }

    /// How far along the way to FOCUSED this state is (`None` for the ways out).
    fn progress(self) -> Option<u8> {
        match self {
            Self::Unknown => Some(0),
            Self::Idle => Some(1),
            Self::Ready => Some(2),
            Self::Synchronized => Some(3),
            Self::Visible => Some(4),
            Self::Focused => Some(5),
            Self::Stopping | Self::LossPending | Self::Exiting => None,
        }
    }

    /// The further of two states on the way to FOCUSED.
    pub fn furthest(self, other: Self) -> Self {
        match (self.progress(), other.progress()) {
            (Some(a), Some(b)) if b > a => other,
            (None, Some(_)) => other,
            _ => self,
        }
    }
}

/// What the session must do after a state change.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum LifecycleStep {
    /// Nothing.
    Continue,
    /// Call `xrBeginSession`.
    Begin,
    /// Call `xrEndSession`.
    End,
    /// Destroy the session and instance; try again later.
    TearDownAndRetry,
    /// Destroy the session and instance; the runtime asked the app to leave XR.
    Exit,
}

/// The session's state as the runtime last told it, whether frames run, and the furthest state
/// reached.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Lifecycle {
    state: SessionState,
    running: bool,
    furthest: SessionState,
}

impl Default for Lifecycle {
    fn default() -> Self {
        Self {
            state: SessionState::Unknown,
            running: false,
            furthest: SessionState::Unknown,
        }
    }
}

impl Lifecycle {
    /// Takes a state change and says what to do.
    pub(crate) fn on_state(&mut self, state: SessionState) -> LifecycleStep {
        self.state = state;
        self.furthest = self.furthest.furthest(state);
        match state {
            SessionState::Ready if !self.running => LifecycleStep::Begin,
            SessionState::Stopping if self.running => LifecycleStep::End,
            SessionState::LossPending => LifecycleStep::TearDownAndRetry,
            SessionState::Exiting => LifecycleStep::Exit,
            _ => LifecycleStep::Continue,
        }
    }

    /// `xrBeginSession` succeeded: frames run from now.
    pub(crate) fn began(&mut self) {
        self.running = true;
    }

    /// `xrEndSession` succeeded: no more frames.
    pub(crate) fn ended(&mut self) {
        self.running = false;
    }

    /// Frames must be waited, begun and ended (between begin and end session).
    pub(crate) fn running(&self) -> bool {
        self.running
    }

    /// Input is ours only while FOCUSED.
    pub(crate) fn focused(&self) -> bool {
        self.state == SessionState::Focused
    }

    /// The state the runtime last reported.
    pub(crate) fn state(&self) -> SessionState {
        self.state
    }

    /// The furthest state on the way to FOCUSED.
    pub(crate) fn furthest(&self) -> SessionState {
        self.furthest
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use SessionState as S;

    #[test]
    fn a_normal_session_begins_runs_and_ends() {
        let mut life = Lifecycle::default();
        assert_eq!(life.on_state(S::Idle), LifecycleStep::Continue);
        assert_eq!(life.on_state(S::Ready), LifecycleStep::Begin);
        assert!(!life.running(), "running only once begin succeeded");
        life.began();
        for s in [S::Synchronized, S::Visible, S::Focused] {
            assert_eq!(life.on_state(s), LifecycleStep::Continue);
        }
        assert!(life.focused() && life.running());
        life.on_state(S::Visible);
        assert!(!life.focused(), "input only while focused");
        life.on_state(S::Synchronized);
        assert_eq!(life.on_state(S::Stopping), LifecycleStep::End);
        life.ended();
        assert_eq!(life.on_state(S::Idle), LifecycleStep::Continue);
        assert_eq!(life.on_state(S::Exiting), LifecycleStep::Exit);
        assert_eq!(life.furthest(), S::Focused);
        assert_eq!(life.state(), S::Exiting);
    }

    #[test]
    fn loss_pending_tears_down_and_ready_again_begins_again() {
        let mut life = Lifecycle::default();
        life.on_state(S::Ready);
        life.began();
        life.on_state(S::Synchronized);
        assert_eq!(
            life.on_state(S::LossPending),
            LifecycleStep::TearDownAndRetry
        );
        assert_eq!(life.furthest(), S::Synchronized);
        // A READY while running (never sent by a correct runtime) does not begin twice.
        assert_eq!(life.on_state(S::Ready), LifecycleStep::Continue);
    }

    #[test]
    fn furthest_ignores_the_ways_out() {
        assert_eq!(S::Visible.furthest(S::Exiting), S::Visible);
        assert_eq!(S::Exiting.furthest(S::Idle), S::Idle);
        assert_eq!(S::Ready.furthest(S::Focused), S::Focused);
        // The JSON and the text say the same.
        for s in [S::Unknown, S::Focused, S::LossPending] {
            assert_eq!(serde_json::to_value(s).unwrap(), s.name());
        }
    }
}
