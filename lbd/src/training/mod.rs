//! Training: demonstrations in, a model out — align, complete, fit a mixture per K, choose K.

mod error;
mod leave_one_out;
mod progress;
mod reduction;
mod settings;
mod train;

pub use error::TrainingError;
pub use leave_one_out::{reduced_reproduction_error, reproduction_error};
pub use progress::TrainingStep;
pub use settings::{FoldStart, KChoice, TrainingSettings};
pub use train::{Training, train, train_reporting};
