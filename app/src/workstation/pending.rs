//! The result of a command that runs on: each command hands back its own [`Pending`], which the
//! panel polls once a frame and the command line, the mission and the tests wait on. Nothing
//! else waits, so no result is taken by someone who was waiting for another.

use std::sync::Arc;
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender, TryRecvError};
use std::time::Duration;

use super::SessionError;
use super::status::StatusBoard;

/// How often [`Pending::wait_calling`] calls back.
const CALL_EVERY: Duration = Duration::from_millis(100);

/// What a command will finish with.
#[derive(Debug)]
pub struct Pending<T> {
    what: &'static str,
    result: Receiver<Result<T, SessionError>>,
}

/// The end that delivers a [`Pending`]'s result, and tells the front ends.
pub(super) struct Resolver<T> {
    result: Sender<Result<T, SessionError>>,
    board: Arc<StatusBoard>,
}

impl<T> Pending<T> {
    /// A pending result of `what` (for messages), and the end that delivers it.
    pub(super) fn new(what: &'static str, board: &Arc<StatusBoard>) -> (Resolver<T>, Self) {
        let (result, receiver) = mpsc::channel();
        let resolver = Resolver {
            result,
            board: Arc::clone(board),
        };
        (
            resolver,
            Self {
                what,
                result: receiver,
            },
        )
    }

    /// Waits up to `timeout` for the result.
    pub fn wait(&self, timeout: Duration) -> Result<T, SessionError> {
        match self.result.recv_timeout(timeout) {
            Ok(result) => result,
            Err(RecvTimeoutError::Timeout) => Err(SessionError::TimedOut {
                what: self.what,
                waited_secs: timeout.as_secs_f64(),
            }),
            Err(RecvTimeoutError::Disconnected) => Err(self.lost()),
        }
    }

    /// Waits for the result as long as it takes, calling `meanwhile` about ten times a second
    /// (the command line stops the session there on Ctrl-C).
    pub fn wait_calling(&self, mut meanwhile: impl FnMut()) -> Result<T, SessionError> {
        loop {
            match self.result.recv_timeout(CALL_EVERY) {
                Ok(result) => return result,
                Err(RecvTimeoutError::Timeout) => meanwhile(),
                Err(RecvTimeoutError::Disconnected) => return Err(self.lost()),
            }
        }
    }

    /// The result if it is there; `None` while the command runs.
    pub fn try_take(&self) -> Option<Result<T, SessionError>> {
        match self.result.try_recv() {
            Ok(result) => Some(result),
            Err(TryRecvError::Empty) => None,
            Err(TryRecvError::Disconnected) => Some(Err(self.lost())),
        }
    }

    fn lost(&self) -> SessionError {
        SessionError::Connect(format!("{} ended with the session", self.what))
    }
}

impl<T> Resolver<T> {
    /// Delivers `result` (an error is also the status's last error).
    pub(super) fn resolve(self, result: Result<T, SessionError>) {
        if let Err(e) = &result {
            self.board.report(e.clone());
        }
        // Whoever asked may have stopped waiting; the status still shows the error.
        let _ = self.result.send(result);
        self.board.changed();
    }
}
