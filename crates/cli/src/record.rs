//! `--record FILE.mcap` and `--rerun FILE.rrd`: the recorders a command writes, created before
//! anything runs (a bad output path fails at once, leaving nothing behind).

use std::path::{Path, PathBuf};

use antnav_record::{Attachment, Fanout, RecordMeta, RecordOptions, Recorder};
use anyhow::{Context, Result, bail};

/// The recording flags shared by `antnav run` and `antnav plan`.
#[derive(Debug, Clone, clap::Args)]
pub struct RecordArgs {
    /// Record the run to this MCAP file (Foxglove's schemas; open it in Foxglove with
    /// crates/record/layouts/antnav.foxglove-layout.json).
    #[arg(long, value_name = "FILE.mcap")]
    pub record: Option<PathBuf>,
    /// Record the run to this Rerun file (open with `rerun FILE.rrd`).
    #[arg(long, value_name = "FILE.rrd")]
    pub rerun: Option<PathBuf>,
    /// Record the colony's pheromone field every N-th iteration (0: never).
    #[arg(long, default_value_t = 5, value_name = "N")]
    pub pheromone_every: usize,
}

impl RecordArgs {
    /// Whether any recording was asked for.
    pub fn any(&self) -> bool {
        self.record.is_some() || self.rerun.is_some()
    }

    /// Refuses output files that cannot be right: a missing folder, or a name whose extension
    /// is the other format's (`--record x.rrd` would write MCAP under a Rerun name).
    pub fn check(&self) -> Result<()> {
        if let Some(p) = &self.record {
            crate::args::check_output(
                "record",
                p,
                "mcap",
                &format!(
                    "--record writes MCAP; a Rerun recording is --rerun {}",
                    p.display()
                ),
            )?;
        }
        if let Some(p) = &self.rerun {
            crate::args::check_output(
                "rerun",
                p,
                "rrd",
                &format!(
                    "--rerun writes Rerun; an MCAP recording is --record {}",
                    p.display()
                ),
            )?;
        }
        Ok(())
    }

    /// The recorders asked for, fed with `meta`; `None` when none was asked for.
    pub fn open(&self, meta: &RecordMeta) -> Result<Option<Box<dyn Recorder>>> {
        let options = RecordOptions {
            pheromone_every: self.pheromone_every,
            ..RecordOptions::default()
        };
        self.check()?;
        let mut recorders: Vec<Box<dyn Recorder>> = Vec::new();
        if let Some(p) = &self.record {
            recorders.push(
                antnav_record::mcap_recorder(p, &options)
                    .with_context(|| format!("--record {}", p.display()))?,
            );
        }
        if let Some(p) = &self.rerun {
            recorders.push(open_rerun(p, &options)?);
        }
        let mut recorder: Box<dyn Recorder> = match recorders.len() {
            0 => return Ok(None),
            1 => recorders.remove(0),
            _ => Box::new(Fanout(recorders)),
        };
        recorder
            .meta(meta)
            .context("writing the recording's metadata")?;
        Ok(Some(recorder))
    }
}

#[cfg(feature = "rerun")]
fn open_rerun(path: &Path, options: &RecordOptions) -> Result<Box<dyn Recorder>> {
    antnav_record::rerun_recorder(path, options)
        .with_context(|| format!("--rerun {}", path.display()))
}

#[cfg(not(feature = "rerun"))]
fn open_rerun(path: &Path, _options: &RecordOptions) -> Result<Box<dyn Recorder>> {
    bail!(
        "--rerun {}: this antnav was built without the `rerun` feature",
        path.display()
    )
}

/// Meta data of a recording: the command line, the version, the seed and the input files (the
/// robot's URDF and motor constants: the files given, or the built-in Burger's text).
pub fn meta(
    seed: Option<u64>,
    files: &[(PathBuf, &str)],
    robot: &crate::robot::RobotArgs,
) -> Result<RecordMeta> {
    let mut attachments: Vec<Attachment> = robot
        .files()?
        .into_iter()
        .map(|(name, media_type, data)| Attachment {
            name,
            media_type: media_type.to_string(),
            data,
        })
        .collect();
    for (path, media_type) in files {
        let data = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
        attachments.push(Attachment {
            name: path.display().to_string(),
            media_type: (*media_type).to_string(),
            data,
        });
    }
    if attachments.iter().any(|a| a.name.is_empty()) {
        bail!("an attachment has no name");
    }
    Ok(RecordMeta {
        command_line: std::env::args().collect::<Vec<_>>().join(" "),
        antnav_version: env!("CARGO_PKG_VERSION").to_string(),
        seed,
        attachments,
    })
}
