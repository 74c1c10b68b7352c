//! The session driver: the link's runtime, and one session on the master at a time (supervised:
//! retried with backoff, and set up again when a master answers after it was gone).

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use parking_lot::Mutex;
use tokio::task::JoinSet;

use super::cameras::{Cameras, follow_choice};
use super::outgoing::Outgoing;
use super::receiving::{Rates, Received, subscribe_state};
use super::streaming::{CommandPublishers, stream_loop};
use super::{RosLink, RosLinkConfig, Shared};
use crate::ros::session::{self, RosNode};
use crate::{Baxter, Connection, RobotState, StateFanout};

impl RosLink {
    /// Starts connecting as `config` says and returns at once; the link retries with backoff
    /// until the master answers ([`Self::connection`] tells).
    pub fn connect(config: RosLinkConfig) -> std::io::Result<Self> {
        let baxter = Baxter::embedded()
            .map_err(|e| std::io::Error::other(format!("Embody's Baxter description: {e}")))?;
        let runtime = session::runtime("embody-ros")?;
        let connection = Arc::new(Mutex::new(Connection::Connecting));
        let joint_states_dropped = Arc::new(AtomicU64::new(0));
        let shared = Arc::new(Shared {
            config: config.clone(),
            connection: Arc::clone(&connection),
            rates: Rates::default(),
            received: Mutex::new(Received::new(RobotState::at_rest(&baxter, 0.0))),
            cameras: Cameras::new(config.camera_topic.clone()),
            states: StateFanout::with_upstream(Arc::clone(&joint_states_dropped)),
            joint_states_dropped,
            outgoing: Mutex::new(Outgoing::default()),
            streaming: [AtomicBool::new(false), AtomicBool::new(false)],
            node: Mutex::new(None),
            ik_clients: Mutex::new([None, None]),
            wake: tokio::sync::Notify::new(),
        });
        let session_shared = Arc::clone(&shared);
        runtime.spawn(session::supervise(
            config.ros.clone(),
            Arc::clone(&connection),
            move |node| run_session(node, Arc::clone(&session_shared)),
        ));
        Ok(Self {
            shared,
            connection,
            runtime: Some(runtime),
        })
    }
}

/// One session on the master: subscribe to Baxter's state, advertise its commands, stream.
pub(super) async fn run_session(node: Arc<RosNode>, shared: Arc<Shared>) -> Result<(), String> {
    let mut tasks = JoinSet::new();
    let publishers = CommandPublishers::advertise(&node).await?;
    subscribe_state(&node, &shared, &mut tasks).await?;
    tasks.spawn(follow_choice(Arc::clone(&node), Arc::clone(&shared)));
    {
        let mut received = shared.received.lock();
        received.calibrate_requested_at = [None, None];
    }
    *shared.node.lock() = Some(node.handle().clone());
    let _ended = SessionEnd(Arc::clone(&shared));
    tasks.spawn(stream_loop(Arc::clone(&shared), publishers));
    let reason = tasks
        .join_next()
        .await
        .map(|done| done.unwrap_or_else(|e| format!("a ROS link task failed: {e}")))
        .unwrap_or_default();
    Err(reason)
}

/// However a session ends (it fails, or the master goes and it is dropped): nothing streams.
struct SessionEnd(Arc<Shared>);

impl Drop for SessionEnd {
    fn drop(&mut self) {
        let Self(shared) = self;
        *shared.node.lock() = None;
        *shared.ik_clients.lock() = [None, None];
        shared.outgoing.lock().arms = [None, None];
        for streaming in &shared.streaming {
            streaming.store(false, Ordering::Relaxed);
        }
    }
}
