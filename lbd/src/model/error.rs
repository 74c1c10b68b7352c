//! Why a model file could not be written or read.

use std::path::{Path, PathBuf};

use crate::gmm::GmmError;

/// A model file that could not be written or read.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ModelFileError {
    /// The file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// The file is not valid JSON for a model.
    #[error("{}:{line}:{column}: {message}", path.display())]
    Malformed {
        /// The file.
        path: PathBuf,
        /// Line of the error.
        line: usize,
        /// Column of the error.
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// The file is JSON but not an Embody model, or of another version.
    #[error("{}: {message}", path.display())]
    NotAModel {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The stored mixture is not a valid one.
    #[error("{}: stored mixture: {source}", path.display())]
    Mixture {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        source: GmmError,
    },
}

/// A model error before the file's path is attached.
pub(super) enum Unplaced {
    Json {
        line: usize,
        column: usize,
        message: String,
    },
    NotAModel(String),
    Mixture(GmmError),
}

impl Unplaced {
    pub(super) fn json(e: serde_json::Error) -> Self {
        Self::Json {
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        }
    }

    pub(super) fn at(self, path: &Path) -> ModelFileError {
        let path = path.to_owned();
        match self {
            Self::Json {
                line,
                column,
                message,
            } => ModelFileError::Malformed {
                path,
                line,
                column,
                message,
            },
            Self::NotAModel(message) => ModelFileError::NotAModel { path, message },
            Self::Mixture(source) => ModelFileError::Mixture { path, source },
        }
    }
}
