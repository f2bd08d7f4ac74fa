//! Recording whole runs for viewers: MCAP with Foxglove's well-known schemas, Rerun recordings, or
//! nothing.
//!
//! One [`Recorder`] interface is fed by the run loop, the planners' observers and the simulator's
//! observer. The crate defines its own plain input types ([`RobotSample`], [`ColonyIteration`], ...)
//! so it knows no planner or physics internals; it is the only crate that knows MCAP, Rerun or
//! Foxglove schemas. Recording never changes a result: every method only reads its arguments.
//!
//! # Time
//! Time stamps are simulated time in nanoseconds from a fixed epoch 0; no wall clock is read, so
//! the same input gives a byte-identical MCAP file. The colony's planning iterations have their own
//! time base (see [`RecordOptions::iteration_step_s`]):
//! - in MCAP, iteration `k` is stamped at `k * iteration_step_s` (1 ms by default) and the driving
//!   part of the run follows the planning phase: a message at simulated time `t` is stamped at
//!   `drive_offset + t`, where `drive_offset = (last iteration + 1) * iteration_step_s` is fixed
//!   when the first driving message (a path, `cmd_vel`, robot sample or metrics) arrives. The
//!   offset and the step are written to the file's `antnav.time` metadata record, each channel's
//!   metadata (`antnav.time_base`) says which time base it follows, and antnav's own messages
//!   also carry `time_s`, so a reader recovers simulated time exactly. Iterations that arrive
//!   after driving has started are stamped at the latest driving time, so time never runs
//!   backwards. Maps, the robot's footprint and start/goal markers are stamped at 0.
//! - in Rerun, iterations go on a sequence timeline `iteration` and driving on a duration
//!   timeline `sim_time` (seconds of simulated time, no offset).
//!
//! # Rates
//! Robot samples arrive at the physics rate (200 Hz). `/tf`, `/odom`, `/wheels/*`, `/power` and
//! `/contacts` (while in contact; a contact's start and end are kept at any step) are decimated
//! to [`RecordOptions::robot_rate_hz`] (50 Hz by default): a sample is kept when it is the first
//! one in a new period of `1 / robot_rate_hz` of simulated time. The
//! wheel angles of the `/tf` wheel frames are integrated from every sample, not only the kept
//! ones. `cmd_vel`, paths, colony iterations and metrics are recorded at every call.

mod error;
mod fanout;
mod geometry;
mod layout;
mod mcap_file;
mod mcap_recorder;
mod output;
#[cfg(feature = "rerun")]
mod rerun_recorder;
mod ros2_recorder;
// The message fields are the ROS definitions' fields of the same names (listed in the module).
#[allow(missing_docs)]
pub mod ros2_msgs;
pub mod schemas;
mod types;

pub use error::RecordError;
pub use fanout::{Fanout, NoopRecorder, noop_recorder};
pub use layout::{FOXGLOVE_LAYOUT, foxglove_layout_for_map};
pub use mcap_recorder::{McapRecorder, mcap_recorder, topics};
#[cfg(feature = "rerun")]
pub use rerun_recorder::{RerunRecorder, blueprint, rerun_recorder};
pub use ros2_recorder::{Ros2Recorder, WHEEL_JOINTS, ros2_topics};
pub use types::{
    Attachment, ColonyIteration, ContactSample, MapLayer, McapProfile, PathKind, PheromoneEncoding,
    RecordMeta, RecordOptions, Recorder, RobotSample, RobotShape, WheelSample,
};
