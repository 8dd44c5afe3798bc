//! The MCAP file output: one channel per topic, a metadata record, zstd chunks.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use mcap::records::MessageHeader;
use nao_sim::{RobotModel, SimOptions};

use crate::RecordError;
use crate::topics::Topic;

/// An MCAP file being written.
pub(crate) struct McapFile {
    writer: mcap::Writer<BufWriter<File>>,
    path: PathBuf,
    /// The channel ids, in [`Topic::ALL`] order.
    channels: [u16; 9],
    sequence: u32,
    pub messages: u64,
}

impl McapFile {
    /// Creates (or truncates) the file, writes its schemas, channels and metadata record.
    pub fn create(
        path: &Path,
        model: &RobotModel,
        options: &SimOptions,
    ) -> Result<McapFile, RecordError> {
        let path = path.to_path_buf();
        let file = File::create(&path).map_err(|source| RecordError::Io {
            path: path.clone(),
            source,
        })?;
        let write_options = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            // Compress on this thread: a walk is timed, and GA runs fill the cores already.
            .compression_threads(0)
            .profile("")
            .library(format!("nao-record {}", env!("CARGO_PKG_VERSION")));
        let mut writer = write_options.create(BufWriter::new(file))?;
        let mut channels = [0u16; 9];
        for topic in Topic::ALL {
            let (encoding, schema) = topic.schema();
            let schema_id = writer.add_schema(topic.schema_name(), encoding, &schema)?;
            channels[topic.index()] = writer.add_channel(
                schema_id,
                topic.name(),
                topic.message_encoding(),
                &BTreeMap::new(),
            )?;
        }

        let mut metadata = BTreeMap::new();
        metadata.insert("robot".to_owned(), model.name.clone());
        metadata.insert("links".to_owned(), model.links.len().to_string());
        metadata.insert("dt_s".to_owned(), options.physics.dt.to_string());
        metadata.insert(
            "control_period_s".to_owned(),
            options.physics.control_period_s.to_string(),
        );
        metadata.insert(
            "locked_joints".to_owned(),
            options
                .locked_joints
                .iter()
                .map(|(n, q)| format!("{n}={q}"))
                .collect::<Vec<_>>()
                .join(","),
        );
        metadata.insert("obstacles".to_owned(), options.terrain.to_json());
        writer.write_metadata(&mcap::records::Metadata {
            name: "nao-cpg".to_owned(),
            metadata,
        })?;
        Ok(McapFile {
            writer,
            path,
            channels,
            sequence: 0,
            messages: 0,
        })
    }

    /// Writes `data` as one message on `topic` at `ns`.
    pub fn put(&mut self, topic: Topic, ns: u64, data: &[u8]) -> Result<(), RecordError> {
        self.writer.write_to_known_channel(
            &MessageHeader {
                channel_id: self.channels[topic.index()],
                sequence: self.sequence,
                log_time: ns,
                publish_time: ns,
            },
            data,
        )?;
        self.sequence = self.sequence.wrapping_add(1);
        self.messages += 1;
        Ok(())
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Writes the summary, closes the file and returns its size, bytes.
    pub fn finish(mut self) -> Result<u64, RecordError> {
        self.writer.finish()?;
        let io = |source| RecordError::Io {
            path: self.path.clone(),
            source,
        };
        let mut inner = self.writer.into_inner();
        std::io::Write::flush(&mut inner).map_err(io)?;
        drop(inner);
        std::fs::metadata(&self.path).map(|m| m.len()).map_err(io)
    }
}
