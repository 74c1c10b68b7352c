//! Demonstrations as CSV files (`time,right_x,…,p_f_z[,extra…]`, the columns a [`Task`] names);
//! folders of them are read and written in `demonstration_folder.rs`.

use std::fmt;
use std::path::{Path, PathBuf};

use nalgebra::DMatrix;

use crate::atomic_file::write_atomically;
use crate::demonstration::{Demonstration, DemonstrationError, TIME_COLUMN, VALUE_LIMIT};
use crate::task::Task;

/// A demonstration file that could not be read or written, with `file:line:column` where it applies.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DemonstrationFileError {
    /// The file or folder could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// The content is malformed at a known place (lines and columns count from 1).
    #[error("{}:{line}:{column}: {message}", path.display())]
    Malformed {
        /// The file.
        path: PathBuf,
        /// Line in the file.
        line: u64,
        /// Field in the line.
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// The content breaks a rule of demonstrations that has no single place (a missing column).
    #[error("{}: {source}", path.display())]
    Invalid {
        /// The file.
        path: PathBuf,
        /// The rule broken.
        source: DemonstrationError,
    },
    /// A folder holds no `.csv` file.
    #[error("{}: no .csv demonstrations in this folder", .0.display())]
    EmptyFolder(PathBuf),
    /// The frame tolerance is not a length.
    #[error("frame tolerance {0} m is not a non-negative length")]
    BadFrameTolerance(f64),
}

/// How demonstration files are read.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReadSettings {
    /// How far (metres) a frame column (`p_o_*`, `p_f_*`: the task's frames) may stray from its first sample and still
    /// be read as that first value, with a [`ReadWarning::FrameJitter`]; further is an error.
    /// A recorder that stores the detected object at every sample jitters by a fraction of a
    /// millimetre. Default 0.005.
    pub frame_tolerance_m: f64,
}

impl Default for ReadSettings {
    fn default() -> Self {
        Self {
            frame_tolerance_m: 0.005,
        }
    }
}

/// Something the reader changed or skipped, for the caller to report.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum ReadWarning {
    /// Frame columns varied within the tolerance and were read as their first sample's values.
    FrameJitter {
        /// The file.
        path: PathBuf,
        /// The frame column that varied most.
        column: String,
        /// How far (metres) it strayed from its first sample at most.
        spread_m: f64,
        /// The tolerance it was within.
        tolerance_m: f64,
    },
    /// A `.csv` entry of a folder was not read.
    Skipped {
        /// The entry.
        path: PathBuf,
        /// Why (a symlink loop, a dangling link, a folder).
        reason: String,
    },
}

impl fmt::Display for ReadWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::FrameJitter {
                path,
                column,
                spread_m,
                tolerance_m,
            } => write!(
                f,
                "{}: `{column}` strays up to {:.3} mm from its first sample (within the frame \
                 tolerance of {:.3} mm): every frame column is read as its first sample's value",
                path.display(),
                spread_m * 1e3,
                tolerance_m * 1e3
            ),
            Self::Skipped { path, reason } => write!(f, "{}: skipped: {reason}", path.display()),
        }
    }
}

/// A demonstration read from a file.
#[derive(Clone, Debug)]
pub struct ReadDemonstration {
    /// The demonstration.
    pub demonstration: Demonstration,
    /// What the reader changed, if anything.
    pub warning: Option<ReadWarning>,
}

/// Line of the first sample: the header is line 1.
const FIRST_SAMPLE_LINE: u64 = 2;

/// Reads one demonstration of the default task; its name is the file stem.
pub fn read_demonstration(
    path: &Path,
    settings: &ReadSettings,
) -> Result<ReadDemonstration, DemonstrationFileError> {
    read_demonstration_for(&Task::grab_and_place(), path, settings)
}

/// Reads one demonstration of `task`; its name is the file stem.
pub fn read_demonstration_for(
    task: &Task,
    path: &Path,
    settings: &ReadSettings,
) -> Result<ReadDemonstration, DemonstrationFileError> {
    let tolerance_m = settings.frame_tolerance_m;
    if !(tolerance_m >= 0.0 && tolerance_m.is_finite()) {
        return Err(DemonstrationFileError::BadFrameTolerance(tolerance_m));
    }
    let text = std::fs::read_to_string(path).map_err(|source| DemonstrationFileError::Io {
        path: path.to_owned(),
        source,
    })?;
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let (demonstration, jitter) =
        parse_demonstration(task, &name, &text, tolerance_m).map_err(|e| e.at(path))?;
    Ok(ReadDemonstration {
        demonstration,
        warning: jitter.map(|(column, spread_m)| ReadWarning::FrameJitter {
            path: path.to_owned(),
            column,
            spread_m,
            tolerance_m,
        }),
    })
}

/// An error found while parsing, before the file's path is attached.
struct ParseError {
    line: u64,
    column: usize,
    message: String,
}

enum Failure {
    Parse(ParseError),
    Invalid(DemonstrationError),
}

impl Failure {
    fn at(self, path: &Path) -> DemonstrationFileError {
        match self {
            Failure::Parse(ParseError {
                line,
                column,
                message,
            }) => DemonstrationFileError::Malformed {
                path: path.to_owned(),
                line,
                column,
                message,
            },
            Failure::Invalid(source) => DemonstrationFileError::Invalid {
                path: path.to_owned(),
                source,
            },
        }
    }
}

fn malformed(line: u64, column: usize, message: String) -> Failure {
    Failure::Parse(ParseError {
        line,
        column,
        message,
    })
}

/// A frame column (the largest stray from the first sample, in metres) that the reader set to its
/// first value.
type Jitter = Option<(String, f64)>;

/// Parses CSV text into a demonstration of `task` called `name`, reading frame columns that stray
/// at most `tolerance_m` from their first sample as that first value.
fn parse_demonstration(
    task: &Task,
    name: &str,
    text: &str,
    tolerance_m: f64,
) -> Result<(Demonstration, Jitter), Failure> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let header = reader
        .headers()
        .map_err(|e| malformed(1, 1, e.to_string()))?
        .clone();
    if header.get(0) != Some(TIME_COLUMN) {
        return Err(malformed(
            1,
            1,
            format!(
                "the first column must be `{TIME_COLUMN}`, found `{}`",
                header.get(0).unwrap_or("")
            ),
        ));
    }
    let columns: Vec<String> = header.iter().skip(1).map(str::to_owned).collect();
    let mut time = Vec::new();
    let mut flat = Vec::new();
    let mut lines = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| {
            let line = e.position().map_or(0, csv::Position::line);
            malformed(line, 1, e.to_string())
        })?;
        let line = record.position().map_or(0, csv::Position::line);
        lines.push(line);
        for (field, text) in record.iter().enumerate() {
            let column = field + 1;
            let header_name = header.get(field).unwrap_or("");
            let value: f64 = text.parse().map_err(|_| {
                malformed(
                    line,
                    column,
                    format!("`{header_name}`: `{text}` is not a number"),
                )
            })?;
            if !value.is_finite() {
                return Err(malformed(
                    line,
                    column,
                    format!("`{header_name}`: {value} is not finite"),
                ));
            }
            if field == 0 {
                if let Some(&previous) = time.last()
                    && value <= previous
                {
                    return Err(malformed(
                        line,
                        column,
                        format!("time {value} s does not come after {previous} s"),
                    ));
                }
                time.push(value);
            } else {
                flat.push(value);
            }
        }
    }
    // A line of a record (a quoted field may span lines), or the line after the header.
    let line_of = |sample: usize| {
        lines
            .get(sample)
            .copied()
            .unwrap_or(FIRST_SAMPLE_LINE + sample as u64)
    };
    let mut values = DMatrix::from_row_slice(time.len(), columns.len(), &flat);
    let frame_columns: Vec<String> = task.frame_columns().into_iter().flatten().collect();
    let jitter =
        settle_frames(&columns, &frame_columns, &mut values, tolerance_m).map_err(|stray| {
            malformed(
                line_of(stray.sample),
                stray.column + 2,
                format!(
                    "`{}`: {} strays {:.3} mm from the first sample's {}, more than the frame \
                 tolerance of {:.3} mm (a frame is constant within a demo)",
                    columns[stray.column],
                    stray.value,
                    (stray.value - stray.first).abs() * 1e3,
                    stray.first,
                    tolerance_m * 1e3
                ),
            )
        })?;
    let demonstration =
        Demonstration::of_task(task, name, columns.clone(), time, values).map_err(|e| {
            // Rules with a place get one, so every error of a sample points into the file.
            match e.place() {
                Some((sample, column)) => {
                    let field = columns
                        .iter()
                        .position(|c| c == column)
                        .map_or(1, |c| c + 2);
                    malformed(line_of(sample), field, e.to_string())
                }
                None => Failure::Invalid(e),
            }
        })?;
    Ok((demonstration, jitter))
}

/// A frame value too far from its column's first.
struct Stray {
    sample: usize,
    /// Index into the columns after `time`.
    column: usize,
    first: f64,
    value: f64,
}

/// Sets every frame column (among `columns`, those named in `frame_columns`) that strays at most
/// `tolerance_m` from its first sample to that first value; the column that strayed most, if any
/// did, or the first value that strays further.
fn settle_frames(
    columns: &[String],
    frame_columns: &[String],
    values: &mut DMatrix<f64>,
    tolerance_m: f64,
) -> Result<Jitter, Stray> {
    let mut jitter: Jitter = None;
    for (c, name) in columns.iter().enumerate() {
        if !frame_columns.contains(name) {
            continue;
        }
        let mut column = values.column_mut(c);
        let Some(&first) = column.iter().next() else {
            continue;
        };
        let mut spread = 0.0_f64;
        for (sample, &value) in column.iter().enumerate() {
            if value.abs() > VALUE_LIMIT {
                // Not a position at all: the demonstration's range check reports it.
                return Ok(jitter);
            }
            let stray = (value - first).abs();
            if stray > tolerance_m {
                return Err(Stray {
                    sample,
                    column: c,
                    first,
                    value,
                });
            }
            spread = spread.max(stray);
        }
        if spread > 0.0 {
            column.fill(first);
            if jitter.as_ref().is_none_or(|(_, most)| spread > *most) {
                jitter = Some((name.clone(), spread));
            }
        }
    }
    Ok(jitter)
}

/// CSV text of a header and rows of numbers, each in its shortest exact form, quoted as the csv
/// crate quotes (a column named `left,x` reads back as itself).
pub fn csv_table<'a, R>(header: impl IntoIterator<Item = &'a str>, rows: R) -> String
where
    R: IntoIterator,
    R::Item: IntoIterator<Item = f64>,
{
    let mut writer = csv::Writer::from_writer(Vec::new());
    // Writing to memory cannot fail, and valid UTF-8 in is valid UTF-8 out.
    let _ = writer.write_record(header);
    for row in rows {
        let _ = writer.write_record(row.into_iter().map(|v| v.to_string()));
    }
    let _ = writer.flush();
    String::from_utf8_lossy(writer.get_ref()).into_owned()
}

/// The demonstration as CSV text, `time` first.
pub fn demonstration_to_csv(demo: &Demonstration) -> String {
    let header = std::iter::once(TIME_COLUMN).chain(demo.columns().iter().map(String::as_str));
    let rows = demo.time().iter().enumerate().map(|(i, &t)| {
        std::iter::once(t).chain(demo.values().row(i).iter().copied().collect::<Vec<_>>())
    });
    csv_table(header, rows)
}

/// Writes one demonstration atomically.
pub fn write_demonstration(
    path: &Path,
    demo: &Demonstration,
) -> Result<(), DemonstrationFileError> {
    write_atomically(path, demonstration_to_csv(demo).as_bytes()).map_err(|source| {
        DemonstrationFileError::Io {
            path: path.to_owned(),
            source,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::demonstration::tests::line_demo;

    const HEADER: &str =
        "time,right_x,right_y,right_z,right_grip,p_o_x,p_o_y,p_o_z,p_f_x,p_f_y,p_f_z";

    fn read(path: &Path) -> Result<ReadDemonstration, DemonstrationFileError> {
        read_demonstration(path, &ReadSettings::default())
    }

    fn error_of(text: &str) -> String {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("d.csv");
        std::fs::write(&path, text).unwrap();
        let e = read(&path).unwrap_err().to_string();
        e.strip_prefix(&path.display().to_string())
            .unwrap()
            .to_owned()
    }

    #[test]
    fn round_trips_with_extra_columns() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("7.csv");
        let text = format!(
            "{HEADER},left_x\n0,1,2,3,0,4,5,6,7,8,9,0.5\n0.01,1.5,2,3,1,4,5,6,7,8,9,-0.25\n\
             0.02,1.5,2,3,0,4,5,6,7,8,9,1e-7\n"
        );
        std::fs::write(&path, &text).unwrap();
        let read = read(&path).unwrap();
        assert_eq!(read.warning, None);
        let demo = read.demonstration;
        assert_eq!(demo.name(), "7");
        assert_eq!(demo.column("left_x").unwrap(), vec![0.5, -0.25, 1e-7]);
        assert_eq!(
            demonstration_to_csv(&demo),
            text.replace("1e-7", "0.0000001")
        );
    }

    #[test]
    fn column_names_that_need_quotes_read_back() {
        // The fuzzer's case (issue 15): `"left,x"` was read, then written back unquoted.
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("q.csv");
        let text = format!(
            "{HEADER},\"left,x\",\"say \"\"hi\"\"\",\"two\nlines\"\n\
             0,1,2,3,0,4,5,6,7,8,9,1,2,3\n0.01,1,2,3,1,4,5,6,7,8,9,1,2,3\n\
             0.02,1,2,3,0,4,5,6,7,8,9,1,2,3\n"
        );
        std::fs::write(&path, &text).unwrap();
        let demo = read(&path).unwrap().demonstration;
        assert_eq!(
            &demo.columns()[10..],
            ["left,x", "say \"hi\"", "two\nlines"]
        );
        write_demonstration(&path, &demo).unwrap();
        assert_eq!(read(&path).unwrap().demonstration, demo);
    }

    #[test]
    fn every_value_reads_back_bit_for_bit() {
        let demo = line_demo("a", 5);
        let mut values = demo.values().clone();
        let awkward = [
            0.1 + 0.2,
            1.0 / 3.0,
            -5e-324,
            2.2250738585072014e-308,
            999_999.999_999_9,
        ];
        for (r, v) in awkward.into_iter().enumerate() {
            values[(r, 0)] = v;
            values[(r, 2)] = -v;
        }
        let demo = demo.with_samples(demo.time().to_vec(), values).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.csv");
        write_demonstration(&path, &demo).unwrap();
        let back = read(&path).unwrap().demonstration;
        let bits = |d: &Demonstration| d.values().iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&back), bits(&demo));
    }

    #[test]
    fn malformed_files_name_the_place() {
        let row = "0,1,2,3,0,4,5,6,7,8,9";
        let row2 = "0.01,1,2,3,0,4,5,6,7,8,9";
        assert_eq!(
            error_of(&format!("{HEADER}\n{row}\n0.01,1,abc,3,0,4,5,6,7,8,9\n")),
            ":3:3: `right_y`: `abc` is not a number"
        );
        assert_eq!(
            error_of(&format!("{HEADER}\n{row}\n0.01,1,NaN,3,0,4,5,6,7,8,9\n")),
            ":3:3: `right_y`: NaN is not finite"
        );
        assert_eq!(
            error_of(&format!(
                "{HEADER}\n0.5,1,2,3,0,4,5,6,7,8,9\n0.5,1,2,3,0,4,5,6,7,8,9\n"
            )),
            ":3:1: time 0.5 s does not come after 0.5 s"
        );
        assert!(error_of(&format!("{HEADER}\n{row}\n0.01,1,2\n")).starts_with(":3:1: "));
        assert_eq!(
            error_of("time,right_x\n0,1\n"),
            ": missing column `right_y`"
        );
        assert!(
            error_of(&format!(
                "{HEADER}\n{row}\n{row2}\n0.02,1,2,3,0,4.5,5,6,7,8,9\n"
            ))
            .starts_with(":4:6: `p_o_x`: 4.5 strays 500.000 mm from the first sample's 4"),
        );
        assert_eq!(
            error_of(&format!("{HEADER}\n")),
            ": 0 samples: a demonstration has at least 3 (open, closed, open again)"
        );
        assert_eq!(
            error_of(&format!("{HEADER}\n{row}\n{row2}\n")),
            ": 2 samples: a demonstration has at least 3 (open, closed, open again)"
        );
    }

    #[test]
    fn a_huge_value_is_refused_where_it_stands() {
        // The fuzzer's case (issue 15): `right_y = 1e300` at the third sample crashed `align`.
        let text = format!(
            "{HEADER}\n0,1,2,3,0,4,5,6,7,8,9\n0.01,1,2,3,1,4,5,6,7,8,9\n\
             0.02,1,1e300,3,1,4,5,6,7,8,9\n0.03,1,2,3,0,4,5,6,7,8,9\n"
        );
        assert_eq!(
            error_of(&text),
            ":4:3: sample 2, column `right_y`: 1e300 is beyond the limit of 1e6 for a position (m), \
             orientation or gripper value"
        );
        let text = text
            .replace("1e300", "2")
            .replace(",9\n0.03", ",1e200\n0.03");
        assert!(
            error_of(&text).starts_with(":4:11: sample 2, column `p_f_z`: 1e200 is beyond"),
            "{}",
            error_of(&text)
        );
    }

    #[test]
    fn frame_jitter_within_the_tolerance_reads_as_the_first_value() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("j.csv");
        let text = format!(
            "{HEADER}\n0,1,2,3,0,0.6,5,6,7,8,9\n0.01,1,2,3,1,0.6004,5,6,7,8,9.0001\n\
             0.02,1,2,3,0,0.5998,5,6,7,8,9\n"
        );
        std::fs::write(&path, &text).unwrap();
        let read = read(&path).unwrap();
        assert_eq!(read.demonstration.column("p_o_x").unwrap(), [0.6; 3]);
        assert_eq!(read.demonstration.column("p_f_z").unwrap(), [9.0; 3]);
        let Some(ReadWarning::FrameJitter {
            column, spread_m, ..
        }) = &read.warning
        else {
            panic!("{:?}", read.warning);
        };
        assert_eq!(column, "p_o_x");
        assert!((spread_m - 0.0004).abs() < 1e-12, "{spread_m}");
        assert_eq!(
            read.warning.unwrap().to_string(),
            format!(
                "{}: `p_o_x` strays up to 0.400 mm from its first sample (within the frame \
                 tolerance of 5.000 mm): every frame column is read as its first sample's value",
                path.display()
            )
        );
        let strict = ReadSettings {
            frame_tolerance_m: 0.0001,
        };
        let e = read_demonstration(&path, &strict).unwrap_err().to_string();
        assert!(
            e.ends_with(
                ":3:6: `p_o_x`: 0.6004 strays 0.400 mm from the first sample's 0.6, more \
                 than the frame tolerance of 0.100 mm (a frame is constant within a demo)"
            ),
            "{e}"
        );
        let nan = ReadSettings {
            frame_tolerance_m: f64::NAN,
        };
        assert!(matches!(
            read_demonstration(&path, &nan),
            Err(DemonstrationFileError::BadFrameTolerance(_))
        ));
    }
}
