//! One ROS node's life: connect to the master (retrying with backoff), run a session of
//! publishers and subscribers, notice when the master goes, and start over when it returns.

use std::future::Future;
use std::sync::Arc;
use std::time::Duration;

use parking_lot::Mutex;
use roslibrust::ros1::{MasterClient, NodeHandle, RosMasterError};

use crate::Connection;

/// The master ROS 1 nodes talk to when nobody says otherwise.
pub const DEFAULT_MASTER_URI: &str = "http://localhost:11311";

/// Where the master is and what the node is called.
///
/// The node's own address comes from `ROS_IP` or `ROS_HOSTNAME` (else the host name), read by
/// roslibrust as every ROS 1 node does.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RosConfig {
    /// The master, `http://host:port`. Default: `ROS_MASTER_URI`, else `http://localhost:11311`.
    pub master_uri: String,
    /// The node's name, e.g. `/embody`.
    pub node_name: String,
}

impl RosConfig {
    /// `node_name` on the master named by `ROS_MASTER_URI` (or the default master).
    pub fn from_env(node_name: &str) -> Self {
        Self {
            master_uri: std::env::var("ROS_MASTER_URI")
                .unwrap_or_else(|_| DEFAULT_MASTER_URI.to_owned()),
            node_name: node_name.to_owned(),
        }
    }

    /// `node_name` on the master at `master_uri`.
    pub fn with_master(master_uri: &str, node_name: &str) -> Self {
        Self {
            master_uri: master_uri.to_owned(),
            node_name: node_name.to_owned(),
        }
    }
}

/// Shared view of a node's [`Connection`].
pub(crate) type ConnectionSlot = Arc<Mutex<Connection>>;

/// How often the master is asked whether it is still there.
const MASTER_POLL: Duration = Duration::from_millis(300);
/// How long one master request may take before the master counts as gone.
const MASTER_TIMEOUT: Duration = Duration::from_secs(1);
/// First and longest wait between connection attempts.
const BACKOFF_MIN: Duration = Duration::from_millis(200);
const BACKOFF_MAX: Duration = Duration::from_secs(3);

/// Connects as `config` and runs `session` on each connection, forever: when the master stops
/// answering or the session fails, the node is dropped and a new one registers once the master
/// answers again (a restarted master knows nothing of the old registrations).
pub(crate) async fn supervise<F, Fut>(config: RosConfig, connection: ConnectionSlot, mut session: F)
where
    F: FnMut(NodeHandle) -> Fut,
    Fut: Future<Output = Result<(), String>>,
{
    let mut backoff = BACKOFF_MIN;
    loop {
        let reason = match tokio::time::timeout(
            MASTER_TIMEOUT * 3,
            NodeHandle::new(&config.master_uri, &config.node_name),
        )
        .await
        {
            Ok(Ok(node)) => {
                backoff = BACKOFF_MIN;
                tracing::info!(master = %config.master_uri, node = %config.node_name, "connected to the ROS master");
                *connection.lock() = Connection::Connected;
                let reason = tokio::select! {
                    result = session(node.clone()) => match result {
                        Ok(()) => "the session ended".to_owned(),
                        Err(e) => e,
                    },
                    reason = master_gone(&node, &config) => reason,
                };
                // Unregistering from a master that is gone can only time out; do it off this task.
                tokio::task::spawn_blocking(move || drop(node));
                reason
            }
            Ok(Err(e)) => format!("ROS master at {} not reachable: {e}", config.master_uri),
            Err(_) => format!("ROS master at {} did not answer", config.master_uri),
        };
        let previous = std::mem::replace(
            &mut *connection.lock(),
            Connection::Down {
                reason: reason.clone(),
            },
        );
        match previous {
            Connection::Connected | Connection::Stale { .. } => {
                tracing::warn!(node = %config.node_name, "{reason}; holding, reconnecting");
            }
            Connection::Connecting => {
                tracing::warn!(node = %config.node_name, "{reason}; retrying with backoff");
            }
            Connection::Down { .. } => {
                tracing::debug!(node = %config.node_name, "{reason}; retrying in {backoff:?}");
            }
        }
        tokio::time::sleep(backoff).await;
        backoff = (backoff * 2).min(BACKOFF_MAX);
    }
}

/// Returns when the master stops answering, or answers without knowing this node (it was
/// restarted), once the node has registered.
async fn master_gone(node: &NodeHandle, config: &RosConfig) -> String {
    let client = match node.get_client_uri().await {
        Ok(uri) => MasterClient::new(&config.master_uri, uri, &config.node_name).await,
        Err(e) => return format!("the node's own server is gone: {e}"),
    };
    let client = match client {
        Ok(client) => client,
        Err(e) => return format!("the ROS master stopped answering: {e}"),
    };
    let mut registered = false;
    loop {
        tokio::time::sleep(MASTER_POLL).await;
        match tokio::time::timeout(MASTER_TIMEOUT, client.lookup_node(&config.node_name)).await {
            Ok(Ok(_)) => registered = true,
            Ok(Err(RosMasterError::MasterError(_))) if !registered => {}
            Ok(Err(RosMasterError::MasterError(e))) => {
                return format!("the ROS master was restarted ({e})");
            }
            Ok(Err(e)) => return format!("the ROS master stopped answering: {e}"),
            Err(_) => return "the ROS master stopped answering (timeout)".to_owned(),
        }
    }
}

/// A multi-threaded tokio runtime for one node, its threads named `thread_name`.
pub(crate) fn runtime(thread_name: &str) -> std::io::Result<tokio::runtime::Runtime> {
    tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .thread_name(thread_name)
        .enable_all()
        .build()
}
