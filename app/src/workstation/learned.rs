//! What the session has learned: the last training, the K looked at, and the model that
//! reproductions use (that K's, or one read from a file).

use std::sync::Arc;

use embody_lbd::{Model, Training};

use super::SessionError;

/// The session's learning, as a front end shows it.
#[derive(Clone, Debug, Default)]
pub struct Learned {
    /// The last training.
    pub training: Option<Arc<Training>>,
    /// The K of the training that is looked at and used: the one it chose, until the operator
    /// picks another.
    pub k: Option<usize>,
    /// The model reproductions use.
    pub model: Option<Arc<Model>>,
}

impl Learned {
    /// Takes `training`, with the K it chose.
    pub(super) fn trained(&mut self, training: Arc<Training>) {
        let k = training.model.selection.k;
        self.training = Some(training);
        self.k = None;
        // The chosen K is the training's own model: it always exists.
        let _ = self.select_k(k);
    }

    /// Makes `k`'s model of the last training the one reproductions use.
    pub(super) fn select_k(&mut self, k: usize) -> Result<(), SessionError> {
        let training = self
            .training
            .as_ref()
            .ok_or_else(|| SessionError::Request("train first".to_owned()))?;
        let model = if k == training.model.selection.k {
            Some(training.model.clone())
        } else {
            training.model_with_k(k)
        };
        let model = model.ok_or_else(|| {
            SessionError::Request(format!("the last training did not fit K = {k}"))
        })?;
        self.k = Some(k);
        self.model = Some(Arc::new(model));
        Ok(())
    }
}
