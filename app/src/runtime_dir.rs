//! A private runtime directory when the environment names none (`XDG_RUNTIME_DIR` unset, as
//! under `su`, in a container, or Xvfb started from a script): otherwise each probe of Wayland
//! (libwayland-client, loaded by wgpu's GL backend and by Mesa) prints "error: XDG_RUNTIME_DIR
//! is invalid or not set in the environment." before the window opens.
//!
//! Edition 2024 makes `std::env::set_var` unsafe (another thread may read the environment at
//! the same time) and the workspace denies unsafe code, so `embody` runs itself again with the
//! variable set: `exec` replaces the process before any thread or library has started, and a
//! new process's environment is what `Command` safely gives it.

use std::ffi::OsString;
use std::os::unix::fs::{DirBuilderExt as _, MetadataExt as _};
use std::os::unix::process::CommandExt as _;
use std::path::{Path, PathBuf};
use std::process::Command;

const VARIABLE: &str = "XDG_RUNTIME_DIR";

/// Runs `embody` again with a private runtime directory when there is none; returns (to be
/// logged) why it could not, or `None` when there was one already.
pub(crate) fn ensure() -> Option<String> {
    if std::env::var_os(VARIABLE).is_some_and(|dir| Path::new(&dir).is_dir()) {
        return None;
    }
    let dir = match private_dir() {
        Ok(dir) => dir,
        Err(e) => return Some(format!("no {VARIABLE}, and no private one: {e}")),
    };
    let exe = match std::env::current_exe() {
        Ok(exe) => exe,
        Err(e) => return Some(format!("no {VARIABLE}, and running again failed: {e}")),
    };
    let mut args = std::env::args_os();
    let arg0 = args.next().unwrap_or_else(|| OsString::from("embody"));
    // Returns only when it failed.
    let error = Command::new(exe)
        .arg0(arg0)
        .args(args)
        .env(VARIABLE, &dir)
        .exec();
    Some(format!(
        "no {VARIABLE}, and running again with {} failed: {error}",
        dir.display()
    ))
}

/// `embody-runtime-<uid>` in the temporary folder, made if need be: this user's alone (mode
/// 0700, owned by them, not a link), as the runtime directory's specification asks.
fn private_dir() -> std::io::Result<PathBuf> {
    let uid = std::fs::metadata("/proc/self")?.uid();
    let dir = std::env::temp_dir().join(format!("embody-runtime-{uid}"));
    match std::fs::DirBuilder::new().mode(0o700).create(&dir) {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
        Err(e) => return Err(e),
    }
    let found = std::fs::symlink_metadata(&dir)?;
    if !found.is_dir() || found.uid() != uid || found.mode() & 0o077 != 0 {
        return Err(std::io::Error::other(format!(
            "{} is not a folder of this user's alone",
            dir.display()
        )));
    }
    Ok(dir)
}
