//! The demonstrations folder: every CSV in it, loaded or with the error that stopped it, and
//! the operator's file operations on them (rename, delete, import).

use std::path::{Path, PathBuf};

use embody_lbd::{
    Demonstration, DemonstrationFileError, FolderEntry, ReadSettings, Task,
    list_demonstration_folder, read_demonstration_for,
};

/// One demonstration file.
#[derive(Clone, Debug)]
pub struct DemoEntry {
    /// The file stem.
    pub name: String,
    /// The file.
    pub csv: PathBuf,
    /// The recording it came from, when it is beside it.
    pub mcap: Option<PathBuf>,
    /// The demonstration, or why it does not load (file:line:column).
    pub loaded: Result<Demonstration, String>,
    /// Its hand path for the plots, decimated once here rather than every frame.
    pub curves: HandCurves,
}

/// Points per curve in the demonstration plots at most.
const CURVE_POINTS: usize = 400;

/// A demonstration's hand x, y and z against time, seconds, decimated for plotting.
pub type HandCurves = [Vec<[f64; 2]>; 3];

/// `demo`'s hand path against `time_of(sample)`.
pub fn hand_curves(demo: &Demonstration, time_of: impl Fn(usize) -> f64) -> HandCurves {
    let stride = demo.len().div_ceil(CURVE_POINTS).max(1);
    std::array::from_fn(|axis| {
        (0..demo.len())
            .step_by(stride)
            .map(|i| [time_of(i), demo.hand_in_base(i)[axis]])
            .collect()
    })
}

/// The demonstrations of one folder, in name order (numbers compared as numbers), each read as a demonstration of the task:
/// the task the workstation records and trains.
#[derive(Clone, Debug, Default)]
pub struct DemoLibrary {
    /// The folder.
    pub dir: PathBuf,
    /// The task its demonstrations are read as.
    pub task: Task,
    /// Each CSV in it.
    pub entries: Vec<DemoEntry>,
}

impl DemoLibrary {
    /// The library of `dir` for `task`, nothing read yet.
    pub fn new(dir: &Path, task: Task) -> Self {
        Self {
            dir: dir.to_owned(),
            task,
            entries: Vec::new(),
        }
    }

    /// Reads every CSV in `dir` (a missing folder is an empty library; it is made on the first
    /// recording).
    pub fn open(dir: &Path, task: Task) -> Result<Self, String> {
        let mut library = Self::new(dir, task);
        library.refresh()?;
        Ok(library)
    }

    /// Reads the folder again.
    pub fn refresh(&mut self) -> Result<(), String> {
        self.entries.clear();
        // lbd's listing, so the panel and `embody lbd train` order a folder alike.
        let listing = match list_demonstration_folder(&self.dir) {
            Ok(listing) => listing,
            Err(DemonstrationFileError::Io { source, .. })
                if source.kind() == std::io::ErrorKind::NotFound =>
            {
                return Ok(());
            }
            Err(e) => return Err(e.to_string()),
        };
        for FolderEntry {
            path: csv,
            unreadable,
        } in listing
        {
            let name = csv
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            let mcap = Some(csv.with_extension("mcap")).filter(|m| m.exists());
            let loaded = match unreadable {
                Some(reason) => Err(format!("{}: {reason}", csv.display())),
                None => read_demonstration_for(&self.task, &csv, &ReadSettings::default())
                    .map(|read| read.demonstration)
                    .map_err(|e| e.to_string()),
            };
            let curves = loaded.as_ref().map_or_else(
                |_| HandCurves::default(),
                |demo| hand_curves(demo, |i| demo.time()[i] - demo.time()[0]),
            );
            self.entries.push(DemoEntry {
                name,
                csv,
                mcap,
                loaded,
                curves,
            });
        }
        Ok(())
    }

    /// The demonstrations that loaded.
    pub fn loaded(&self) -> Vec<Demonstration> {
        self.entries
            .iter()
            .filter_map(|e| e.loaded.as_ref().ok().cloned())
            .collect()
    }

    /// A fresh file name for a new recording: `demo-NNN.mcap`, after the highest number used.
    pub fn next_recording(&self) -> PathBuf {
        let used = self
            .entries
            .iter()
            .filter_map(|e| e.name.strip_prefix("demo-")?.parse::<u32>().ok())
            .max()
            .map_or(1, |n| n + 1);
        self.dir.join(format!("demo-{used:03}.mcap"))
    }

    /// Renames entry `index` (its CSV and its recording) to `new_name`.
    pub fn rename(&mut self, index: usize, new_name: &str) -> Result<(), String> {
        let entry = self.entries.get(index).ok_or("no such demonstration")?;
        let new_name = new_name.trim();
        if new_name.is_empty() || new_name.contains(['/', '\\']) || new_name.starts_with('.') {
            return Err(format!("`{new_name}` is not a file name"));
        }
        let csv = self.dir.join(format!("{new_name}.csv"));
        if csv.exists() {
            return Err(format!("{} exists already", csv.display()));
        }
        std::fs::rename(&entry.csv, &csv).map_err(|e| format!("{}: {e}", entry.csv.display()))?;
        if let Some(mcap) = &entry.mcap {
            let to = self.dir.join(format!("{new_name}.mcap"));
            std::fs::rename(mcap, &to).map_err(|e| format!("{}: {e}", mcap.display()))?;
        }
        self.refresh()
    }

    /// Deletes entry `index` and its recording.
    pub fn delete(&mut self, index: usize) -> Result<(), String> {
        let entry = self.entries.get(index).ok_or("no such demonstration")?;
        for file in std::iter::once(&entry.csv).chain(&entry.mcap) {
            std::fs::remove_file(file).map_err(|e| format!("{}: {e}", file.display()))?;
        }
        self.refresh()
    }

    /// Copies every CSV (and the recording beside it) of `from` into this folder; a name taken
    /// already is an error and nothing of that file is copied.
    pub fn import(&mut self, from: &Path) -> Result<usize, String> {
        let source = Self::open(from, self.task.clone())?;
        std::fs::create_dir_all(&self.dir).map_err(|e| format!("{}: {e}", self.dir.display()))?;
        let mut copied = 0;
        let mut taken = Vec::new();
        for entry in &source.entries {
            let csv = self.dir.join(format!("{}.csv", entry.name));
            if csv.exists() {
                taken.push(entry.name.clone());
                continue;
            }
            for (from, to) in std::iter::once((&entry.csv, csv.clone())).chain(
                entry
                    .mcap
                    .iter()
                    .map(|m| (m, self.dir.join(format!("{}.mcap", entry.name)))),
            ) {
                std::fs::copy(from, &to).map_err(|e| format!("{}: {e}", from.display()))?;
            }
            copied += 1;
        }
        self.refresh()?;
        if taken.is_empty() {
            Ok(copied)
        } else {
            Err(format!(
                "imported {copied}; left out, the name is taken: {}",
                taken.join(", ")
            ))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = "time,right_x,right_y,right_z,right_grip,p_o_x,p_o_y,p_o_z,p_f_x,p_f_y,p_f_z\n\
        0,0.6,-0.2,0.1,0,0.65,-0.2,-0.17,0.55,-0.4,-0.2\n\
        0.01,0.6,-0.2,0.0,1,0.65,-0.2,-0.17,0.55,-0.4,-0.2\n\
        0.02,0.6,-0.3,0.1,0,0.65,-0.2,-0.17,0.55,-0.4,-0.2\n";

    #[test]
    fn a_bad_file_is_listed_with_its_error_beside_the_good_ones() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("demo-001.csv"), GOOD).unwrap();
        std::fs::write(dir.path().join("demo-002.csv"), GOOD.replace("0.55", "x")).unwrap();
        let library = DemoLibrary::open(dir.path(), Task::default()).unwrap();
        assert_eq!(library.entries.len(), 2);
        assert!(library.entries[0].loaded.is_ok());
        let error = library.entries[1].loaded.as_ref().unwrap_err();
        assert!(error.contains("demo-002.csv:2:"), "{error}");
        assert_eq!(library.loaded().len(), 1);
        assert_eq!(library.next_recording(), dir.path().join("demo-003.mcap"));
    }

    #[test]
    fn the_folder_is_listed_in_the_order_training_reads_it() {
        let dir = tempfile::tempdir().unwrap();
        for name in ["10", "9", "demo-2", "demo-10"] {
            std::fs::write(dir.path().join(format!("{name}.csv")), GOOD).unwrap();
        }
        std::fs::create_dir(dir.path().join("11.csv")).unwrap();
        let library = DemoLibrary::open(dir.path(), Task::default()).unwrap();
        let names: Vec<&str> = library.entries.iter().map(|e| e.name.as_str()).collect();
        assert_eq!(names, ["9", "10", "11", "demo-2", "demo-10"]);
        let error = library.entries[2].loaded.as_ref().unwrap_err();
        assert!(error.ends_with("11.csv: not a file"), "{error}");
        let read =
            embody_lbd::read_demonstration_folder(dir.path(), &ReadSettings::default()).unwrap();
        let read: Vec<&str> = read.demonstrations.iter().map(|d| d.name()).collect();
        assert_eq!(read, ["9", "10", "demo-2", "demo-10"]);
    }

    #[test]
    fn rename_delete_and_import_move_the_csv_and_its_recording_together() {
        let dir = tempfile::tempdir().unwrap();
        let other = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("a.csv"), GOOD).unwrap();
        std::fs::write(dir.path().join("a.mcap"), b"not read here").unwrap();
        let mut library = DemoLibrary::open(dir.path(), Task::default()).unwrap();
        library.rename(0, "b").unwrap();
        assert!(dir.path().join("b.mcap").exists() && !dir.path().join("a.csv").exists());
        assert!(library.rename(0, "../escape").is_err());

        std::fs::write(other.path().join("b.csv"), GOOD).unwrap();
        std::fs::write(other.path().join("c.csv"), GOOD).unwrap();
        let error = library.import(other.path()).unwrap_err();
        assert!(
            error.contains("imported 1") && error.contains('b'),
            "{error}"
        );
        assert_eq!(library.entries.len(), 2);

        library.delete(0).unwrap();
        assert!(!dir.path().join("b.csv").exists() && !dir.path().join("b.mcap").exists());
        assert_eq!(library.entries.len(), 1);
    }
}
