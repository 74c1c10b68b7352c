//! Alignment of demonstrations parsed from any bytes: the input is up to four CSV files separated
//! by a 0xFF byte (never part of UTF-8 text), and its first byte picks the method, band and
//! reference. Whatever the files hold, `align` returns or errs; it never panics.

#![no_main]

use std::path::PathBuf;
use std::sync::OnceLock;

use embody_lbd::{AlignmentMethod, ReadSettings, align, read_demonstration};
use libfuzzer_sys::fuzz_target;

/// Files per input at most.
const MAX_FILES: usize = 4;

fn scratch() -> &'static PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        tempfile::Builder::new()
            .prefix("embody-fuzz-align")
            .tempdir()
            .map(tempfile::TempDir::keep)
            .unwrap_or_else(|e| panic!("a scratch folder: {e}"))
    })
}

fuzz_target!(|data: &[u8]| {
    let Some((&choice, files)) = data.split_first() else {
        return;
    };
    let mut demos = Vec::new();
    for (i, file) in files.split(|&b| b == 0xFF).take(MAX_FILES).enumerate() {
        let path = scratch().join(format!("{i}.csv"));
        std::fs::write(&path, file).unwrap_or_else(|e| panic!("{e}"));
        if let Ok(read) = read_demonstration(&path, &ReadSettings::default()) {
            demos.push(read.demonstration);
        }
    }
    let method = match choice % 5 {
        0 => AlignmentMethod::Dtw { band: None },
        1 => AlignmentMethod::Dtw { band: Some(0.0) },
        2 => AlignmentMethod::Dtw { band: Some(0.1) },
        3 => AlignmentMethod::DtwToNextEvent { band: None },
        _ => AlignmentMethod::GripperEvents,
    };
    let reference = (choice >= 128).then_some(usize::from(choice / 5 % 4));
    if let Ok(alignment) = align(&demos, method, reference) {
        let length = alignment.demonstrations[alignment.reference].len();
        assert!(alignment.demonstrations.iter().all(|d| d.len() == length));
        assert!(
            alignment.costs.iter().all(|c| c.is_finite()),
            "{:?}",
            alignment.costs
        );
    }
});
