//! Errors of the robot loader: each says which file and what is missing.

use std::path::PathBuf;

/// Why a robot description could not be turned into a differential-drive model.
#[derive(Debug, thiserror::Error)]
pub enum RobotError {
    /// A file could not be read.
    #[error("cannot read {path}: {error}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error (in the message, not repeated as a source).
        error: std::io::Error,
    },
    /// The file given as a robot is not XML at all (a Nav2 YAML, a TOML sidecar, ...).
    #[error("{path}: not a URDF (an XML <robot> description): {what}; pass the robot's .urdf")]
    NotUrdf {
        /// The file.
        path: PathBuf,
        /// What it looks like instead.
        what: String,
    },
    /// The URDF still holds xacro expressions this loader does not expand.
    #[error(
        "{urdf}: uses the xacro expression `{expression}`; expand it first (`xacro {urdf} > robot.urdf`) and pass the result"
    )]
    Xacro {
        /// The URDF's name.
        urdf: String,
        /// The first expression left.
        expression: String,
    },
    /// No motor constants: no sidecar beside the URDF and none named.
    #[error(
        "{urdf}: no motor constants for its wheel servos. antnav simulates the wheel motors (torque, current, speed) from a motor file, looked for beside the URDF as {sidecar}, which does not exist. In one step: add `--motors xl430-w250` (TurtleBot3 Burger) or `--motors xm430-w210` (Waffle, Waffle Pi), or `--motors FILE`; or save this template as {sidecar} and edit it to your servos:\n\n{template}"
    )]
    NoMotors {
        /// The URDF's name.
        urdf: String,
        /// Where the sidecar was looked for.
        sidecar: PathBuf,
        /// A sidecar template (the XL430-W250's figures).
        template: String,
    },
    /// `--motors NAME` names neither a preset nor a file.
    #[error("motors `{name}`: neither a preset ({presets}) nor a file that exists")]
    UnknownMotors {
        /// What was given.
        name: String,
        /// The preset names, comma separated.
        presets: String,
    },
    /// The URDF text is not well-formed XML or not a URDF `<robot>`.
    #[error("{urdf}: not a readable URDF: {message}")]
    Urdf {
        /// The URDF's name (file path or a label).
        urdf: String,
        /// The parser's message.
        message: String,
    },
    /// The joint tree is broken: a joint names a link that does not exist, a link has two parents,
    /// or there is no single root link.
    #[error("{urdf}: broken joint tree: {message}")]
    Tree {
        /// The URDF's name.
        urdf: String,
        /// What is wrong.
        message: String,
    },
    /// No wheel joint at all.
    #[error(
        "{urdf}: no wheel joints: expected joints named `wheel_left_joint` and `wheel_right_joint`, \
         or two continuous joints on the base link that share an axis; found no continuous joint"
    )]
    NoWheelJoints {
        /// The URDF's name.
        urdf: String,
    },
    /// Exactly one wheel joint where a differential drive needs two.
    #[error(
        "{urdf}: only one wheel joint (`{joint}`): a differential drive needs two continuous joints \
         on the base link that share an axis (or joints named `wheel_left_joint` and `wheel_right_joint`)"
    )]
    OneWheelJoint {
        /// The URDF's name.
        urdf: String,
        /// The one joint found.
        joint: String,
    },
    /// The robot steers its wheels (an Ackermann or steered-wheel base): a differential-drive
    /// model would turn it on the spot, which it cannot do.
    #[error(
        "{urdf}: not a differential drive: steering joints {joints} turn wheels about a vertical axis (an Ackermann or steered-wheel base); antnav simulates and tracks differential-drive robots only (two coaxial driven wheels, e.g. TurtleBot3)"
    )]
    Steered {
        /// The URDF's name.
        urdf: String,
        /// The steering joints, comma separated.
        joints: String,
    },
    /// Two or more candidate wheel joints, but no pair with a common axle line.
    #[error("{urdf}: wheel joints {joints} do not share an axis: {detail}")]
    WheelsNotCoaxial {
        /// The URDF's name.
        urdf: String,
        /// The joints considered, comma separated.
        joints: String,
        /// What did not line up.
        detail: String,
    },
    /// More than one coaxial pair of continuous joints and no names to choose by.
    #[error(
        "{urdf}: ambiguous wheel joints: {pairs} all qualify; name them `wheel_left_joint` and `wheel_right_joint`"
    )]
    AmbiguousWheels {
        /// The URDF's name.
        urdf: String,
        /// The qualifying pairs.
        pairs: String,
    },
    /// The wheels' axle is not horizontal or not across the robot (along base_link's y axis).
    #[error("{urdf}: wheel axle {axis} (in {base}) is not along the base link's y axis")]
    AxleNotLateral {
        /// The URDF's name.
        urdf: String,
        /// The base link.
        base: String,
        /// The axle direction, formatted.
        axis: String,
    },
    /// The wheel radius could not be found, or the two sources of it disagree.
    #[error("{urdf}: wheel radius of `{link}`: {message}")]
    WheelRadius {
        /// The URDF's name.
        urdf: String,
        /// The wheel link.
        link: String,
        /// What is wrong.
        message: String,
    },
    /// No link carries mass.
    #[error(
        "{urdf}: total mass is zero: no link has an <inertial> with a positive <mass> (links without <inertial> count as massless)"
    )]
    ZeroMass {
        /// The URDF's name.
        urdf: String,
    },
    /// A link has a negative mass or inertia.
    #[error("{urdf}: link `{link}`: {message}")]
    BadInertial {
        /// The URDF's name.
        urdf: String,
        /// The link.
        link: String,
        /// What is wrong.
        message: String,
    },
    /// A collision geometry this loader cannot project to the plane.
    #[error(
        "{urdf}: link `{link}`: {kind} collision geometry is not supported for the footprint (use box, cylinder, sphere or capsule)"
    )]
    UnsupportedGeometry {
        /// The URDF's name.
        urdf: String,
        /// The link.
        link: String,
        /// The geometry kind.
        kind: String,
    },
    /// No collision geometry at all, so no footprint.
    #[error("{urdf}: no collision geometry: the planar footprint needs at least one <collision>")]
    NoFootprint {
        /// The URDF's name.
        urdf: String,
    },
    /// The motor sidecar is not valid TOML.
    #[error("{file}: not valid TOML: {message}")]
    MotorToml {
        /// The sidecar file.
        file: String,
        /// The parser's message.
        message: String,
    },
    /// The motor sidecar lacks a field.
    #[error("{file}: missing field `{field}`")]
    MissingField {
        /// The sidecar file.
        file: String,
        /// The dotted field name, e.g. `motor.stall_torque_n_m`.
        field: String,
    },
    /// A motor sidecar field has the wrong type or an impossible value.
    #[error("{file}: field `{field}`: {message}")]
    InvalidField {
        /// The sidecar file.
        file: String,
        /// The dotted field name.
        field: String,
        /// What is wrong.
        message: String,
    },
}
