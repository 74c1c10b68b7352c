//! Subscriber loops: every message handed over; malformed ones, and messages the handler was
//! too slow for, logged (rate-limited) and skipped.

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use roslibrust::RosMessageType;
use roslibrust::ros1::Subscriber;
use tokio::task::JoinSet;

use super::session::RosNode;
use crate::warn_limit::WarnLimiter;

/// Subscribes to `topic` with a queue of one: only the latest message matters, older ones
/// are overwritten unseen.
pub(crate) async fn subscribe<T: RosMessageType>(
    node: &RosNode,
    topic: &str,
) -> Result<Subscriber<T>, String> {
    node.subscribe::<T>(topic, 1).await
}

/// Subscribes to `topic` for its latest value (a queue of one, skips expected) and hands each
/// message to `handle` on a task of `tasks`.
pub(crate) async fn listen<T: RosMessageType>(
    node: &RosNode,
    tasks: &mut JoinSet<String>,
    topic: &str,
    handle: impl FnMut(T) + Send + 'static,
) -> Result<(), String> {
    let subscriber = subscribe::<T>(node, topic).await?;
    tasks.spawn(for_each(
        subscriber,
        topic.to_owned(),
        Skipped::Expected,
        handle,
    ));
    Ok(())
}

/// Depth of a command subscription whose every message counts (a gripper's `configure` then
/// `go`, enable then reset): a second of them at 100 Hz.
const COMMAND_QUEUE: usize = 100;

/// Subscribes to `topic` for each message in turn (a queue of [`COMMAND_QUEUE`]; any lost warned
/// about) and hands each to `handle` on a task of `tasks`.
pub(crate) async fn listen_each<T: RosMessageType>(
    node: &RosNode,
    tasks: &mut JoinSet<String>,
    topic: &str,
    handle: impl FnMut(T) + Send + 'static,
) -> Result<(), String> {
    let subscriber = node.subscribe::<T>(topic, COMMAND_QUEUE).await?;
    tasks.spawn(for_each(
        subscriber,
        topic.to_owned(),
        Skipped::Counted(Arc::default()),
        handle,
    ));
    Ok(())
}

/// What a subscription's skipped messages mean.
#[derive(Clone, Debug)]
pub(crate) enum Skipped {
    /// Nothing: a latest-value subscription (queue of one) skips older messages by design.
    Expected,
    /// Data lost: counted here, and warned about naming the topic.
    Counted(Arc<AtomicU64>),
}

/// Calls `handle` with each message on `subscriber` until the subscription closes (which ends
/// the session).
pub(crate) async fn for_each<T: RosMessageType>(
    mut subscriber: Subscriber<T>,
    topic: String,
    skipped: Skipped,
    mut handle: impl FnMut(T) + Send,
) -> String {
    let mut warnings = WarnLimiter::default();
    loop {
        match subscriber.next().await {
            Some(Ok(message)) => handle(message),
            Some(Err(e)) if let Some(n) = lagged(&e) => match &skipped {
                Skipped::Expected => {}
                Skipped::Counted(dropped) => {
                    let total = dropped.fetch_add(n, Ordering::Relaxed) + n;
                    warnings.warn("lagged", || {
                        format!(
                            "{topic}: the subscriber's queue overflowed, {n} messages dropped \
                             ({total} on this topic so far); the receiving thread is too slow"
                        )
                    });
                }
            },
            Some(Err(e)) => warnings.warn("malformed", || {
                format!("{topic}: ignored a message that does not decode: {e}")
            }),
            None => return format!("the subscription to {topic} closed"),
        }
    }
}

/// How many messages a subscriber lagged behind by, if that is the error: roslibrust 0.26 does
/// not export its `SubscriberError`, whose `Lagged(n)` is told apart here by its `Debug` form.
fn lagged(error: &impl std::fmt::Debug) -> Option<u64> {
    format!("{error:?}")
        .strip_prefix("Lagged(")?
        .strip_suffix(')')?
        .parse()
        .ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug)]
    #[allow(dead_code)] // Read through `Debug`, as roslibrust's error is.
    enum Like {
        Lagged(u64),
        DeserializeError(String),
    }

    #[test]
    fn a_lag_is_told_from_a_malformed_message() {
        assert_eq!(lagged(&Like::Lagged(13)), Some(13));
        assert_eq!(
            lagged(&Like::DeserializeError("Lagged(1)".to_owned())),
            None
        );
    }
}
