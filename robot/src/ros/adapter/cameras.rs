//! The camera subscription: one image topic at a time, the operator's choice, changed while the
//! link runs; and the image topics the master knows, to choose from. A camera not watched is not
//! subscribed: a raw Baxter image stream is some 20 MB/s.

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

/// One image topic's latest frame and calibration. Tagged with the topic, so that a frame of the
/// last choice, still arriving while its subscription closes, is never shown as the new one's.
#[derive(Debug, Default)]
pub(super) struct CameraSlot {
    topic: String,
    frame: Option<CameraFrame>,
    info: Option<CameraInfo>,
}

impl CameraSlot {
    /// `topic`'s slot, emptied first if it held another topic's.
    fn of(&mut self, topic: &str) -> &mut Self {
        if self.topic != topic {
            *self = Self {
                topic: topic.to_owned(),
                ..Self::default()
            };
        }
        self
    }

    /// `topic`'s latest frame, with the calibration received so far.
    pub(super) fn frame(&self, topic: &str) -> Option<CameraFrame> {
        let mut frame = self.frame.clone().filter(|_| self.topic == topic)?;
        frame.info.clone_from(&self.info);
        Some(frame)
    }
}

/// The chosen image topic and the master's image topics.
#[derive(Debug)]
pub(super) struct Cameras {
    chosen: watch::Sender<Option<String>>,
    on_master: Mutex<Vec<String>>,
}

impl Cameras {
    pub(super) fn new(chosen: Option<String>) -> Self {
        Self {
            chosen: watch::Sender::new(chosen),
            on_master: Mutex::new(Vec::new()),
        }
    }

    pub(super) fn chosen(&self) -> Option<String> {
        self.chosen.borrow().clone()
    }

    pub(super) fn choose(&self, topic: &str) {
        self.chosen.send_if_modified(|chosen| {
            let changed = chosen.as_deref() != Some(topic);
            *chosen = Some(topic.to_owned());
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

/// Follows the chosen topic for the session on `node`: subscribes to its images and calibration,
/// and to another's when the choice changes (dropping the old subscriptions unregisters them);
/// lists the master's image topics meanwhile. Returns why the session must end.
pub(super) async fn follow_choice(node: Arc<RosNode>, shared: Arc<Shared>) -> String {
    let mut choice = shared.cameras.chosen.subscribe();
    let mut topic_list = tokio::time::interval(TOPIC_LIST_PERIOD);
    loop {
        let topic = choice.borrow_and_update().clone();
        let mut subscriptions = JoinSet::new();
        if let Some(topic) = &topic
            && let Err(reason) = subscribe(&node, &shared, &mut subscriptions, topic).await
        {
            return reason;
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
        if let Some(topic) = &topic {
            let (raw, compressed, info) = camera::camera_topics(topic);
            node.forget_subscriptions(&[&raw, &compressed, &info]);
        }
    }
}

async fn subscribe(
    node: &RosNode,
    shared: &Arc<Shared>,
    tasks: &mut JoinSet<String>,
    topic: &str,
) -> Result<(), String> {
    let (raw, compressed, info) = camera::camera_topics(topic);
    let store = |shared: &Arc<Shared>| {
        let (s, topic) = (Arc::clone(shared), topic.to_owned());
        move |frame: CameraFrame| {
            s.rates.camera.tick();
            s.received.lock().camera.of(&topic).frame = Some(frame);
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
            s.received.lock().camera.of(&topic).info = Some(info);
        }
    })
    .await?;
    Ok(())
}
