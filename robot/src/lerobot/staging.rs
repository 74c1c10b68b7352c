//! Writing a dataset where nothing is seen half-written: everything goes into a staging folder
//! beside the dataset (the dataset's files that stay as they are hard-linked in, never copied or
//! changed), which takes the dataset's place by renames at the end. A failed export removes its
//! staging folder and leaves the dataset as it was.

use std::path::{Path, PathBuf};

use super::error::{ExportError, io};

/// A staging folder, removed on drop unless it was put in place.
pub(super) struct Staging {
    /// The folder being written.
    pub(super) dir: PathBuf,
    /// The dataset it becomes.
    target: PathBuf,
    done: bool,
}

/// A name beside `target` that no other export uses: `.<name>.<what>-<pid>-<nanos>`.
fn sibling(target: &Path, what: &str) -> PathBuf {
    let name = target
        .file_name()
        .map_or_else(|| "dataset".into(), |n| n.to_string_lossy());
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap_or_default()
        .as_nanos();
    let file = format!(".{name}.{what}-{}-{nanos}", std::process::id());
    target.with_file_name(file)
}

impl Staging {
    /// A new, empty staging folder for `target`.
    pub(super) fn new(target: &Path) -> Result<Self, ExportError> {
        let dir = sibling(target, "export");
        std::fs::create_dir_all(&dir).map_err(io(&dir))?;
        Ok(Self {
            dir,
            target: target.to_owned(),
            done: false,
        })
    }

    /// Hard-links every file of the dataset into the staging folder, but those in `rewritten`
    /// (relative paths), which the export writes anew.
    pub(super) fn link_existing(&self, rewritten: &[&str]) -> Result<(), ExportError> {
        let mut folders = vec![self.target.clone()];
        while let Some(folder) = folders.pop() {
            for entry in std::fs::read_dir(&folder).map_err(io(&folder))? {
                let path = entry.map_err(io(&folder))?.path();
                let relative = path.strip_prefix(&self.target).unwrap_or(&path);
                let staged = self.dir.join(relative);
                if path.is_dir() {
                    std::fs::create_dir_all(&staged).map_err(io(&staged))?;
                    folders.push(path);
                } else if !rewritten.iter().any(|r| Path::new(r) == relative) {
                    std::fs::hard_link(&path, &staged).map_err(io(&staged))?;
                }
            }
        }
        Ok(())
    }

    /// Writes `text` to `relative` in the staging folder, synced.
    pub(super) fn write_text(&self, relative: &str, text: &str) -> Result<(), ExportError> {
        let path = self.dir.join(relative);
        if let Some(folder) = path.parent() {
            std::fs::create_dir_all(folder).map_err(io(folder))?;
        }
        std::fs::write(&path, text).map_err(io(&path))?;
        std::fs::File::open(&path)
            .and_then(|f| f.sync_all())
            .map_err(io(&path))
    }

    /// Puts the staging folder in the dataset's place (the old one, if any, moved aside first
    /// and removed after).
    pub(super) fn commit(mut self) -> Result<(), ExportError> {
        if self.target.exists() {
            let old = sibling(&self.target, "old");
            std::fs::rename(&self.target, &old).map_err(io(&self.target))?;
            if let Err(source) = std::fs::rename(&self.dir, &self.target) {
                // Put the dataset back as it was.
                let _ = std::fs::rename(&old, &self.target);
                return Err(ExportError::Io {
                    path: self.target.clone(),
                    source,
                });
            }
            self.done = true;
            std::fs::remove_dir_all(&old).map_err(io(&old))
        } else {
            std::fs::rename(&self.dir, &self.target).map_err(io(&self.target))?;
            self.done = true;
            Ok(())
        }
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        if !self.done {
            // Nothing of a failed export stays behind; the dataset itself was never touched.
            let _ = std::fs::remove_dir_all(&self.dir);
        }
    }
}
