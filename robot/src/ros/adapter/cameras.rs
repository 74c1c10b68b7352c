//! The camera subscriptions: the image topic the operator chose (changed while the link runs)
//! and those a recording takes beside it; and the image topics the master knows, to choose
//! from. A camera neither watched nor recorded is not subscribed: a raw Baxter image stream is
//! some 20 MB/s.

use std::collections::BTreeMap;
use std::sync::Arc;
use std::time::Duration;

use parking_lot::Mutex;
use tokio::sync::watch;
use tokio::task::JoinSet;

use super::Shared;
use crate::ros::camera;
use crate::ros::msg::sensor_msgs;
use crate::ros::receive;
use crate::ros::session::RosNode;
use crate::{CameraFrame, CameraInfo};

/// How often the master is asked which image topics it has.
const TOPIC_LIST_PERIOD: Duration = Duration::from_secs(2);

/// One image topic's latest frame and calibration.
#[derive(Debug, Default)]
struct CameraSlot {
    frame: Option<CameraFrame>,
    info: Option<CameraInfo>,
}

/// Each subscribed topic's slot. A topic no longer subscribed loses its slot, so that a frame
/// of it, still arriving while its subscription closes, is never shown.
#[derive(Debug, Default)]
pub(super) struct CameraSlots(BTreeMap<String, CameraSlot>);

impl CameraSlots {
    /// `topic`'s latest frame, with the calibration received so far.
    pub(super) fn frame(&self, topic: &str) -> Option<CameraFrame> {
        let slot = self.0.get(topic)?;
        let mut frame = slot.frame.clone()?;
        frame.info.clone_from(&slot.info);
        Some(frame)
    }
}

/// The topics subscribed: the chosen one (shown) and those recorded beside it.
#[derive(Clone, Debug, Default, PartialEq)]
struct Wanted {
    chosen: Option<String>,
    also: Vec<String>,
}

impl Wanted {
    /// Every topic, once each, sorted.
    fn topics(&self) -> Vec<String> {
        let mut topics: Vec<String> = self.chosen.iter().chain(&self.also).cloned().collect();
        topics.sort();
        topics.dedup();
        topics
    }
}

/// The chosen image topic, those also delivered, and the master's image topics.
#[derive(Debug)]
pub(super) struct Cameras {
    wanted: watch::Sender<Wanted>,
    on_master: Mutex<Vec<String>>,
}

impl Cameras {
    pub(super) fn new(chosen: Option<String>) -> Self {
        Self {
            wanted: watch::Sender::new(Wanted {
                chosen,
                also: Vec::new(),
            }),
            on_master: Mutex::new(Vec::new()),
        }
    }

    pub(super) fn chosen(&self) -> Option<String> {
        self.wanted.borrow().chosen.clone()
    }

    /// Whether `topic`'s frames are delivered.
    pub(super) fn delivers(&self, topic: &str) -> bool {
        self.wanted.borrow().topics().iter().any(|t| t == topic)
    }

    pub(super) fn choose(&self, topic: &str) {
        self.wanted.send_if_modified(|wanted| {
            let changed = wanted.chosen.as_deref() != Some(topic);
            wanted.chosen = Some(topic.to_owned());
            changed
        });
    }

    pub(super) fn deliver_also(&self, topics: &[String]) {
        self.wanted.send_if_modified(|wanted| {
            let changed = wanted.also != topics;
            wanted.also = topics.to_vec();
            changed
        });
    }

    /// The chosen topic first, then the others the master has.
    pub(super) fn names(&self) -> Vec<String> {
        let chosen = self.chosen();
        chosen
            .iter()
            .cloned()
            .chain(
                self.on_master
                    .lock()
                    .iter()
                    .filter(|topic| chosen.as_ref() != Some(*topic))
                    .cloned(),
            )
            .collect()
    }
}

/// Follows the wanted topics for the session on `node`: subscribes to their images and
/// calibrations, and anew when they change (dropping the old subscriptions unregisters them);
/// lists the master's image topics meanwhile. Returns why the session must end.
pub(super) async fn follow_choice(node: Arc<RosNode>, shared: Arc<Shared>) -> String {
    let mut choice = shared.cameras.wanted.subscribe();
    let mut topic_list = tokio::time::interval(TOPIC_LIST_PERIOD);
    loop {
        let wanted = choice.borrow_and_update().clone();
        let topics = wanted.topics();
        shared
            .received
            .lock()
            .cameras
            .0
            .retain(|topic, _| topics.contains(topic));
        let mut subscriptions = JoinSet::new();
        for topic in &topics {
            let shown = wanted.chosen.as_ref() == Some(topic);
            if let Err(reason) = subscribe(&node, &shared, &mut subscriptions, topic, shown).await {
                return reason;
            }
        }
        loop {
            tokio::select! {
                changed = choice.changed() => {
                    if changed.is_err() {
                        return "the link closed".to_owned();
                    }
                    break;
                }
                Some(ended) = subscriptions.join_next() => {
                    return ended.unwrap_or_else(|e| format!("a camera task failed: {e}"));
                }
                _ = topic_list.tick() => match node.published_topics().await {
                    Ok(published) => *shared.cameras.on_master.lock() = camera::image_topics(&published),
                    Err(e) => tracing::warn!("listing the master's image topics: {e}"),
                },
            }
        }
        subscriptions.shutdown().await;
        for topic in &topics {
            let (raw, compressed, info) = camera::camera_topics(topic);
            node.forget_subscriptions(&[&raw, &compressed, &info]);
        }
    }
}

/// Subscribes to `topic`'s images and calibration into its slot; the camera rate the status
/// shows counts the `shown` topic's images.
async fn subscribe(
    node: &RosNode,
    shared: &Arc<Shared>,
    tasks: &mut JoinSet<String>,
    topic: &str,
    shown: bool,
) -> Result<(), String> {
    let (raw, compressed, info) = camera::camera_topics(topic);
    let store = |shared: &Arc<Shared>| {
        let (s, topic) = (Arc::clone(shared), topic.to_owned());
        move |frame: CameraFrame| {
            if shown {
                s.rates.camera.tick();
            }
            let mut received = s.received.lock();
            received.cameras.0.entry(topic.clone()).or_default().frame = Some(frame);
        }
    };
    let store_compressed = store(shared);
    receive::listen::<sensor_msgs::CompressedImage>(node, tasks, &compressed, move |msg| {
        store_compressed(camera::frame_from_compressed(msg));
    })
    .await?;
    let store_raw = store(shared);
    receive::listen::<sensor_msgs::Image>(node, tasks, &raw.clone(), move |msg| {
        match camera::frame_from_raw(msg) {
            Some(frame) => store_raw(frame),
            None => tracing::warn!(topic = %raw, "ignored an image shorter than step x height"),
        }
    })
    .await?;
    let (s, topic) = (Arc::clone(shared), topic.to_owned());
    receive::listen::<sensor_msgs::CameraInfo>(node, tasks, &info, move |msg| {
        if let Some(info) = camera::camera_info(&msg) {
            let mut received = s.received.lock();
            received.cameras.0.entry(topic.clone()).or_default().info = Some(info);
        }
    })
    .await?;
    Ok(())
}
