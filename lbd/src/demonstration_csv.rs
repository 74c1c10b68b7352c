//! Demonstrations as CSV files (`time,right_x,…,p_f_z[,extra…]`), and folders of them.

use std::cmp::Ordering;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use nalgebra::DMatrix;

use crate::atomic_file::write_atomically;
use crate::demonstration::{Demonstration, DemonstrationError, TIME_COLUMN};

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
}

/// Line of the first sample: the header is line 1.
const FIRST_SAMPLE_LINE: u64 = 2;

/// Reads one demonstration; its name is the file stem.
pub fn read_demonstration(path: &Path) -> Result<Demonstration, DemonstrationFileError> {
    let text = std::fs::read_to_string(path).map_err(|source| DemonstrationFileError::Io {
        path: path.to_owned(),
        source,
    })?;
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    parse_demonstration(&name, &text).map_err(|e| e.at(path))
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

/// Parses CSV text into a demonstration called `name`.
fn parse_demonstration(name: &str, text: &str) -> Result<Demonstration, Failure> {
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
    for record in reader.records() {
        let record = record.map_err(|e| {
            let line = e.position().map_or(0, csv::Position::line);
            malformed(line, 1, e.to_string())
        })?;
        let line = record.position().map_or(0, csv::Position::line);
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
    let values = DMatrix::from_row_slice(time.len(), columns.len(), &flat);
    Demonstration::new(name, columns.clone(), time, values).map_err(|e| match e {
        // Rules with a place get one, so every error of a sample points into the file.
        DemonstrationError::FrameNotConstant {
            sample, ref column, ..
        } => {
            let field = columns.iter().position(|c| c == column).unwrap_or(0) + 2;
            malformed(FIRST_SAMPLE_LINE + sample as u64, field, e.to_string())
        }
        other => Failure::Invalid(other),
    })
}

/// CSV text of a header and rows of numbers, each in its shortest exact form.
pub(crate) fn csv_text<'a, R>(header: impl IntoIterator<Item = &'a str>, rows: R) -> String
where
    R: IntoIterator,
    R::Item: IntoIterator<Item = f64>,
{
    let mut out = header.into_iter().collect::<Vec<_>>().join(",");
    out.push('\n');
    for row in rows {
        for (k, v) in row.into_iter().enumerate() {
            let sep = if k == 0 { "" } else { "," };
            // Writing to a String cannot fail.
            let _ = write!(out, "{sep}{v}");
        }
        out.push('\n');
    }
    out
}

/// The demonstration as CSV text, `time` first.
pub fn demonstration_to_csv(demo: &Demonstration) -> String {
    let header = std::iter::once(TIME_COLUMN).chain(demo.columns().iter().map(String::as_str));
    let rows = demo.time().iter().enumerate().map(|(i, &t)| {
        std::iter::once(t).chain(demo.values().row(i).iter().copied().collect::<Vec<_>>())
    });
    csv_text(header, rows)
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

/// Reads every `.csv` file of a folder in name order, numbers compared as numbers
/// (`1.csv, 2.csv, …, 10.csv`).
pub fn read_demonstration_folder(dir: &Path) -> Result<Vec<Demonstration>, DemonstrationFileError> {
    let io = |source| DemonstrationFileError::Io {
        path: dir.to_owned(),
        source,
    };
    let mut paths = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(io)? {
        let path = entry.map_err(io)?.path();
        if path.is_file() && path.extension().is_some_and(|e| e == "csv") {
            paths.push(path);
        }
    }
    if paths.is_empty() {
        return Err(DemonstrationFileError::EmptyFolder(dir.to_owned()));
    }
    paths.sort_by(|a, b| natural_cmp(&a.to_string_lossy(), &b.to_string_lossy()));
    paths.iter().map(|p| read_demonstration(p)).collect()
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
    use crate::demonstration::tests::line_demo;

    const HEADER: &str =
        "time,right_x,right_y,right_z,right_grip,p_o_x,p_o_y,p_o_z,p_f_x,p_f_y,p_f_z";

    fn error_of(text: &str) -> String {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("d.csv");
        std::fs::write(&path, text).unwrap();
        let e = read_demonstration(&path).unwrap_err().to_string();
        e.strip_prefix(&path.display().to_string())
            .unwrap()
            .to_owned()
    }

    #[test]
    fn round_trips_with_extra_columns() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("7.csv");
        let text = format!(
            "{HEADER},left_x\n0,1,2,3,0,4,5,6,7,8,9,0.5\n0.01,1.5,2,3,1,4,5,6,7,8,9,-0.25\n"
        );
        std::fs::write(&path, &text).unwrap();
        let demo = read_demonstration(&path).unwrap();
        assert_eq!(demo.name(), "7");
        assert_eq!(demo.column("left_x").unwrap(), vec![0.5, -0.25]);
        assert_eq!(demonstration_to_csv(&demo), text);
    }

    #[test]
    fn malformed_files_name_the_place() {
        let row = "0,1,2,3,0,4,5,6,7,8,9";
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
            error_of(&format!("{HEADER}\n{row}\n0.01,1,2,3,0,4.5,5,6,7,8,9\n"))
                .starts_with(":3:6: ")
        );
        assert_eq!(error_of(&format!("{HEADER}\n")), ": no samples");
    }

    #[test]
    fn folders_load_in_numeric_order() {
        let dir = tempfile::tempdir().unwrap();
        let demos: Vec<_> = ["10", "2", "1"].iter().map(|n| line_demo(n, 4)).collect();
        write_demonstration_folder(dir.path(), &demos).unwrap();
        std::fs::write(dir.path().join("notes.txt"), "not a demo").unwrap();
        let names: Vec<_> = read_demonstration_folder(dir.path())
            .unwrap()
            .iter()
            .map(|d| d.name().to_owned())
            .collect();
        assert_eq!(names, ["1", "2", "10"]);
    }

    #[test]
    fn natural_order() {
        let mut v = vec!["demo10", "demo2", "demo1b", "demo1a", "a"];
        v.sort_by(|a, b| natural_cmp(a, b));
        assert_eq!(v, ["a", "demo1a", "demo1b", "demo2", "demo10"]);
    }
}
