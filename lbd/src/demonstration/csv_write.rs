//! Demonstrations written as CSV files, each value in its shortest exact form.

use std::path::Path;

use super::file_error::DemonstrationFileError;
use super::rules::TIME_COLUMN;
use super::samples::Demonstration;
use crate::atomic_file::write_atomically;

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
    use crate::demonstration::csv_read::tests::{HEADER, read};
    use crate::demonstration::fixtures::line_demo;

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
}
