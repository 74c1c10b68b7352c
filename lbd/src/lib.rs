//! Learning by demonstration, numbers in and numbers out.
//!
//! A grab-and-place task is demonstrated a few times; each demonstration is a time series of the
//! hand position, the gripper state and the positions of the task's frames (the object, the box).
//! This crate aligns the demonstrations in time, completes them with the hand position relative to
//! each frame, encodes the joint distribution as a Gaussian Mixture Model (k-means, then EM), picks
//! the number of components by AIC, BIC or leave-one-demonstration-out error, and reproduces the
//! task by Gaussian Mixture Regression and an optimal controller that trades the frames against
//! each other by their variance.
//!
//! It knows nothing of robots, ROS or GUIs.

mod align;
mod atomic_file;
mod controller;
mod dataset;
mod demonstration;
mod demonstration_csv;
mod em;
mod gmm;
mod gripper;
mod kmeans;
mod synthetic;

pub use align::{
    Alignment, AlignmentError, AlignmentMethod, Band, GripperEvents, Series, align, dtw_cost,
    dtw_path, median_length_reference,
};
pub use atomic_file::write_atomically;
pub use controller::{ControllerError, FramePrediction, HandTarget, fuse_frames};
pub use dataset::{Dataset, DatasetLayout, TaskFrame};
pub use demonstration::{Demonstration, DemonstrationError, REQUIRED_COLUMNS, TIME_COLUMN};
pub use demonstration_csv::{
    DemonstrationFileError, demonstration_to_csv, read_demonstration, read_demonstration_folder,
    write_demonstration, write_demonstration_folder,
};
pub use em::{EmFit, EmSettings, fit_gmm, fit_gmm_from};
pub use gmm::{Gmm, GmmError, n_parameters};
pub use gripper::{Grip, GripperHysteresis};
pub use kmeans::{KMeans, KMeansError, KMeansSettings};
pub use synthetic::{Region, SyntheticError, SyntheticSettings, TaskSetup};
