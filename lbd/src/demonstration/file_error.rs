//! Why a demonstration file or folder could not be read or written.

use std::path::PathBuf;

use super::rules::DemonstrationError;

/// A demonstration file that could not be read or written, with `file:line:column` where it applies.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DemonstrationFileError {
    /// The file or folder could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// The content is malformed at a known place (lines and columns count from 1).
    #[error("{}:{line}:{column}: {message}", path.display())]
    Malformed {
        /// The file.
        path: PathBuf,
        /// Line in the file.
        line: u64,
        /// Field in the line.
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// The content breaks a rule of demonstrations that has no single place (a missing column).
    #[error("{}: {source}", path.display())]
    Invalid {
        /// The file.
        path: PathBuf,
        /// The rule broken.
        source: DemonstrationError,
    },
    /// A folder holds no `.csv` file.
    #[error("{}: no .csv demonstrations in this folder", .0.display())]
    EmptyFolder(PathBuf),
    /// The frame tolerance is not a length.
    #[error("frame tolerance {0} m is not a non-negative length")]
    BadFrameTolerance(f64),
}
