//! A trained task model and its file: versioned JSON, written atomically, checked when read.

mod error;
mod file;
mod stored;
mod trained;

pub use error::ModelFileError;
pub use stored::{MODEL_FORMAT, MODEL_VERSION};
pub use trained::{KSelection, Model, Provenance};
