//! The robot model: a URDF read into a differential-drive model, and the DC motor model.
//!
//! [`load_urdf_file`] reads a URDF with urdf-rs and its motor sidecar TOML; the result is a
//! [`DiffDriveModel`]: wheel radius and separation, mass and yaw inertia (all links, parallel-axis
//! rule, in the base frame), the planar footprint, wheel limits and the motor constants.
//! [`DcMotor`] is the gear-motor model fitted to the published servo figures.
//!
//! Invariant: only this crate depends on urdf-rs; it reads files only in [`load`].

mod electronics;
mod error;
mod hull;
pub mod load;
mod model;
mod motor;

pub use electronics::{BaselineLoad, Electronics};
pub use error::RobotError;
pub use load::{
    Motors, load_electronics, load_motor_constants, load_robot, load_urdf_file, motor_sidecar_path,
};
pub use model::{
    DiffDriveModel, Footprint, LEFT_WHEEL_JOINT, RIGHT_WHEEL_JOINT, Wheel, WheelLimits, WheelSpeeds,
};
pub use motor::{DcMotor, MotorConstants};
