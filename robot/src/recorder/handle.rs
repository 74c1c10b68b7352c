//! The recorder as its caller holds it: a bounded queue to the writing thread, which owns the
//! files.

use std::path::Path;
use std::sync::mpsc::{SyncSender, TrySendError};
use std::thread::JoinHandle;
use std::time::Instant;

use super::config::RecorderConfig;
use super::entry::{Item, SessionEntry};
use super::recording::{RecordError, Recording};
use super::writer::Writer;
use crate::RobotState;

/// Queue length between the caller and the writing thread (10 s at 100 Hz).
const QUEUE: usize = 1000;

/// Records robot states to `FILE.mcap` and `FILE.csv` on its own thread.
pub struct Recorder {
    sender: Option<SyncSender<(Instant, Item)>>,
    thread: Option<JoinHandle<Result<Recording, RecordError>>>,
}

impl Recorder {
    /// Creates `mcap_path` and the CSV beside it (same name, `.csv`) and starts the thread.
    pub fn create(mcap_path: &Path, config: RecorderConfig) -> Result<Self, RecordError> {
        let mut writer = Writer::create(mcap_path, config)?;
        let (sender, receiver) = std::sync::mpsc::sync_channel(QUEUE);
        let thread = std::thread::Builder::new()
            .name("embody-recorder".to_owned())
            .spawn(move || writer.run(receiver))
            .map_err(|source| RecordError::Io {
                path: mcap_path.to_owned(),
                source,
            })?;
        Ok(Self {
            sender: Some(sender),
            thread: Some(thread),
        })
    }

    /// Queues one state; blocks (with a warning) only if the disk is 10 s behind.
    pub fn record(&self, state: &RobotState) -> Result<(), RecordError> {
        self.queue(Item::State(*state))
    }

    /// Queues one of the session's other messages, as [`Self::record`].
    pub fn record_entry(&self, entry: SessionEntry) -> Result<(), RecordError> {
        self.queue(Item::Entry(entry))
    }

    fn queue(&self, item: Item) -> Result<(), RecordError> {
        let sender = self.sender.as_ref().ok_or(RecordError::Stopped)?;
        match sender.try_send((Instant::now(), item)) {
            Ok(()) => Ok(()),
            Err(TrySendError::Full(item)) => {
                tracing::warn!("the recorder is behind; waiting for the disk");
                sender.send(item).map_err(|_| RecordError::Stopped)
            }
            Err(TrySendError::Disconnected(_)) => Err(RecordError::Stopped),
        }
    }

    /// Says how many states were lost before they reached the recorder so far (a running
    /// total, e.g. [`crate::StateReceiver::dropped`]).
    pub fn dropped(&self, total: u64) -> Result<(), RecordError> {
        let sender = self.sender.as_ref().ok_or(RecordError::Stopped)?;
        sender
            .send((Instant::now(), Item::Dropped(total)))
            .map_err(|_| RecordError::Stopped)
    }

    /// Writes what is queued, closes both files and says what was recorded.
    pub fn finish(mut self) -> Result<Recording, RecordError> {
        self.sender = None;
        let thread = self.thread.take().ok_or(RecordError::Stopped)?;
        thread.join().map_err(|_| RecordError::Stopped)?
    }
}

impl Drop for Recorder {
    fn drop(&mut self) {
        self.sender = None;
        if let Some(thread) = self.thread.take() {
            match thread.join() {
                Ok(Ok(_)) => {}
                Ok(Err(e)) => tracing::error!("recording: {e}"),
                Err(_) => tracing::error!("the recorder thread panicked"),
            }
        }
    }
}
