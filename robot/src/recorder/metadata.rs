//! The MCAP metadata records a recording writes: the CSV's settings (so that the CSV can be made
//! again from the MCAP alone), each gap, and the summary.

use std::collections::BTreeMap;

use super::config::RecorderConfig;
use super::recording::Gap;

/// The name of the MCAP metadata record with the CSV's settings.
pub(crate) const CSV_METADATA: &str = "csv";

/// The CSV's settings as MCAP metadata: `rate_hz`, `max_gap_secs`, `frames` (the frames' names
/// in column order, comma-separated) and, per frame, its position `x,y,z` in metres; every
/// number written so that it reads back to the same `f64`.
pub(super) fn csv_metadata(config: &RecorderConfig) -> BTreeMap<String, String> {
    let mut metadata = BTreeMap::from([
        ("rate_hz".to_owned(), format!("{}", config.rate_hz)),
        (
            "max_gap_secs".to_owned(),
            format!("{}", config.max_gap.as_secs_f64()),
        ),
        (
            "frames".to_owned(),
            config
                .frames
                .iter()
                .map(|f| f.name.as_str())
                .collect::<Vec<_>>()
                .join(","),
        ),
    ]);
    for frame in &config.frames {
        let p = frame.position_in_base;
        metadata.insert(frame.name.clone(), format!("{},{},{}", p.x, p.y, p.z));
    }
    metadata
}

/// Where a gap begins and ends, seconds from the recording's start.
pub(super) fn gap_metadata(gap: &Gap) -> BTreeMap<String, String> {
    [
        ("from_secs".to_owned(), format!("{:.6}", gap.from_secs)),
        ("to_secs".to_owned(), format!("{:.6}", gap.to_secs)),
    ]
    .into()
}

/// What the recording holds in all: states, CSV rows, gaps, and states lost upstream.
pub(super) fn summary_metadata(
    samples: usize,
    rows: usize,
    gaps: usize,
    dropped: u64,
) -> BTreeMap<String, String> {
    [
        ("samples".to_owned(), samples.to_string()),
        ("rows".to_owned(), rows.to_string()),
        ("gaps".to_owned(), gaps.to_string()),
        ("dropped".to_owned(), dropped.to_string()),
    ]
    .into()
}
