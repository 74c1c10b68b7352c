//! Session recordings as a LeRobot dataset (v3.0, as `lerobot` 0.6 reads it), so that the
//! tools that train ACT, diffusion or VLA policies read Embody's demonstrations: one episode per
//! recording, sampled on an exact `1/fps` grid (`episode`); the frames in
//! `data/chunk-000/file-NNN.parquet`, the episodes in `meta/episodes/…`, the tasks in
//! `meta/tasks.parquet` (`tables`); each camera as an H.264 MP4 in
//! `videos/<key>/chunk-000/file-NNN.mp4` (`video`); `meta/info.json` (`features`) and
//! `meta/stats.json` (`stats`).
//!
//! Each export writes its episodes into new files `NNN` (one past the dataset's last), so that
//! appending leaves the dataset's files as they were, byte for byte, and continues its episode,
//! frame and task indices (`existing`); only the metadata files are written anew. All of it
//! goes through a staging folder that takes the dataset's place at the end (`staging`): an
//! export that fails leaves the dataset as it was.

mod episode;
mod error;
mod existing;
mod features;
mod staging;
mod stats;
mod tables;
mod video;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde_json::json;

pub use error::ExportError;

use episode::{Episode, grid_secs};
use existing::Existing;
use features::{ENDPOINTS, INDEX_FEATURES, JOINTS, VideoFeature, features_json, vector_features};
use staging::Staging;
use stats::Stats;
use tables::{Columns, write_tasks};
use video::write_video;

use crate::{Baxter, EpisodeLabel, Replay};

/// The dataset format written.
const CODEBASE_VERSION: &str = "v3.0";
/// `robot_type` in `meta/info.json`.
const ROBOT_TYPE: &str = "baxter";
const INFO_PATH: &str = "meta/info.json";
const STATS_PATH: &str = "meta/stats.json";
const TASKS_PATH: &str = "meta/tasks.parquet";
const EPISODES_DIR: &str = "meta/episodes";
/// LeRobot's defaults (`lerobot.datasets.utils`): files per chunk, and the size a data or
/// video file grows to before the next is begun.
const CHUNKS_SIZE: usize = 1000;
const DATA_FILE_SIZE_MB: u32 = 100;
const VIDEO_FILE_SIZE_MB: u32 = 200;
const DATA_PATH: &str = "data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet";
const VIDEO_PATH: &str = "videos/{video_key}/chunk-{chunk_index:03d}/file-{file_index:03d}.mp4";

/// What to export, and how.
#[derive(Clone, Debug, PartialEq)]
pub struct ExportOptions {
    /// Frames per second of the dataset; the recordings must give at least as many states and
    /// images. Default 30.
    pub fps: u32,
    /// The task of every episode exported; `None` takes each recording's own (its label's),
    /// or "Baxter demonstration" where it has none.
    pub task: Option<String>,
}

impl Default for ExportOptions {
    fn default() -> Self {
        Self {
            fps: 30,
            task: None,
        }
    }
}

/// What an export added.
#[derive(Clone, Debug, PartialEq)]
pub struct Exported {
    /// The dataset folder.
    pub dir: PathBuf,
    /// Per recording, in order: its episode index and frames.
    pub episodes: Vec<(PathBuf, i64, usize)>,
    /// Episodes in the dataset now.
    pub total_episodes: i64,
    /// Frames in the dataset now.
    pub total_frames: i64,
}

/// The task an episode is labelled with when neither the recording nor the caller names one.
const DEFAULT_TASK: &str = "Baxter demonstration";

/// Exports `recordings` (session MCAPs) as episodes of the LeRobot dataset at `dir`, made if
/// there is none there, appended to if there is.
pub fn export_lerobot(
    recordings: &[PathBuf],
    dir: &Path,
    options: &ExportOptions,
) -> Result<Exported, ExportError> {
    let fps = options.fps;
    let first = recordings.first().cloned().unwrap_or_default();
    if fps == 0 || recordings.is_empty() {
        return Err(ExportError::Unusable {
            path: first,
            reason: "an export needs a recording and a rate of at least 1 fps".to_owned(),
        });
    }
    let existing = Existing::read(dir, fps)?;
    let baxter = Baxter::embedded().map_err(|e| ExportError::Unusable {
        path: first.clone(),
        reason: format!("Baxter's model: {e}"),
    })?;
    let replays = recordings
        .iter()
        .map(|path| Replay::open(path, &baxter))
        .collect::<Result<Vec<_>, _>>()?;
    let episodes = replays
        .iter()
        .zip(recordings)
        .map(|(replay, path)| Episode::sample(replay, fps, path))
        .collect::<Result<Vec<_>, _>>()?;
    let videos = video_features(recordings, &episodes)?;
    let features = features_json(&videos, fps);
    if let Some(existing) = &existing {
        existing.check_features(dir, &features)?;
    }

    let staging = Staging::new(dir)?;
    if existing.is_some() {
        staging.link_existing(&[INFO_PATH, STATS_PATH, TASKS_PATH])?;
    }
    let (first_episode, first_index, file, mut tasks, mut totals) = match existing {
        Some(e) => (e.episodes, e.frames, e.next_file, e.tasks, e.stats),
        None => (0, 0, 0, Vec::new(), BTreeMap::new()),
    };
    if file >= CHUNKS_SIZE {
        return Err(ExportError::Dataset {
            path: dir.join(EPISODES_DIR),
            reason: format!("{CHUNKS_SIZE} exports fill chunk-000; export into a new dataset"),
        });
    }
    let mut rows = EpisodeRows::default();
    let mut index = first_index;
    for ((episode, replay), e) in episodes.iter().zip(&replays).zip(first_episode..) {
        let label = replay.label.clone().unwrap_or_default();
        let text = match (&options.task, label.task.is_empty()) {
            (Some(task), _) => task.clone(),
            (None, false) => label.task.clone(),
            (None, true) => DEFAULT_TASK.to_owned(),
        };
        let task_index = match tasks.iter().position(|t| *t == text) {
            Some(i) => i,
            None => {
                tasks.push(text.clone());
                tasks.len() - 1
            }
        } as i64;
        rows.add(episode, e, index, task_index, fps, text);
        rows.labels.push(label);
        index += episode.frames.len() as i64;
    }
    let data_path = format!("data/chunk-000/file-{file:03}.parquet");
    rows.data_columns()
        .write(&staging.dir.join(&data_path), Default::default())?;

    let video_stats = std::thread::scope(|scope| {
        let handles: Vec<_> = videos
            .iter()
            .map(|video| {
                let out = staging
                    .dir
                    .join(format!("videos/{}/chunk-000/file-{file:03}.mp4", video.key));
                let tracks: Vec<_> = episodes
                    .iter()
                    .zip(recordings)
                    .filter_map(|(e, path)| {
                        let track = e.cameras.iter().find(|c| c.key == video.key)?;
                        Some((path.as_path(), track))
                    })
                    .collect();
                scope.spawn(move || write_video(&out, &tracks, fps))
            })
            .collect();
        handles
            .into_iter()
            .map(|h| {
                h.join().unwrap_or_else(|_| {
                    Err(ExportError::Unusable {
                        path: PathBuf::new(),
                        reason: "the video encoder panicked".to_owned(),
                    })
                })
            })
            .collect::<Result<Vec<_>, _>>()
    })?;

    let mut episode_columns = rows.episode_columns(file);
    for (video, summary) in videos.iter().zip(&video_stats) {
        let key = &video.key;
        let n = rows.lengths.len();
        episode_columns.int64(format!("videos/{key}/chunk_index"), vec![0; n]);
        episode_columns.int64(format!("videos/{key}/file_index"), vec![file as i64; n]);
        let (from, to) = rows.video_spans(fps);
        episode_columns.float64(format!("videos/{key}/from_timestamp"), from);
        episode_columns.float64(format!("videos/{key}/to_timestamp"), to);
        let merged = summary.stats.iter().fold(Stats::new(3), |a, s| a.merge(s));
        let total = totals.get(key).map_or(merged.clone(), |t| t.merge(&merged));
        totals.insert(key.clone(), total);
    }
    episode_columns.write(
        &staging
            .dir
            .join(format!("{EPISODES_DIR}/chunk-000/file-{file:03}.parquet")),
        Default::default(),
    )?;
    for (key, stats) in &rows.stats_total() {
        let total = totals.get(key).map_or(stats.clone(), |t| t.merge(stats));
        totals.insert(key.clone(), total);
    }
    let stats_json: serde_json::Map<_, _> = totals
        .iter()
        .map(|(key, s)| {
            (
                key.clone(),
                s.to_json(key.starts_with("observation.images.")),
            )
        })
        .collect();
    staging.write_text(
        STATS_PATH,
        &serde_json::to_string_pretty(&stats_json).unwrap_or_default(),
    )?;
    write_tasks(&staging.dir.join(TASKS_PATH), &tasks)?;
    let total_episodes = first_episode + episodes.len() as i64;
    let info = json!({
        "codebase_version": CODEBASE_VERSION,
        "robot_type": ROBOT_TYPE,
        "total_episodes": total_episodes,
        "total_frames": index,
        "total_tasks": tasks.len(),
        "chunks_size": CHUNKS_SIZE,
        "data_files_size_in_mb": DATA_FILE_SIZE_MB,
        "video_files_size_in_mb": VIDEO_FILE_SIZE_MB,
        "fps": fps,
        "splits": {"train": format!("0:{total_episodes}")},
        "data_path": DATA_PATH,
        "video_path": if videos.is_empty() { None } else { Some(VIDEO_PATH) },
        "features": features,
    });
    staging.write_text(
        INFO_PATH,
        &serde_json::to_string_pretty(&info).unwrap_or_default(),
    )?;
    staging.commit()?;
    Ok(Exported {
        dir: dir.to_owned(),
        episodes: recordings
            .iter()
            .zip(first_episode..)
            .zip(&rows.lengths)
            .map(|((p, e), n)| (p.clone(), e, *n))
            .collect(),
        total_episodes,
        total_frames: index,
    })
}

/// The cameras' features: every recording must have the same cameras; each camera's size is
/// its first image's (the encoder checks the rest).
fn video_features(
    recordings: &[PathBuf],
    episodes: &[Episode<'_>],
) -> Result<Vec<VideoFeature>, ExportError> {
    let keys = |e: &Episode<'_>| e.cameras.iter().map(|c| c.key.clone()).collect::<Vec<_>>();
    let first_keys = keys(&episodes[0]);
    for (episode, path) in episodes.iter().zip(recordings) {
        if keys(episode) != first_keys {
            return Err(ExportError::Unusable {
                path: path.clone(),
                reason: format!(
                    "its cameras ({}) are not those of {} ({})",
                    keys(episode).join(", "),
                    recordings[0].display(),
                    first_keys.join(", ")
                ),
            });
        }
    }
    episodes[0]
        .cameras
        .iter()
        .map(|track| {
            let (width, height) =
                video::image_size(&track.frames[track.shown[0]].1, &recordings[0])?;
            Ok(VideoFeature {
                key: track.key.clone(),
                width,
                height,
            })
        })
        .collect()
}

/// The new episodes' frames and rows, as they are added.
#[derive(Default)]
struct EpisodeRows {
    state: Vec<f32>,
    action: Vec<f32>,
    endpoints: Vec<f32>,
    timestamp: Vec<f32>,
    frame_index: Vec<i64>,
    episode_index: Vec<i64>,
    index: Vec<i64>,
    task_index: Vec<i64>,
    /// Per episode: its index, length, first frame's `index`, task, statistics.
    episodes: Vec<i64>,
    lengths: Vec<usize>,
    from: Vec<i64>,
    tasks: Vec<String>,
    labels: Vec<EpisodeLabel>,
    stats: Vec<BTreeMap<String, Stats>>,
}

impl EpisodeRows {
    fn add(
        &mut self,
        episode: &Episode<'_>,
        e: i64,
        first: i64,
        task: i64,
        fps: u32,
        text: String,
    ) {
        let mut stats: BTreeMap<String, Stats> = vector_features()
            .iter()
            .map(|(key, names)| ((*key).to_owned(), Stats::new(names.len())))
            .chain(
                INDEX_FEATURES
                    .iter()
                    .map(|(key, _)| ((*key).to_owned(), Stats::new(1))),
            )
            .collect();
        for (k, frame) in episode.frames.iter().enumerate() {
            let t = grid_secs(k, fps) as f32;
            let i = first + k as i64;
            self.state.extend(frame.state);
            self.action.extend(frame.action);
            self.endpoints.extend(frame.endpoints);
            self.timestamp.push(t);
            self.frame_index.push(k as i64);
            self.episode_index.push(e);
            self.index.push(i);
            self.task_index.push(task);
            let widen = |v: &[f32]| v.iter().map(|&x| f64::from(x)).collect::<Vec<_>>();
            let mut push = |key: &str, values: Vec<f64>| {
                if let Some(s) = stats.get_mut(key) {
                    s.push(values);
                }
            };
            push("observation.state", widen(&frame.state));
            push("action", widen(&frame.action));
            push("observation.endpoint_pose", widen(&frame.endpoints));
            push("timestamp", vec![f64::from(t)]);
            push("frame_index", vec![k as f64]);
            push("episode_index", vec![e as f64]);
            push("index", vec![i as f64]);
            push("task_index", vec![task as f64]);
        }
        self.episodes.push(e);
        self.lengths.push(episode.frames.len());
        self.from.push(first);
        self.tasks.push(text);
        self.stats.push(stats);
    }

    /// The data file's columns, in LeRobot's order.
    fn data_columns(&mut self) -> Columns {
        let mut columns = Columns::default();
        columns.vectors("action", JOINTS, std::mem::take(&mut self.action));
        columns.vectors("observation.state", JOINTS, std::mem::take(&mut self.state));
        columns.vectors(
            "observation.endpoint_pose",
            ENDPOINTS,
            std::mem::take(&mut self.endpoints),
        );
        columns.push(
            "timestamp",
            arrow_array::Float32Array::from(std::mem::take(&mut self.timestamp)),
        );
        columns.int64("frame_index", std::mem::take(&mut self.frame_index));
        columns.int64("episode_index", std::mem::take(&mut self.episode_index));
        columns.int64("index", std::mem::take(&mut self.index));
        columns.int64("task_index", std::mem::take(&mut self.task_index));
        columns
    }

    /// Each episode's span in this export's videos, seconds: they follow one another.
    fn video_spans(&self, fps: u32) -> (Vec<f64>, Vec<f64>) {
        let mut start = 0;
        self.lengths
            .iter()
            .map(|&n| {
                let span = (grid_secs(start, fps), grid_secs(start + n, fps));
                start += n;
                span
            })
            .unzip()
    }

    /// The `meta/episodes` file's columns but the videos'.
    fn episode_columns(&self, file: usize) -> Columns {
        let n = self.episodes.len();
        let mut columns = Columns::default();
        columns.int64("episode_index", self.episodes.clone());
        let tasks: Vec<Vec<String>> = self.tasks.iter().map(|t| vec![t.clone()]).collect();
        columns.string_lists("tasks", &tasks);
        columns.int64("length", self.lengths.iter().map(|&l| l as i64).collect());
        columns.int64("data/chunk_index", vec![0; n]);
        columns.int64("data/file_index", vec![file as i64; n]);
        columns.int64("dataset_from_index", self.from.clone());
        let to = self
            .from
            .iter()
            .zip(&self.lengths)
            .map(|(f, l)| f + *l as i64)
            .collect();
        columns.int64("dataset_to_index", to);
        for key in self
            .stats
            .first()
            .map(|s| s.keys().cloned().collect::<Vec<_>>())
            .unwrap_or_default()
        {
            let of = |f: &dyn Fn(&Stats) -> Vec<f64>| {
                self.stats
                    .iter()
                    .map(|s| s.get(&key).map(f).unwrap_or_default())
                    .collect::<Vec<_>>()
            };
            for (i, name) in ["min", "max", "mean", "std"].into_iter().enumerate() {
                columns.float64_lists(
                    format!("stats/{key}/{name}"),
                    of(&|s| s.columns()[i].1.clone()),
                );
            }
            let counts = self
                .stats
                .iter()
                .map(|s| vec![s.get(&key).map_or(0, |s| s.count() as i64)])
                .collect();
            columns.int64_lists(format!("stats/{key}/count"), counts);
        }
        // Embody's labels, beside LeRobot's columns: the operator's note and, for a
        // reproduction, whether it succeeded (null where not judged).
        let notes: Vec<String> = self.labels.iter().map(|l| l.note.clone()).collect();
        columns.strings("note", &notes);
        columns.bools("success", self.labels.iter().map(|l| l.success).collect());
        columns.int64("meta/episodes/chunk_index", vec![0; n]);
        columns.int64("meta/episodes/file_index", vec![file as i64; n]);
        columns
    }

    /// The new episodes' statistics, merged, per feature.
    fn stats_total(&self) -> BTreeMap<String, Stats> {
        let mut total: BTreeMap<String, Stats> = BTreeMap::new();
        for episode in &self.stats {
            for (key, s) in episode {
                let merged = total.get(key).map_or(s.clone(), |t| t.merge(s));
                total.insert(key.clone(), merged);
            }
        }
        total
    }
}
