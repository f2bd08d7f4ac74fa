//! What both MCAP profiles share: the file (written under a temporary name, zstd chunks, a
//! summary with statistics and indexes), its channels and their time bases, the metadata and
//! attachments of [`RecordMeta`], and the clock that stamps planning iterations and driving.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use crate::geometry::ns_from_s;
use crate::output::TempOutput;
use crate::{RecordError, RecordMeta, RecordOptions};

/// Which clock a channel's log times follow (written to the channel's metadata).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum TimeBase {
    Static,
    Planning,
    Drive,
}

impl TimeBase {
    fn describe(self) -> &'static str {
        match self {
            TimeBase::Static => "static: stamped at 0",
            TimeBase::Planning => {
                "planning: iteration k at k * iteration_step_ns (see metadata antnav.time)"
            }
            TimeBase::Drive => "drive: drive_offset_ns + simulated time (see metadata antnav.time)",
        }
    }
}

/// A channel's schema and encodings.
pub(crate) struct ChannelSpec<'a> {
    /// Schema name (`foxglove.Grid`, `nav_msgs/msg/OccupancyGrid`).
    pub schema_name: &'a str,
    /// Schema encoding (`protobuf`, `ros2msg`).
    pub schema_encoding: &'a str,
    /// Schema data (a file descriptor set, a message definition).
    pub schema_data: &'a [u8],
    /// Message encoding (`protobuf`, `cdr`).
    pub message_encoding: &'a str,
}

struct Channel {
    id: u16,
    sequence: u32,
}

/// An MCAP file being written.
pub(crate) struct McapFile {
    writer: Option<mcap::Writer<BufWriter<File>>>,
    output: Option<TempOutput>,
    path: PathBuf,
    channels: BTreeMap<String, Channel>,
    /// Set when a write failed: the file is then incomplete and refuses further writes.
    pub poisoned: bool,
}

impl McapFile {
    /// Creates the file for `path` (under a temporary name until [`McapFile::finish`]) with the
    /// MCAP `profile` (`""` or `"ros2"`).
    pub fn create(
        path: &Path,
        options: &RecordOptions,
        profile: &str,
    ) -> Result<Self, RecordError> {
        options.validate()?;
        let (output, file) = TempOutput::create(path)?;
        let write_options = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            .compression_level(options.zstd_level)
            // Single-threaded compression: the bytes must not depend on the machine's cores.
            .compression_threads(0)
            .profile(profile)
            .library(concat!("antnav-record/", env!("CARGO_PKG_VERSION")));
        let writer = write_options
            .create(BufWriter::new(file))
            .map_err(|source| RecordError::Mcap {
                path: path.to_path_buf(),
                source,
            })?;
        Ok(Self {
            writer: Some(writer),
            output: Some(output),
            path: path.to_path_buf(),
            channels: BTreeMap::new(),
            poisoned: false,
        })
    }

    /// The final path of the recording.
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn mcap_error(&self, source: mcap::McapError) -> RecordError {
        RecordError::Mcap {
            path: self.path.clone(),
            source,
        }
    }

    fn writer(&mut self) -> Result<&mut mcap::Writer<BufWriter<File>>, RecordError> {
        if self.poisoned {
            return Err(RecordError::Poisoned {
                path: self.path.clone(),
            });
        }
        self.writer.as_mut().ok_or_else(|| RecordError::Poisoned {
            path: self.path.clone(),
        })
    }

    /// The id of `topic`'s channel, if it has one yet.
    pub fn channel(&self, topic: &str) -> Option<u16> {
        self.channels.get(topic).map(|c| c.id)
    }

    /// Adds `topic`'s channel (and its schema) with its time base in the channel metadata,
    /// `extra` added to that metadata.
    pub fn add_channel(
        &mut self,
        topic: &str,
        time_base: TimeBase,
        spec: &ChannelSpec<'_>,
        extra: &[(&str, &str)],
    ) -> Result<u16, RecordError> {
        let mut metadata = BTreeMap::new();
        metadata.insert(
            "antnav.time_base".to_string(),
            time_base.describe().to_string(),
        );
        for (k, v) in extra {
            metadata.insert((*k).to_string(), (*v).to_string());
        }
        let path = self.path.clone();
        let writer = self.writer()?;
        let id = writer
            .add_schema(spec.schema_name, spec.schema_encoding, spec.schema_data)
            .and_then(|schema_id| {
                writer.add_channel(schema_id, topic, spec.message_encoding, &metadata)
            })
            .map_err(|source| RecordError::Mcap { path, source })?;
        self.channels
            .insert(topic.to_string(), Channel { id, sequence: 0 });
        Ok(id)
    }

    /// Writes one encoded message on `topic`'s channel `channel_id`.
    pub fn write(
        &mut self,
        topic: &str,
        channel_id: u16,
        log_time_ns: u64,
        data: &[u8],
    ) -> Result<(), RecordError> {
        let sequence = match self.channels.get_mut(topic) {
            Some(c) => {
                c.sequence = c.sequence.wrapping_add(1);
                c.sequence
            }
            None => 0,
        };
        let header = mcap::records::MessageHeader {
            channel_id,
            sequence,
            log_time: log_time_ns,
            publish_time: log_time_ns,
        };
        let r = self.writer()?.write_to_known_channel(&header, data);
        r.map_err(|e| self.mcap_error(e))
    }

    /// The command line, version and seed as the `antnav` metadata record, and every attachment.
    pub fn meta(&mut self, meta: &RecordMeta) -> Result<(), RecordError> {
        let mut fields = BTreeMap::new();
        fields.insert("command_line".to_string(), meta.command_line.clone());
        fields.insert("antnav_version".to_string(), meta.antnav_version.clone());
        fields.insert(
            "seed".to_string(),
            meta.seed.map_or_else(String::new, |s| s.to_string()),
        );
        let record = mcap::records::Metadata {
            name: "antnav".to_string(),
            metadata: fields,
        };
        let r = self.writer()?.write_metadata(&record);
        r.map_err(|e| self.mcap_error(e))?;
        for a in &meta.attachments {
            let attachment = mcap::Attachment {
                log_time: 0,
                create_time: 0,
                name: a.name.clone(),
                media_type: a.media_type.clone(),
                data: std::borrow::Cow::Borrowed(&a.data),
            };
            let r = self.writer()?.attach(&attachment);
            r.map_err(|e| self.mcap_error(e))?;
        }
        Ok(())
    }

    /// Writes the `antnav.time` metadata record `time`, closes the file and gives it its final
    /// name.
    pub fn finish(&mut self, time: BTreeMap<String, String>) -> Result<(), RecordError> {
        if self.poisoned {
            return Err(RecordError::Poisoned {
                path: self.path.clone(),
            });
        }
        let record = mcap::records::Metadata {
            name: "antnav.time".to_string(),
            metadata: time,
        };
        let path = self.path.clone();
        let mut writer = self
            .writer
            .take()
            .ok_or_else(|| RecordError::Poisoned { path: path.clone() })?;
        let mcap_err = |source| RecordError::Mcap {
            path: path.clone(),
            source,
        };
        writer.write_metadata(&record).map_err(mcap_err)?;
        writer.finish().map_err(mcap_err)?;
        let file = writer
            .into_inner()
            .into_inner()
            .map_err(|e| RecordError::Io {
                path: path.clone(),
                action: "flushing the file",
                source: e.into_error(),
            })?;
        file.sync_all().map_err(|source| RecordError::Io {
            path: path.clone(),
            action: "syncing the file",
            source,
        })?;
        drop(file);
        match self.output.take() {
            Some(out) => out.commit(),
            None => Err(RecordError::Poisoned { path }),
        }
    }
}

/// The clock of a recording: planning iteration `k` at `k * iteration_step`, driving at
/// `drive_offset + simulated time` (see the crate docs).
pub(crate) struct Clock {
    iteration_step_ns: u64,
    last_iteration: Option<usize>,
    drive_offset_ns: Option<u64>,
    last_drive_ns: u64,
}

impl Clock {
    /// The clock of `options`.
    pub fn new(options: &RecordOptions) -> Self {
        Self {
            iteration_step_ns: ns_from_s(options.iteration_step_s).max(1),
            last_iteration: None,
            drive_offset_ns: None,
            last_drive_ns: 0,
        }
    }

    /// Log time of planning iteration `iteration`.
    pub fn iteration_ns(&mut self, iteration: usize) -> u64 {
        self.last_iteration = Some(self.last_iteration.map_or(iteration, |l| l.max(iteration)));
        match self.drive_offset_ns {
            None => (iteration as u64).saturating_mul(self.iteration_step_ns),
            Some(_) => self.last_drive_ns,
        }
    }

    /// Log time of simulated time `time_s`; fixes the drive offset on first use.
    pub fn drive_ns(&mut self, time_s: f64) -> u64 {
        let step = self.iteration_step_ns;
        let last_iteration = self.last_iteration;
        let offset = *self.drive_offset_ns.get_or_insert_with(|| {
            last_iteration.map_or(0, |k| (k as u64 + 1).saturating_mul(step))
        });
        let ns = offset.saturating_add(ns_from_s(time_s));
        self.last_drive_ns = self.last_drive_ns.max(ns);
        ns
    }

    /// The `antnav.time` metadata: the step, the offset and the options that set the rates.
    pub fn metadata(&self, options: &RecordOptions) -> BTreeMap<String, String> {
        let mut fields = BTreeMap::new();
        fields.insert(
            "iteration_step_ns".to_string(),
            self.iteration_step_ns.to_string(),
        );
        fields.insert(
            "drive_offset_ns".to_string(),
            self.drive_offset_ns.unwrap_or(0).to_string(),
        );
        fields.insert(
            "robot_rate_hz".to_string(),
            options.robot_rate_hz.to_string(),
        );
        fields.insert(
            "pheromone_every".to_string(),
            options.pheromone_every.to_string(),
        );
        fields
    }
}
