//! `--record FILE.mcap` and `--rerun FILE.rrd`: the recorders a command writes, created before
//! anything runs (a bad output path fails at once, leaving nothing behind).

use std::path::{Path, PathBuf};

use antnav_record::{Attachment, Fanout, RecordMeta, RecordOptions, Recorder};
use anyhow::{Context, Result, bail};

/// The recording flags shared by `antnav run` and `antnav plan`.
#[derive(Debug, Clone, clap::Args)]
pub struct RecordArgs {
    /// Record the run to this MCAP file (see --mcap-profile); its Foxglove layout, with the
    /// camera on the map, is written beside it as FILE.foxglove-layout.json.
    #[arg(long, value_name = "FILE.mcap")]
    pub record: Option<PathBuf>,
    /// Record the run to this Rerun file (open with `rerun FILE.rrd`).
    #[arg(long, value_name = "FILE.rrd")]
    pub rerun: Option<PathBuf>,
    /// Record the colony's pheromone field every N-th iteration (0: never).
    #[arg(long, default_value_t = 5, value_name = "N")]
    pub pheromone_every: usize,
    /// What the MCAP file holds: `foxglove` (Foxglove's schemas: scene, wheel telemetry,
    /// float pheromone) or `ros2` (ROS 2 messages in CDR, as rosbag2 writes them: for `ros2 bag
    /// play`, RViz and ROS tools). Frames follow REP 105 in both: map, odom, base_link.
    #[arg(long, value_enum, default_value = "foxglove", value_name = "PROFILE")]
    pub mcap_profile: Profile,
}

/// `--mcap-profile`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Profile {
    /// Foxglove's well-known schemas.
    Foxglove,
    /// ROS 2 messages (CDR, ros2msg schemas).
    Ros2,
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

    /// Writes the Foxglove layout of the `--record` file beside it (`run.mcap` ->
    /// `run.foxglove-layout.json`) with its camera on the map spanning `min_m`..`max_m`, and
    /// says where it is.
    pub fn write_layout(&self, min_m: [f64; 2], max_m: [f64; 2]) -> Result<()> {
        let Some(mcap) = &self.record else {
            return Ok(());
        };
        let layout = mcap.with_extension("foxglove-layout.json");
        crate::args::write_whole(
            &layout,
            antnav_record::foxglove_layout_for_map(min_m, max_m).as_bytes(),
        )?;
        eprintln!(
            "Foxglove layout for {}: {} (Layouts -> Import from file)",
            mcap.display(),
            layout.display()
        );
        Ok(())
    }

    /// The recorders asked for, fed with `meta`; `None` when none was asked for.
    pub fn open(&self, meta: &RecordMeta) -> Result<Option<Box<dyn Recorder>>> {
        let options = RecordOptions {
            pheromone_every: self.pheromone_every,
            mcap_profile: match self.mcap_profile {
                Profile::Foxglove => antnav_record::McapProfile::Foxglove,
                Profile::Ros2 => antnav_record::McapProfile::Ros2,
            },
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
