//! Wakes the front end when the robot moves or its link changes, so that a still robot costs
//! no redraws. What the session's own threads change wakes it where they write.

use std::mem::discriminant;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use embody_robot::{LinkStatus, RobotState};

use super::SessionError;
use super::context::Ctx;

/// How often the robot's latest state is looked at: its own rate, 100 Hz.
const PERIOD: Duration = Duration::from_millis(10);
/// How often the link's figures are shown again while they change.
const LINK_PERIOD: Duration = Duration::from_secs(1);

/// The watching thread; stops on drop.
pub(super) struct Watch {
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl Watch {
    pub(super) fn start(ctx: &Arc<Ctx>) -> Result<Self, SessionError> {
        let stop = Arc::new(AtomicBool::new(false));
        let thread = {
            let (ctx, stop) = (Arc::clone(ctx), Arc::clone(&stop));
            std::thread::Builder::new()
                .name("embody-watch".to_owned())
                .spawn(move || watch(&ctx, &stop))
                .map_err(|e| SessionError::Connect(format!("starting the watch thread: {e}")))?
        };
        Ok(Self {
            stop,
            thread: Some(thread),
        })
    }
}

impl Drop for Watch {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(thread) = self.thread.take()
            && thread.join().is_err()
        {
            tracing::error!("the watch thread panicked");
        }
    }
}

fn watch(ctx: &Ctx, stop: &AtomicBool) {
    let mut shown_state: Option<RobotState> = None;
    let mut shown_link: Option<LinkStatus> = None;
    let mut link_shown_at = Instant::now();
    while !stop.load(Ordering::Relaxed) {
        std::thread::sleep(PERIOD);
        let state = ctx.robot.link().latest_state();
        let link = ctx.robot.status().link_status();
        let moved = match (&shown_state, &state) {
            (Some(was), Some(is)) => !same_pose(was, is),
            (was, is) => was.is_some() != is.is_some(),
        };
        // Up or down shows at once; the rates and a stale state's age, which change all the
        // time, once a second.
        let link_changed = shown_link.as_ref().is_none_or(|was| {
            discriminant(&was.connection) != discriminant(&link.connection)
                || (*was != link && link_shown_at.elapsed() >= LINK_PERIOD)
        });
        if link_changed {
            shown_link = Some(link);
            link_shown_at = Instant::now();
        }
        if moved {
            shown_state = state;
        }
        if moved || link_changed {
            ctx.board.changed();
        }
    }
}

/// Whether the robot stands where it stood: a state that differs only in its stamp (the robot
/// republishes at 100 Hz while still) draws the same.
fn same_pose(a: &RobotState, b: &RobotState) -> bool {
    RobotState {
        stamp_secs: b.stamp_secs,
        ..*a
    } == *b
}
