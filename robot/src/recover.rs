//! Repairing a recording that was cut off (the recorder killed, the power gone): the MCAP's
//! records up to its last whole chunk are written again as a finished file, with its summary,
//! index and footer, which seeking readers (Foxglove, `mcap info`) need; the CSV beside it loses
//! a last line that was cut short. Like `mcap recover`.

use std::borrow::Cow;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use crate::RecordError;

/// What a recovery kept.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Recovered {
    /// Messages in the finished file.
    pub messages: u64,
    /// Whether the file had its footer already (then it is left as it was).
    pub was_finished: bool,
    /// Bytes cut from the end of the CSV beside it (a line cut short), if there is one.
    pub csv_bytes_cut: Option<usize>,
}

/// Rewrites `mcap_path` as a finished MCAP file and trims its CSV to whole lines.
pub fn recover(mcap_path: &Path) -> Result<Recovered, RecordError> {
    let io = |path: &Path| {
        let path = path.to_owned();
        move |source| RecordError::Io { path, source }
    };
    let mcap_error = |e: mcap::McapError| RecordError::Mcap {
        path: mcap_path.to_owned(),
        message: e.to_string(),
    };
    let bytes = std::fs::read(mcap_path).map_err(io(mcap_path))?;
    let was_finished = matches!(mcap::Summary::read(&bytes), Ok(Some(_)));
    let messages = if was_finished {
        mcap::MessageStream::new(&bytes)
            .map_err(mcap_error)?
            .map_while(Result::ok)
            .count() as u64
    } else {
        let partial = partial_path(mcap_path);
        let file = File::create(&partial).map_err(io(&partial))?;
        let messages = rewrite(&bytes, BufWriter::new(file)).map_err(mcap_error)?;
        std::fs::rename(&partial, mcap_path).map_err(io(mcap_path))?;
        messages
    };
    let csv_bytes_cut = trim_csv(&mcap_path.with_extension("csv"))?;
    Ok(Recovered {
        messages,
        was_finished,
        csv_bytes_cut,
    })
}

fn partial_path(mcap_path: &Path) -> PathBuf {
    let mut name = mcap_path.as_os_str().to_owned();
    name.push(".recovering");
    PathBuf::from(name)
}

/// Copies every record that reads whole into a new writer; the count of messages.
fn rewrite(bytes: &[u8], out: BufWriter<File>) -> Result<u64, mcap::McapError> {
    use mcap::records::Record;
    let records = mcap::read::ChunkFlattener::new_with_options(
        bytes,
        mcap::read::Options::IgnoreEndMagic.into(),
    )?;
    let mut records = records.map_while(Result::ok).peekable();
    let profile = match records.peek() {
        Some(Record::Header(header)) => header.profile.clone(),
        _ => String::new(),
    };
    let mut writer = mcap::WriteOptions::new()
        .profile(profile)
        .compression(None)
        .create(out)?;
    let mut messages = 0;
    for record in records {
        match record {
            Record::Schema { header, data } => {
                writer.add_schema_with_id(header.id, &header.name, &header.encoding, &data)?;
            }
            Record::Channel(channel) => {
                writer.add_channel_with_id(
                    channel.id,
                    channel.schema_id,
                    &channel.topic,
                    &channel.message_encoding,
                    &channel.metadata,
                )?;
            }
            Record::Message { header, data } => {
                writer.write_to_known_channel(&header, &data)?;
                messages += 1;
            }
            Record::Metadata(metadata) => writer.write_metadata(&metadata)?,
            Record::Attachment { header, data, .. } => {
                writer.attach(&mcap::Attachment {
                    log_time: header.log_time,
                    create_time: header.create_time,
                    name: header.name,
                    media_type: header.media_type,
                    data: Cow::Borrowed(&data),
                })?;
            }
            // The rest is index and summary, written afresh.
            _ => {}
        }
    }
    writer.finish()?;
    Ok(messages)
}

/// Cuts a last line without its newline; how many bytes, `None` without a CSV.
fn trim_csv(path: &Path) -> Result<Option<usize>, RecordError> {
    let io = |source| RecordError::Io {
        path: path.to_owned(),
        source,
    };
    let text = match std::fs::read(path) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(io(e)),
    };
    let whole = text.iter().rposition(|b| *b == b'\n').map_or(0, |i| i + 1);
    let cut = text.len() - whole;
    if cut > 0 {
        let file = std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(io)?;
        file.set_len(whole as u64).map_err(io)?;
    }
    Ok(Some(cut))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Baxter, Recorder, RecorderConfig, RobotState};
    use nalgebra::Point3;
    use std::time::Duration;

    #[test]
    fn a_cut_off_recording_becomes_a_finished_one() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("cut.mcap");
        let config = RecorderConfig {
            chunk: Duration::from_millis(50),
            ..RecorderConfig::new(Point3::origin(), Point3::origin())
        };
        let recorder = Recorder::create(&path, config).unwrap();
        let baxter = Baxter::embedded().unwrap();
        for i in 0..30 {
            recorder
                .record(&RobotState::at_rest(&baxter, f64::from(i) * 0.01))
                .unwrap();
        }
        std::thread::sleep(Duration::from_millis(300));
        // As a kill leaves them: no summary or footer, half a chunk and half a CSV line after.
        let mut mcap_bytes = std::fs::read(&path).unwrap();
        let mut csv = std::fs::read(path.with_extension("csv")).unwrap();
        drop(recorder);
        mcap_bytes.extend_from_slice(&[0x06, 0x40, 0, 0, 0, 0, 0, 0, 1, 2, 3]);
        csv.extend_from_slice(b"0.3,0.1");
        std::fs::write(&path, &mcap_bytes).unwrap();
        std::fs::write(path.with_extension("csv"), &csv).unwrap();
        assert!(!matches!(mcap::Summary::read(&mcap_bytes), Ok(Some(_))));

        let recovered = recover(&path).unwrap();
        assert!(!recovered.was_finished);
        // Per state five messages and the moving links' tf; once the URDF and the fixed tf.
        let messages = 30 * 6 + 2;
        assert_eq!(recovered.messages, messages, "every flushed message");
        assert_eq!(recovered.csv_bytes_cut, Some(7));
        let bytes = std::fs::read(&path).unwrap();
        let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary");
        assert_eq!(summary.stats.unwrap().message_count, messages);
        assert!(
            !summary.chunk_indexes.is_empty(),
            "indexed for seeking readers"
        );
        let csv = std::fs::read_to_string(path.with_extension("csv")).unwrap();
        assert_eq!(csv.lines().count(), 31);
        assert!(
            recover(&path).unwrap().was_finished,
            "a finished file is left as it is"
        );
    }
}
