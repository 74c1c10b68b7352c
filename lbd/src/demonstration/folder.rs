//! Folders of demonstration files: listed in one order (names, numbers compared as numbers)
//! for every reader of a folder, the panel's library included, read and written.

use std::cmp::Ordering;
use std::path::{Path, PathBuf};

use super::csv_read::{ReadSettings, ReadWarning, read_demonstration_for};
use super::csv_write::write_demonstration;
use super::file_error::DemonstrationFileError;
use super::samples::Demonstration;
use crate::task::Task;

/// The demonstrations of a folder.
#[derive(Clone, Debug)]
pub struct DemonstrationFolder {
    /// The demonstrations, in name order.
    pub demonstrations: Vec<Demonstration>,
    /// What the reader changed or skipped, file by file.
    pub warnings: Vec<ReadWarning>,
}

/// Reads every `.csv` file of a folder as demonstrations of the default task
/// ([`read_demonstration_folder_for`]).
pub fn read_demonstration_folder(
    dir: &Path,
    settings: &ReadSettings,
) -> Result<DemonstrationFolder, DemonstrationFileError> {
    read_demonstration_folder_for(&Task::grab_and_place(), dir, settings)
}

/// One `.csv` entry of a demonstrations folder.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FolderEntry {
    /// Its path.
    pub path: PathBuf,
    /// Why it is no readable file (a symlink loop, a dangling link, a folder); `None` for a file.
    pub unreadable: Option<String>,
}

/// Every `.csv` entry of `dir`, in name order, numbers compared as numbers (`1.csv, 2.csv, …,
/// 10.csv`): the one order the panel lists a folder in and the reader reads it in.
pub fn list_demonstration_folder(dir: &Path) -> Result<Vec<FolderEntry>, DemonstrationFileError> {
    let io = |source| DemonstrationFileError::Io {
        path: dir.to_owned(),
        source,
    };
    let mut entries = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(io)? {
        let path = entry.map_err(io)?.path();
        if path.extension().is_none_or(|e| e != "csv") {
            continue;
        }
        // `metadata` follows links, so a loop or a dangling link is an error here, not a non-file.
        let unreadable = match std::fs::metadata(&path) {
            Ok(meta) if meta.is_file() => None,
            Ok(_) => Some("not a file".to_owned()),
            Err(e) => Some(e.to_string()),
        };
        entries.push(FolderEntry { path, unreadable });
    }
    entries.sort_by(|a, b| natural_cmp(&a.path.to_string_lossy(), &b.path.to_string_lossy()));
    Ok(entries)
}

/// Reads every `.csv` file of a folder as demonstrations of `task`, in the order of
/// [`list_demonstration_folder`]. A `.csv` entry that is not a readable file is skipped with a
/// [`ReadWarning::Skipped`].
pub fn read_demonstration_folder_for(
    task: &Task,
    dir: &Path,
    settings: &ReadSettings,
) -> Result<DemonstrationFolder, DemonstrationFileError> {
    let (files, skipped): (Vec<FolderEntry>, Vec<FolderEntry>) = list_demonstration_folder(dir)?
        .into_iter()
        .partition(|e| e.unreadable.is_none());
    if files.is_empty() {
        return Err(DemonstrationFileError::EmptyFolder(dir.to_owned()));
    }
    let mut warnings: Vec<ReadWarning> = skipped
        .into_iter()
        .filter_map(|e| {
            let reason = e.unreadable?;
            Some(ReadWarning::Skipped {
                path: e.path,
                reason,
            })
        })
        .collect();
    let mut demonstrations = Vec::with_capacity(files.len());
    for file in &files {
        let read = read_demonstration_for(task, &file.path, settings)?;
        demonstrations.push(read.demonstration);
        warnings.extend(read.warning);
    }
    Ok(DemonstrationFolder {
        demonstrations,
        warnings,
    })
}

/// Writes each demonstration to `dir/<name>.csv`, creating the folder.
pub fn write_demonstration_folder(
    dir: &Path,
    demos: &[Demonstration],
) -> Result<(), DemonstrationFileError> {
    std::fs::create_dir_all(dir).map_err(|source| DemonstrationFileError::Io {
        path: dir.to_owned(),
        source,
    })?;
    for demo in demos {
        write_demonstration(&dir.join(format!("{}.csv", demo.name())), demo)?;
    }
    Ok(())
}

/// Compares strings with runs of digits taken as numbers, so `2` comes before `10`.
fn natural_cmp(a: &str, b: &str) -> Ordering {
    let (mut a, mut b) = (a, b);
    loop {
        let (Some(ca), Some(cb)) = (a.chars().next(), b.chars().next()) else {
            return a.len().cmp(&b.len());
        };
        let ordering = if ca.is_ascii_digit() && cb.is_ascii_digit() {
            let ea = a.find(|c: char| !c.is_ascii_digit()).unwrap_or(a.len());
            let eb = b.find(|c: char| !c.is_ascii_digit()).unwrap_or(b.len());
            let (na, nb) = (
                a[..ea].trim_start_matches('0'),
                b[..eb].trim_start_matches('0'),
            );
            let o = na.len().cmp(&nb.len()).then_with(|| na.cmp(nb));
            (a, b) = (&a[ea..], &b[eb..]);
            o
        } else {
            (a, b) = (&a[ca.len_utf8()..], &b[cb.len_utf8()..]);
            ca.cmp(&cb)
        };
        if ordering != Ordering::Equal {
            return ordering;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::demonstration::fixtures::line_demo;

    #[test]
    fn folders_load_in_numeric_order() {
        let dir = tempfile::tempdir().unwrap();
        let demos: Vec<_> = ["10", "2", "1"].iter().map(|n| line_demo(n, 4)).collect();
        write_demonstration_folder(dir.path(), &demos).unwrap();
        std::fs::write(dir.path().join("notes.txt"), "not a demo").unwrap();
        let folder = read_demonstration_folder(dir.path(), &ReadSettings::default()).unwrap();
        let names: Vec<_> = folder
            .demonstrations
            .iter()
            .map(|d| d.name().to_owned())
            .collect();
        assert_eq!(names, ["1", "2", "10"]);
        assert_eq!(folder.warnings, []);
    }

    #[test]
    fn the_listing_is_in_numeric_order_with_what_is_no_file() {
        let dir = tempfile::tempdir().unwrap();
        let demos: Vec<_> = ["10", "2"].iter().map(|n| line_demo(n, 4)).collect();
        write_demonstration_folder(dir.path(), &demos).unwrap();
        std::fs::create_dir(dir.path().join("3.csv")).unwrap();
        std::fs::write(dir.path().join("1.txt"), "not a demo").unwrap();
        let listed = list_demonstration_folder(dir.path()).unwrap();
        let entry = |name: &str, unreadable: Option<&str>| FolderEntry {
            path: dir.path().join(name),
            unreadable: unreadable.map(str::to_owned),
        };
        assert_eq!(
            listed,
            [
                entry("2.csv", None),
                entry("3.csv", Some("not a file")),
                entry("10.csv", None)
            ]
        );
        let missing = list_demonstration_folder(&dir.path().join("gone")).unwrap_err();
        assert!(matches!(missing, DemonstrationFileError::Io { .. }));
    }

    #[cfg(unix)]
    #[test]
    fn unreadable_entries_are_skipped_with_a_reason() {
        // The fuzzer's case (issue 15): `a.csv -> b.csv -> a.csv` was skipped without a word.
        let dir = tempfile::tempdir().unwrap();
        write_demonstration_folder(dir.path(), &[line_demo("1", 4)]).unwrap();
        std::os::unix::fs::symlink("b.csv", dir.path().join("a.csv")).unwrap();
        std::os::unix::fs::symlink("a.csv", dir.path().join("b.csv")).unwrap();
        std::os::unix::fs::symlink("gone.csv", dir.path().join("c.csv")).unwrap();
        std::fs::create_dir(dir.path().join("d.csv")).unwrap();
        let folder = read_demonstration_folder(dir.path(), &ReadSettings::default()).unwrap();
        assert_eq!(folder.demonstrations.len(), 1);
        let skipped: Vec<String> = folder
            .warnings
            .iter()
            .map(|w| {
                w.to_string()
                    .strip_prefix(&dir.path().display().to_string())
                    .unwrap()
                    .to_owned()
            })
            .collect();
        assert_eq!(skipped.len(), 4, "{skipped:?}");
        assert!(skipped[0].starts_with("/a.csv: skipped: Too many levels of symbolic links"));
        assert!(skipped[1].starts_with("/b.csv: skipped: Too many levels of symbolic links"));
        assert!(skipped[2].starts_with("/c.csv: skipped: No such file"));
        assert_eq!(skipped[3], "/d.csv: skipped: not a file");
    }

    #[test]
    fn natural_order() {
        let mut v = vec!["demo10", "demo2", "demo1b", "demo1a", "a"];
        v.sort_by(|a, b| natural_cmp(a, b));
        assert_eq!(v, ["a", "demo1a", "demo1b", "demo2", "demo10"]);
    }
}
