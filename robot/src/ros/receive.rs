//! Subscriber loops: every message handed over, malformed ones logged (rate-limited) and skipped.

use roslibrust::RosMessageType;
use roslibrust::ros1::{NodeHandle, Subscriber};

/// Subscribes to `topic` (queue of one: only the latest message matters).
pub(crate) async fn subscribe<T: RosMessageType>(
    node: &NodeHandle,
    topic: &str,
) -> Result<Subscriber<T>, String> {
    node.subscribe::<T>(topic, 1)
        .await
        .map_err(|e| format!("subscribing to {topic}: {e}"))
}

/// Calls `handle` with each message on `subscriber` until the subscription closes (which ends
/// the session). Messages that do not decode are logged, the first and then one in 100.
pub(crate) async fn for_each<T: RosMessageType>(
    mut subscriber: Subscriber<T>,
    topic: String,
    mut handle: impl FnMut(T) + Send,
) -> String {
    let mut bad: u64 = 0;
    loop {
        match subscriber.next().await {
            Some(Ok(message)) => handle(message),
            Some(Err(e)) => {
                if bad.is_multiple_of(100) {
                    tracing::warn!(%topic, count = bad + 1, "ignored a malformed message: {e}");
                }
                bad += 1;
            }
            None => return format!("the subscription to {topic} closed"),
        }
    }
}
