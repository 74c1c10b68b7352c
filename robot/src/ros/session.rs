//! One ROS node's life: connect to the master (retrying with backoff), run a session of
//! publishers, subscribers and services, keep them through a master restart and register them
//! again with the new master.

use std::future::Future;
use std::sync::Arc;
use std::time::Duration;

use parking_lot::Mutex;
use roslibrust::ros1::{
    MasterClient, NodeHandle, Publisher, RosMasterError, ServiceServer, Subscriber,
};
use roslibrust::{RosMessageType, RosServiceType, ServiceFn};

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

/// What a node told the master, so that a restarted master can be told again.
#[derive(Debug, Default)]
struct Registrations {
    /// (topic, type).
    publishers: Vec<(String, String)>,
    /// (topic, type).
    subscribers: Vec<(String, String)>,
    /// (service, `rosrpc://` address).
    services: Vec<(String, String)>,
    /// (parameter, string value): a restarted master has lost them too.
    params: Vec<(String, String)>,
}

impl Registrations {
    fn is_empty(&self) -> bool {
        self.publishers.is_empty()
            && self.subscribers.is_empty()
            && self.services.is_empty()
            && self.params.is_empty()
    }
}

/// A node on the master: roslibrust's handle, and a record of its publishers, subscribers and
/// services. roslibrust 0.26 registers each once, when it is made, and never again; a restarted
/// master knows nothing of them. [`supervise`] keeps the node (its XML-RPC server, its TCPROS
/// servers and every established connection) and, as roscpp does, registers everything again
/// with the master's XML-RPC API under the node's own address.
pub(crate) struct RosNode {
    handle: NodeHandle,
    master: MasterClient,
    client_uri: String,
    name: String,
    registered: Mutex<Registrations>,
    http: reqwest::Client,
}

impl RosNode {
    async fn new(handle: NodeHandle, config: &RosConfig) -> Result<Self, String> {
        let client_uri = handle
            .get_client_uri()
            .await
            .map_err(|e| format!("the node's own server is gone: {e}"))?;
        let master = MasterClient::new(&config.master_uri, &client_uri, &config.node_name)
            .await
            .map_err(|e| format!("the ROS master stopped answering: {e}"))?;
        Ok(Self {
            handle,
            master,
            client_uri,
            name: config.node_name.clone(),
            registered: Mutex::new(Registrations::default()),
            http: reqwest::Client::new(),
        })
    }

    /// roslibrust's handle, for what needs no registration (service clients).
    pub(crate) fn handle(&self) -> &NodeHandle {
        &self.handle
    }

    /// Advertises `topic`, `queue` messages deep for each subscriber.
    pub(crate) async fn advertise<T: RosMessageType>(
        &self,
        topic: &str,
        queue: usize,
        latching: bool,
    ) -> Result<Publisher<T>, String> {
        let publisher = self
            .handle
            .advertise::<T>(topic, queue, latching)
            .await
            .map_err(|e| format!("advertising {topic}: {e}"))?;
        self.registered
            .lock()
            .publishers
            .push((topic.to_owned(), T::DESCRIPTION.ros_type_name.to_owned()));
        Ok(publisher)
    }

    /// Subscribes to `topic` with a queue of `queue` messages (the first subscription to a topic
    /// sets it for all).
    pub(crate) async fn subscribe<T: RosMessageType>(
        &self,
        topic: &str,
        queue: usize,
    ) -> Result<Subscriber<T>, String> {
        let subscriber = self
            .handle
            .subscribe::<T>(topic, queue)
            .await
            .map_err(|e| format!("subscribing to {topic}: {e}"))?;
        self.registered
            .lock()
            .subscribers
            .push((topic.to_owned(), T::DESCRIPTION.ros_type_name.to_owned()));
        Ok(subscriber)
    }

    /// Takes `topics` out of what is registered again after a master restart: their
    /// subscriptions were dropped (roslibrust unregisters a dropped subscriber itself).
    pub(crate) fn forget_subscriptions(&self, topics: &[&str]) {
        self.registered
            .lock()
            .subscribers
            .retain(|(topic, _)| !topics.contains(&topic.as_str()));
    }

    /// Every (topic, type) published on the master.
    pub(crate) async fn published_topics(&self) -> Result<Vec<(String, String)>, String> {
        self.master
            .get_published_topics("")
            .await
            .map_err(|e| format!("asking the master for its topics: {e}"))
    }

    /// Serves `service` with `server`.
    pub(crate) async fn advertise_service<T, F>(
        &self,
        service: &str,
        server: F,
    ) -> Result<ServiceServer, String>
    where
        T: RosServiceType,
        F: ServiceFn<T>,
    {
        let served = self
            .handle
            .advertise_service::<T, F>(service, server)
            .await
            .map_err(|e| format!("advertising {service}: {e}"))?;
        // roslibrust keeps the server's port to itself; the master just learnt it.
        let address = self
            .master
            .lookup_service(service)
            .await
            .map_err(|e| format!("looking up {service}: {e}"))?;
        self.registered
            .lock()
            .services
            .push((service.to_owned(), address));
        Ok(served)
    }

    /// Sets the string parameter `key` on the master (roslibrust 0.26 has no parameter API:
    /// the master's XML-RPC `setParam`, as rospy calls it).
    pub(crate) async fn set_param(&self, key: &str, value: &str) -> Result<(), String> {
        self.xmlrpc(
            self.master.get_master_uri(),
            "setParam",
            vec![key.to_owned().into(), value.to_owned().into()],
        )
        .await
        .map_err(|e| format!("setting the parameter {key}: {e}"))?;
        let mut registered = self.registered.lock();
        registered.params.retain(|(k, _)| k != key);
        registered.params.push((key.to_owned(), value.to_owned()));
        Ok(())
    }

    /// Registers every publisher, subscriber and service again, and sets the parameters
    /// again; how many.
    async fn register_again(&self) -> Result<usize, String> {
        let (publishers, subscribers, services, params) = {
            let registered = self.registered.lock();
            (
                registered.publishers.clone(),
                registered.subscribers.clone(),
                registered.services.clone(),
                registered.params.clone(),
            )
        };
        for (key, value) in &params {
            self.xmlrpc(
                self.master.get_master_uri(),
                "setParam",
                vec![key.clone().into(), value.clone().into()],
            )
            .await
            .map_err(|e| format!("setting the parameter {key} again: {e}"))?;
        }
        for (topic, kind) in &publishers {
            self.master
                .register_publisher(topic, kind)
                .await
                .map_err(|e| format!("registering the publisher of {topic}: {e}"))?;
        }
        for (topic, kind) in &subscribers {
            let sources = self
                .master
                .register_subscriber(topic, kind)
                .await
                .map_err(|e| format!("registering the subscriber to {topic}: {e}"))?;
            // The master tells subscribers of publishers that register later; of those already
            // there, only this answer does. roslibrust connects to them on a `publisherUpdate`,
            // so the node is sent one, as the master would (connections it has are kept).
            self.publisher_update(topic, sources).await?;
        }
        for (service, address) in &services {
            self.master
                .register_service(service, address)
                .await
                .map_err(|e| format!("registering the service {service}: {e}"))?;
        }
        Ok(publishers.len() + subscribers.len() + services.len() + params.len())
    }

    /// `publisherUpdate(caller, topic, publishers)` to this node's own XML-RPC server.
    async fn publisher_update(&self, topic: &str, publishers: Vec<String>) -> Result<(), String> {
        let publishers =
            serde_xmlrpc::Value::Array(publishers.into_iter().map(Into::into).collect());
        self.xmlrpc(
            &self.client_uri,
            "publisherUpdate",
            vec![topic.to_owned().into(), publishers],
        )
        .await
        .map_err(|e| format!("updating the publishers of {topic}: {e}"))
    }

    /// `method(caller, args..)` to the XML-RPC server at `uri`; an HTTP failure is an error.
    async fn xmlrpc(
        &self,
        uri: &str,
        method: &str,
        args: Vec<serde_xmlrpc::Value>,
    ) -> Result<(), String> {
        let mut params = vec![self.name.clone().into()];
        params.extend(args);
        let request = serde_xmlrpc::request_to_string(method, params).map_err(|e| e.to_string())?;
        let response = self
            .http
            .post(uri)
            .body(request)
            .send()
            .await
            .map_err(|e| e.to_string())?;
        if response.status().is_success() {
            Ok(())
        } else {
            Err(response.status().to_string())
        }
    }
}

/// Connects as `config` and runs `session` on the node, forever. While the master is gone the
/// node and all its connections stay (ROS peers need the master only to find each other) and
/// the connection reads [`Connection::Down`]; a master that answers again without knowing the
/// node (it was restarted) is told every registration again. Only a failed session drops the
/// node; a new one registers once the master answers.
pub(crate) async fn supervise<F, Fut>(config: RosConfig, connection: ConnectionSlot, mut session: F)
where
    F: FnMut(Arc<RosNode>) -> Fut,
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
            Ok(Ok(handle)) => match RosNode::new(handle, &config).await {
                Ok(node) => {
                    backoff = BACKOFF_MIN;
                    tracing::info!(master = %config.master_uri, node = %config.node_name, "connected to the ROS master");
                    *connection.lock() = Connection::Connected;
                    let node = Arc::new(node);
                    let reason = tokio::select! {
                        result = session(Arc::clone(&node)) => match result {
                            Ok(()) => "the session ended".to_owned(),
                            Err(e) => e,
                        },
                        reason = keep_registered(&node, &config, &connection) => reason,
                    };
                    // Unregistering from a master that is gone can only time out; do it off
                    // this task.
                    tokio::task::spawn_blocking(move || drop(node));
                    reason
                }
                Err(e) => e,
            },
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

/// Watches the master: [`Connection::Down`] while it does not answer, and every registration
/// again when it answers without knowing the node. Returns only if the node's own XML-RPC
/// server is gone.
async fn keep_registered(
    node: &RosNode,
    config: &RosConfig,
    connection: &ConnectionSlot,
) -> String {
    let mut answering = true;
    loop {
        tokio::time::sleep(MASTER_POLL).await;
        if !node.handle.is_ok() {
            return "the node shut down".to_owned();
        }
        let answer =
            tokio::time::timeout(MASTER_TIMEOUT, node.master.lookup_node(&node.name)).await;
        let problem = match answer {
            Ok(Ok(_)) => None,
            // Not known: a fresh master (or the session has not registered anything yet).
            Ok(Err(RosMasterError::MasterError(_))) if node.registered.lock().is_empty() => None,
            Ok(Err(RosMasterError::MasterError(_))) => {
                match tokio::time::timeout(MASTER_TIMEOUT * 5, node.register_again()).await {
                    Ok(Ok(count)) => {
                        tracing::info!(node = %config.node_name, count, "registered again with the restarted ROS master; connections kept");
                        None
                    }
                    Ok(Err(e)) => Some(format!("registering again with the restarted master: {e}")),
                    Err(_) => {
                        Some("registering again with the restarted master timed out".to_owned())
                    }
                }
            }
            Ok(Err(e)) => Some(format!("the ROS master stopped answering: {e}")),
            Err(_) => Some("the ROS master stopped answering (timeout)".to_owned()),
        };
        match problem {
            None if !answering => {
                tracing::info!(node = %config.node_name, "the ROS master answers again");
                *connection.lock() = Connection::Connected;
                answering = true;
            }
            None => {}
            Some(reason) => {
                if answering {
                    tracing::warn!(node = %config.node_name, "{reason}; connections kept, registering again when it is back");
                }
                *connection.lock() = Connection::Down { reason };
                answering = false;
            }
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
