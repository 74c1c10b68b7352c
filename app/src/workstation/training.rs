//! Training in the background, with its progress in the status.

use std::path::PathBuf;
use std::sync::Arc;

use embody_lbd::{Demonstration, Training, TrainingSettings, train_reporting};

use super::SessionError;
use super::context::Ctx;
use super::pending::Pending;

/// A training to run.
#[derive(Clone, Debug)]
pub struct TrainRequest {
    /// The raw demonstrations (they are aligned first).
    pub demos: Vec<Demonstration>,
    /// How to train.
    pub settings: TrainingSettings,
    /// Where to write the model, if anywhere.
    pub out: Option<PathBuf>,
}

/// Trains on a thread of its own; the session keeps what it learned.
pub(super) fn spawn(
    ctx: &Arc<Ctx>,
    request: TrainRequest,
) -> Result<Pending<Arc<Training>>, SessionError> {
    let (resolver, pending) = Pending::new("training", &ctx.board);
    let ctx = Arc::clone(ctx);
    std::thread::Builder::new()
        .name("embody-training".to_owned())
        .spawn(move || {
            let result = run(&ctx, &request).map(Arc::new);
            if let Ok(training) = &result {
                ctx.learned.lock().trained(Arc::clone(training));
            }
            ctx.board.set_training(None);
            resolver.resolve(result);
        })
        .map_err(|e| SessionError::Training(format!("starting the thread: {e}")))?;
    Ok(pending)
}

/// Trains `request` on this thread, reporting progress to the session's status.
pub(super) fn run(ctx: &Ctx, request: &TrainRequest) -> Result<Training, SessionError> {
    let training = train_reporting(&request.demos, &request.settings, &|step| {
        ctx.board.set_training(Some(step));
    })
    .map_err(|e| SessionError::Training(e.to_string()))?;
    if let Some(out) = &request.out {
        training
            .model
            .write(out)
            .map_err(|e| SessionError::File(format!("writing the model {}: {e}", out.display())))?;
    }
    Ok(training)
}
