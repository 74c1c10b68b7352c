//! A dataset being appended to: what the new episodes must agree with (robot type, rate,
//! features) and what they continue (episode and frame indices, tasks, statistics, file
//! sizes).

use std::collections::BTreeMap;
use std::path::Path;

use serde_json::Value;

use super::error::{ExportError, io};
use super::files::FileSizes;
use super::stats::Stats;
use super::tables::read_tasks;
use super::{CODEBASE_VERSION, INFO_PATH, ROBOT_TYPE, STATS_PATH, TASKS_PATH};

/// What the dataset holds so far.
pub(super) struct Existing {
    /// Its `meta/info.json`.
    pub(super) info: Value,
    /// Its tasks in `task_index` order.
    pub(super) tasks: Vec<String>,
    /// Its statistics per feature.
    pub(super) stats: BTreeMap<String, Stats>,
    /// Episodes so far.
    pub(super) episodes: i64,
    /// Frames so far.
    pub(super) frames: i64,
    /// How its files are split.
    pub(super) file_sizes: FileSizes,
}

impl Existing {
    /// Reads the dataset at `dir`; `None` when there is none there (no folder, or an empty
    /// one). A folder with other things in it, or a dataset of another robot, rate or version,
    /// is an error naming the file that says so.
    pub(super) fn read(dir: &Path, fps: u32) -> Result<Option<Self>, ExportError> {
        let dataset_error = |path: &Path, reason: String| ExportError::Dataset {
            path: path.to_owned(),
            reason,
        };
        if !dir.exists() {
            return Ok(None);
        }
        let info_path = dir.join(INFO_PATH);
        if !info_path.exists() {
            let empty = std::fs::read_dir(dir).map_err(io(dir))?.next().is_none();
            return if empty {
                Ok(None)
            } else {
                Err(dataset_error(
                    dir,
                    format!("not empty and not a LeRobot dataset (no {INFO_PATH})"),
                ))
            };
        }
        let text = std::fs::read_to_string(&info_path).map_err(io(&info_path))?;
        let info: Value = serde_json::from_str(&text)
            .map_err(|e| dataset_error(&info_path, format!("not JSON: {e}")))?;
        let field = |key: &str| info.get(key).cloned().unwrap_or(Value::Null);
        let robot = field("robot_type");
        if robot != ROBOT_TYPE {
            return Err(dataset_error(
                &info_path,
                format!(
                    "a dataset of robot type {robot}, not {ROBOT_TYPE:?}: Baxter's episodes do not join it"
                ),
            ));
        }
        if field("codebase_version") != CODEBASE_VERSION {
            return Err(dataset_error(
                &info_path,
                format!(
                    "codebase version {}, not {CODEBASE_VERSION:?}",
                    field("codebase_version")
                ),
            ));
        }
        if field("fps").as_u64() != Some(u64::from(fps)) {
            return Err(dataset_error(
                &info_path,
                format!("its episodes are at {} fps, not {fps}", field("fps")),
            ));
        }
        let count = |key: &str| {
            field(key)
                .as_i64()
                .ok_or_else(|| dataset_error(&info_path, format!("no {key}")))
        };
        let (episodes, frames) = (count("total_episodes")?, count("total_frames")?);
        let stats_path = dir.join(STATS_PATH);
        let stats_text = std::fs::read_to_string(&stats_path).map_err(io(&stats_path))?;
        let stats_json: Value = serde_json::from_str(&stats_text)
            .map_err(|e| dataset_error(&stats_path, format!("not JSON: {e}")))?;
        let mut stats = BTreeMap::new();
        for (key, value) in stats_json.as_object().into_iter().flatten() {
            let parsed = Stats::from_json(value).ok_or_else(|| {
                dataset_error(&stats_path, format!("{key}: not min/max/mean/std/count"))
            })?;
            stats.insert(key.clone(), parsed);
        }
        Ok(Some(Self {
            tasks: read_tasks(&dir.join(TASKS_PATH))?,
            file_sizes: file_sizes(&info),
            info,
            stats,
            episodes,
            frames,
        }))
    }

    /// Whether the dataset's features are `features`; an error naming its `info.json` if not.
    pub(super) fn check_features(&self, dir: &Path, features: &Value) -> Result<(), ExportError> {
        let theirs = self.info.get("features").cloned().unwrap_or(Value::Null);
        if &theirs == features {
            return Ok(());
        }
        let keys = |v: &Value| -> Vec<String> {
            v.as_object()
                .map(|o| o.keys().cloned().collect())
                .unwrap_or_default()
        };
        Err(ExportError::Dataset {
            path: dir.join(INFO_PATH),
            reason: format!(
                "its features ({}) are not these recordings' ({}), or their shapes differ",
                keys(&theirs).join(", "),
                keys(features).join(", ")
            ),
        })
    }
}

/// The file sizes `info` gives, LeRobot's defaults where it gives none.
fn file_sizes(info: &Value) -> FileSizes {
    let defaults = FileSizes::default();
    FileSizes {
        chunks_size: info
            .get("chunks_size")
            .and_then(Value::as_u64)
            .filter(|&n| n > 0)
            .map_or(defaults.chunks_size, |n| n as usize),
        data_mb: info
            .get("data_files_size_in_mb")
            .and_then(Value::as_f64)
            .unwrap_or(defaults.data_mb),
        video_mb: info
            .get("video_files_size_in_mb")
            .and_then(Value::as_f64)
            .unwrap_or(defaults.video_mb),
    }
}
