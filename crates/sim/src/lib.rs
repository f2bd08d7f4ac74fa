//! Rigid-body simulation of a differential-drive robot in a world of static obstacles.
//!
//! [`Sim`] holds a rapier2d world (zero gravity, top down): the world's obstacles as static
//! colliders from their true shapes, and the robot as one dynamic body with the model's mass,
//! yaw inertia and footprint, CCD on. The wheels are force elements: each has a spin state and
//! inertia (wheel link plus rotor reflected through the gear), a velocity profile and PI loop
//! (its own 1 ms period, anti-windup by clamping to the voltage headroom) setting the motor
//! voltage within the supply and the stall current, the DC motor model of `antnav-robot` with
//! gear friction, tyre rolling resistance, and a Coulomb friction contact bounded by μ·N; the
//! caster adds a bounded resistance. Power is reported in three parts (motion, servo standby,
//! the other electronics' baseline); [`EnergyScope`] picks which score a path. [`Sim::step`] advances one fixed
//! step and returns a [`SimStep`] (pose, twist, per-wheel ω, torque, current, voltage, power,
//! energy, contacts); [`Sim::run`] drives a [`SimObserver`].
//!
//! Invariants: no file IO, no clock, no global state; the same inputs give a bit-identical
//! trajectory. Only this crate depends on rapier2d; glam types stay at the rapier boundary.

mod config;
mod error;
mod obstacles;
mod servo;
mod sim;
mod telemetry;
mod traction;

pub use config::SimConfig;
pub use error::SimError;
pub use sim::{DriveCommand, Sim};
pub use telemetry::{
    Contact, EnergyScope, NoopSimObserver, PEAK_POWER_WINDOW_S, SimObserver, SimStep,
    TrajectorySummary, Twist, WheelTelemetry,
};
