//! The session's demonstrations: recording them, the demonstrations folder they go into (its
//! listing, renames, deletions, imports), and their export as a LeRobot dataset.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use embody_lbd::Task;
use embody_robot::{ExportOptions, Exported, Recording, export_lerobot};
use nalgebra::Point3;

use super::recording::RecordingThread;
use super::{DemoLibrary, Pending, RecordRequest, Session, SessionError};

impl Session {
    /// Starts recording; [`Self::stop_recording`] finishes the files, and the [`Pending`]
    /// gets the recording then (or the error that ended it early).
    pub fn start_recording(
        &self,
        request: &RecordRequest,
    ) -> Result<Pending<Recording>, SessionError> {
        let mut recording = self.recording.lock();
        if recording.as_ref().is_some_and(|r| !r.is_finished()) {
            return Err(SessionError::Busy {
                running: "a recording",
            });
        }
        if let Some(ended) = recording.take() {
            ended.finish();
        }
        let (thread, pending) = RecordingThread::start(&self.ctx, request)?;
        *recording = Some(thread);
        Ok(pending)
    }

    /// Stops recording and waits until the files are finished.
    pub fn stop_recording(&self) -> Result<(), SessionError> {
        let thread = self
            .recording
            .lock()
            .take()
            .ok_or(SessionError::NotRunning { what: "recording" })?;
        thread.finish();
        Ok(())
    }

    /// Records a demonstration of the library's task into its folder, under the next free
    /// name, with the task's frames `frames` gives (the others from the robot) and the
    /// operator's `note` in its label.
    pub fn record_demonstration(
        &self,
        frames: Vec<(String, Point3<f64>)>,
        note: &str,
    ) -> Result<Pending<Recording>, SessionError> {
        let library = self.library();
        std::fs::create_dir_all(&library.dir)
            .map_err(|e| SessionError::File(format!("{}: {e}", library.dir.display())))?;
        self.start_recording(&RecordRequest {
            task: library.task.clone(),
            frames,
            note: note.to_owned(),
            ..RecordRequest::new(library.next_recording())
        })
    }

    /// Exports the listed demonstrations' recordings (those with their MCAP beside them) as
    /// episodes of the LeRobot dataset at `out`, on a thread of its own.
    pub fn export_demos_lerobot(
        &self,
        out: &Path,
        options: ExportOptions,
    ) -> Result<Pending<Exported>, SessionError> {
        let recordings: Vec<PathBuf> = self
            .library()
            .entries
            .iter()
            .filter_map(|e| e.mcap.clone())
            .collect();
        if recordings.is_empty() {
            return Err(SessionError::Request(
                "no demonstration listed has its recording (MCAP) beside it".to_owned(),
            ));
        }
        let (resolver, pending) = Pending::new("the export", &self.ctx.board);
        let out = out.to_owned();
        std::thread::Builder::new()
            .name("embody-export".to_owned())
            .spawn(move || {
                let result = export_lerobot(&recordings, &out, &options)
                    .map_err(|e| SessionError::File(e.to_string()));
                resolver.resolve(result);
            })
            .map_err(|e| SessionError::File(format!("starting the export: {e}")))?;
        Ok(pending)
    }

    /// The demonstrations folder as it is now (a snapshot: later changes make a new one).
    pub fn library(&self) -> Arc<DemoLibrary> {
        Arc::clone(&self.ctx.library.lock())
    }

    /// Opens `dir` as the demonstrations folder of `task` (a missing folder is empty until the
    /// first recording makes it). On an error the folder is still the session's, empty.
    pub fn open_library(&self, dir: &Path, task: Task) -> Result<(), SessionError> {
        let (library, result) = match DemoLibrary::open(dir, task.clone()) {
            Ok(library) => (library, Ok(())),
            Err(e) => (DemoLibrary::new(dir, task), Err(SessionError::File(e))),
        };
        *self.ctx.library.lock() = Arc::new(library);
        self.ctx.board.changed();
        result
    }

    /// Reads the demonstrations folder again.
    pub fn refresh_library(&self) -> Result<(), SessionError> {
        self.edit_library(DemoLibrary::refresh)
    }

    /// Renames demonstration `index` (its CSV and its recording).
    pub fn rename_demo(&self, index: usize, new_name: &str) -> Result<(), SessionError> {
        self.edit_library(|library| library.rename(index, new_name))
    }

    /// Deletes demonstration `index` and its recording.
    pub fn delete_demo(&self, index: usize) -> Result<(), SessionError> {
        self.edit_library(|library| library.delete(index))
    }

    /// Copies the demonstrations of `from` into the folder; returns how many.
    pub fn import_demos(&self, from: &Path) -> Result<usize, SessionError> {
        self.edit_library(|library| library.import(from))
    }

    fn edit_library<T>(
        &self,
        edit: impl FnOnce(&mut DemoLibrary) -> Result<T, String>,
    ) -> Result<T, SessionError> {
        let result = edit(Arc::make_mut(&mut self.ctx.library.lock()));
        self.ctx.board.changed();
        result.map_err(SessionError::File)
    }
}
