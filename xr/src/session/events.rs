//! The runtime's events: session state changes drive the lifecycle (begin, end, tear down),
//! and an instance loss ends the session.

use super::{VIEW_CONFIGURATION, XrSession};
use crate::error::{XrError, runtime};
use crate::frame::SessionEnd;
use crate::lifecycle::{LifecycleStep, SessionState};

impl XrSession {
    pub(super) fn poll_events(&mut self) -> Result<Option<SessionEnd>, XrError> {
        let instance = self.runtime.instance.clone();
        while let Some(event) = instance
            .poll_event(&mut self.events)
            .map_err(runtime("xrPollEvent"))?
        {
            match event {
                openxr::Event::SessionStateChanged(change) => {
                    let Some(state) = SessionState::from_xr(change.state()) else {
                        tracing::debug!(state = ?change.state(), "unknown session state");
                        continue;
                    };
                    tracing::debug!(?state, "session state");
                    match self.lifecycle.on_state(state) {
                        LifecycleStep::Continue => {}
                        LifecycleStep::Begin => {
                            self.session
                                .begin(VIEW_CONFIGURATION)
                                .map_err(runtime("xrBeginSession"))?;
                            self.lifecycle.began();
                        }
                        LifecycleStep::End => {
                            self.session.end().map_err(runtime("xrEndSession"))?;
                            self.lifecycle.ended();
                        }
                        LifecycleStep::TearDownAndRetry => {
                            return Ok(Some(SessionEnd::LossPending));
                        }
                        LifecycleStep::Exit => return Ok(Some(SessionEnd::Exiting)),
                    }
                }
                openxr::Event::InstanceLossPending(_) => {
                    return Ok(Some(SessionEnd::InstanceLossPending));
                }
                openxr::Event::EventsLost(lost) => {
                    tracing::warn!(lost = lost.lost_event_count(), "OpenXR events lost");
                }
                _ => {}
            }
        }
        Ok(None)
    }
}
