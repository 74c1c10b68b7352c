//! Why an export failed: every error names the file it is about.

use std::path::PathBuf;

use crate::ReplayError;

/// Why a LeRobot export failed; the dataset folder is left as it was.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExportError {
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// A recording could not be read (not an MCAP file, or no joint states in it).
    #[error(transparent)]
    Recording(#[from] ReplayError),
    /// The recording cannot give what was asked (the frame rate, a camera that stops, images
    /// that change size).
    #[error("{}: {reason}", path.display())]
    Unusable {
        /// The recording.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
    /// The dataset being appended to is not one these episodes can join.
    #[error("{}: {reason}", path.display())]
    Dataset {
        /// The dataset's file that says so (its `meta/info.json`, mostly).
        path: PathBuf,
        /// What does not fit.
        reason: String,
    },
    /// The Parquet writer or reader failed.
    #[error("{}: Parquet: {message}", path.display())]
    Parquet {
        /// The file.
        path: PathBuf,
        /// What the library said.
        message: String,
    },
    /// An image did not decode, or the video encoder or muxer failed.
    #[error("{}: video: {message}", path.display())]
    Video {
        /// The recording (decoding) or the video file (encoding).
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}

/// The error of an I/O operation on `path`.
pub(super) fn io(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> ExportError + '_ {
    move |source| ExportError::Io {
        path: path.to_owned(),
        source,
    }
}
