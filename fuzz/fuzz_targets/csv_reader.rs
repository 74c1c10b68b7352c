//! The demonstration CSV reader on any bytes: it never panics, and what it reads writes back to a
//! file that reads as the same demonstration.

#![no_main]

use std::path::PathBuf;
use std::sync::OnceLock;

use embody_lbd::{ReadSettings, read_demonstration, write_demonstration};
use libfuzzer_sys::fuzz_target;

/// The reader takes a path: one scratch folder per fuzzing process.
fn scratch() -> &'static PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        tempfile::Builder::new()
            .prefix("embody-fuzz-csv")
            .tempdir()
            .map(tempfile::TempDir::keep)
            .unwrap_or_else(|e| panic!("a scratch folder: {e}"))
    })
}

fuzz_target!(|data: &[u8]| {
    let path = scratch().join("demo.csv");
    std::fs::write(&path, data).unwrap_or_else(|e| panic!("{e}"));
    let settings = ReadSettings::default();
    let Ok(read) = read_demonstration(&path, &settings) else {
        return;
    };
    write_demonstration(&path, &read.demonstration).unwrap_or_else(|e| panic!("{e}"));
    let again = read_demonstration(&path, &settings)
        .unwrap_or_else(|e| panic!("a written demonstration does not read back: {e}"));
    assert_eq!(again.demonstration, read.demonstration);
    assert_eq!(
        again.warning, None,
        "a written demonstration's frames are constant"
    );
});
