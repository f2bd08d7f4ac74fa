//! The end-to-end run of antnav: a world and a robot in, a driven run and its planned-versus-
//! executed result out.
//!
//! - [`run()`] does world → rasterise (the world's resolution, 0.05 m by default) → inflate by
//!   the robot's radius → plan (any planner name of `antnav_planners::registry`, with overrides) →
//!   post-process (`antnav_postprocess`) → drive with regulated pure pursuit
//!   (`antnav_track`) at 20 Hz over the 200 Hz simulation (`antnav_sim`) → [`RunResult`].
//! - [`calibrate()`] drives the simulated robot on an empty floor and returns the constants of
//!   the paper's analytic energy (Eq. 24–28), so the analytic E and `ieaco-r`'s R use the robot
//!   in use rather than typed constants.
//! - [`PairsFile`] reads the start/goal pairs files of `scenarios/pairs/`.
//! - [`RecordingObserver`] records a run to MCAP and/or Rerun through `antnav-record`.
//! - [`plots`] draws maps with paths, inflated cells, legend and scale bar, and curves (SVG).
//! - [`suite`] runs scenario suites (`scenarios/*.toml`) into results, reports and plots.
//!
//! This crate ties the others together and reads the wall clock only to report compute times
//! (`planning_time_s`, `sim_wall_time_s`, [`StageTimes`]); every other figure follows from the
//! inputs and the seed.

pub mod calibrate;
pub mod energy;
mod error;
pub mod pairs;
pub mod plots;
pub mod query;
pub mod record;
mod result;
pub mod run;
pub mod suite;

pub use antnav_sim::EnergyScope;
pub use calibrate::{CalibrationScript, Calibrations, EnergyCalibration, calibrate};
pub use energy::{PowerParts, RotationThresholds};
pub use error::ScenarioError;
pub use pairs::{Pair, PairsFile};
pub use query::{InflationBlame, PlanQuery, PlanRun, Scored};
pub use record::RecordingObserver;
pub use result::{Outcome, RunResult, StageTimes};
pub use run::{
    AccelLimits, Calibrated, FootprintChecker, NoopRunObserver, RunObserver, RunOutput, RunSpec,
    TrajectorySample, analytic_energy_on, approach_extra_time_s, calibrate_for_run,
    calibrate_robot, default_inflation_m, robot_limits, run, tracker_params,
};
