//! Demonstrations: one demonstration of a task as a table of named columns sampled in time, the
//! rules it meets, and its CSV files and folders.

mod csv_read;
mod csv_write;
mod file_error;
#[cfg(test)]
pub(crate) mod fixtures;
mod folder;
mod layout;
mod rules;
mod samples;
mod validation;

pub use csv_read::{
    ReadDemonstration, ReadSettings, ReadWarning, read_demonstration, read_demonstration_for,
};
pub use csv_write::{csv_table, demonstration_to_csv, write_demonstration};
pub use file_error::DemonstrationFileError;
pub use folder::{
    DemonstrationFolder, FolderEntry, list_demonstration_folder, read_demonstration_folder,
    read_demonstration_folder_for, write_demonstration_folder,
};
pub use rules::{DemonstrationError, MIN_SAMPLES, REQUIRED_COLUMNS, TIME_COLUMN, VALUE_LIMIT};
pub use samples::Demonstration;
