//! What the session learns: training (in the background or here), the K chosen, the model
//! reproductions use, read from and written to files.

use std::path::Path;
use std::sync::Arc;

use embody_lbd::{Model, Training};

use super::{Learned, Pending, Session, SessionError, TrainRequest, training};

impl Session {
    /// Starts training in the background; the session keeps what it learned.
    pub fn train(&self, request: TrainRequest) -> Result<Pending<Arc<Training>>, SessionError> {
        training::spawn(&self.ctx, request)
    }

    /// Trains on the calling thread (the command line has nothing else to do meanwhile) and
    /// hands the result over, keeping nothing; the progress still shows in [`Self::status`].
    pub fn train_here(&self, request: &TrainRequest) -> Result<Training, SessionError> {
        training::run(&self.ctx, request)
    }

    /// What the session has learned: the last training, the K used, the model.
    pub fn learned(&self) -> Learned {
        self.ctx.learned.lock().clone()
    }

    /// Makes the last training's model with `k` components the one reproductions use.
    pub fn select_k(&self, k: usize) -> Result<(), SessionError> {
        self.ctx.learned.lock().select_k(k)?;
        self.ctx.board.changed();
        Ok(())
    }

    /// Reads a model file and makes it the one reproductions use.
    pub fn load_model(&self, file: &Path) -> Result<Arc<Model>, SessionError> {
        let model = Arc::new(
            Model::read(file)
                .map_err(|e| SessionError::File(format!("{}: {e}", file.display())))?,
        );
        self.ctx.learned.lock().model = Some(Arc::clone(&model));
        self.ctx.board.changed();
        Ok(model)
    }

    /// Writes the model reproductions use to `file`.
    pub fn save_model(&self, file: &Path) -> Result<(), SessionError> {
        let model = self.ctx.learned.lock().model.clone();
        model
            .ok_or_else(|| SessionError::Request("train or load a model first".to_owned()))?
            .write(file)
            .map_err(|e| SessionError::File(format!("writing the model {}: {e}", file.display())))
    }
}
