//! Which file each episode goes in, as LeRobot splits a dataset: a data or video file takes
//! episodes until the next would take it past its size (`data_files_size_in_mb`,
//! `video_files_size_in_mb` in `meta/info.json`), an episode is never split across files, and a
//! chunk folder holds `chunks_size` files before the next chunk is begun.

use std::path::Path;

use super::error::{ExportError, io};

/// LeRobot's defaults (`lerobot.datasets.utils`).
const DEFAULT_CHUNKS_SIZE: usize = 1000;
const DEFAULT_DATA_FILE_SIZE_MB: f64 = 100.0;
const DEFAULT_VIDEO_FILE_SIZE_MB: f64 = 200.0;

/// How a dataset's files are split: what `meta/info.json` says of them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FileSizes {
    /// Files per chunk folder. Default 1000.
    pub chunks_size: usize,
    /// The size a data file grows to, megabytes (10^6 bytes), before the next is begun. Default
    /// 100.
    pub data_mb: f64,
    /// The same for each camera's video files. Default 200.
    pub video_mb: f64,
}

impl Default for FileSizes {
    fn default() -> Self {
        Self {
            chunks_size: DEFAULT_CHUNKS_SIZE,
            data_mb: DEFAULT_DATA_FILE_SIZE_MB,
            video_mb: DEFAULT_VIDEO_FILE_SIZE_MB,
        }
    }
}

/// A file's place: `chunk-CCC/file-FFF`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord)]
pub(super) struct FileIndex {
    pub(super) chunk: usize,
    pub(super) file: usize,
}

impl FileIndex {
    /// The file after this one: the next in its chunk, or the first of the next chunk.
    pub(super) fn next(self, chunks_size: usize) -> Self {
        if self.file + 1 >= chunks_size {
            Self {
                chunk: self.chunk + 1,
                file: 0,
            }
        } else {
            Self {
                chunk: self.chunk,
                file: self.file + 1,
            }
        }
    }

    /// `chunk-CCC/file-FFF.<extension>` under `folder`, as LeRobot's path templates make it.
    pub(super) fn path(self, folder: &str, extension: &str) -> String {
        format!(
            "{folder}/chunk-{:03}/file-{:03}.{extension}",
            self.chunk, self.file
        )
    }
}

/// Each episode's file, given each one's size in bytes: from `first` on, a new file whenever
/// the next episode would take the current one past `limit_mb` (an episode larger than that
/// fills a file alone).
pub(super) fn assign_files(
    first: FileIndex,
    sizes_bytes: &[u64],
    limit_mb: f64,
    chunks_size: usize,
) -> Vec<FileIndex> {
    let limit = limit_mb * 1e6;
    let mut current = first;
    let mut in_current = 0_u64;
    sizes_bytes
        .iter()
        .map(|&size| {
            if in_current > 0 && (in_current + size) as f64 > limit {
                current = current.next(chunks_size);
                in_current = 0;
            }
            in_current += size;
            current
        })
        .collect()
}

/// The place after the last `chunk-CCC/file-FFF.*` of `dir`'s data, episodes and videos:
/// where an export that leaves the dataset's files as they are begins; the first place of a new
/// dataset.
pub(super) fn first_free(dir: &Path, chunks_size: usize) -> Result<FileIndex, ExportError> {
    let mut folders = vec![dir.join("data"), dir.join("meta/episodes")];
    let videos = dir.join("videos");
    if videos.exists() {
        for entry in std::fs::read_dir(&videos).map_err(io(&videos))? {
            folders.push(entry.map_err(io(&videos))?.path());
        }
    }
    let mut last: Option<FileIndex> = None;
    for folder in folders.iter().filter(|f| f.is_dir()) {
        for chunk in std::fs::read_dir(folder).map_err(io(folder))? {
            let chunk = chunk.map_err(io(folder))?.path();
            let Some(chunk_index) = numbered(&chunk, "chunk-") else {
                continue;
            };
            for file in std::fs::read_dir(&chunk).map_err(io(&chunk))? {
                let file = file.map_err(io(&chunk))?.path();
                if let Some(file_index) = numbered(&file, "file-") {
                    let index = FileIndex {
                        chunk: chunk_index,
                        file: file_index,
                    };
                    last = last.max(Some(index));
                }
            }
        }
    }
    Ok(last.map_or_else(FileIndex::default, |l| l.next(chunks_size)))
}

/// `NNN` of a path named `<prefix>NNN` or `<prefix>NNN.<extension>`.
fn numbered(path: &Path, prefix: &str) -> Option<usize> {
    let name = path.file_name()?.to_str()?;
    let number = name.strip_prefix(prefix)?;
    let number = number.split_once('.').map_or(number, |(n, _)| n);
    number.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn episodes_fill_a_file_up_to_its_size_then_the_next_and_chunks_roll_over() {
        let first = FileIndex::default();
        let at = |chunk, file| FileIndex { chunk, file };
        // 1 MB files, 2 to a chunk: 0.4 + 0.4 fit, a third would not; 1.5 fills one alone.
        let files = assign_files(first, &[400_000, 400_000, 400_000, 1_500_000, 100], 1.0, 2);
        assert_eq!(files, [at(0, 0), at(0, 0), at(0, 1), at(1, 0), at(1, 1)]);
        assert_eq!(at(0, 999).next(1000), at(1, 0));
        assert_eq!(
            at(3, 4).path("data", "parquet"),
            "data/chunk-003/file-004.parquet"
        );
    }

    #[test]
    fn the_first_free_place_is_past_every_file_of_the_dataset() {
        let dir = tempfile::tempdir().unwrap();
        assert_eq!(first_free(dir.path(), 2).unwrap(), FileIndex::default());
        for path in [
            "data/chunk-000/file-001.parquet",
            "meta/episodes/chunk-000/file-000.parquet",
            "videos/observation.images.head/chunk-001/file-000.mp4",
        ] {
            let path = dir.path().join(path);
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(path, b"").unwrap();
        }
        let free = first_free(dir.path(), 2).unwrap();
        assert_eq!(free, FileIndex { chunk: 1, file: 1 });
    }
}
