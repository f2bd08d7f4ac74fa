//! The differential-drive model and its construction from a parsed URDF.
//!
//! Frames: the model's planar frame is the base link (the parent of the two wheel joints)
//! projected to the ground plane: x forward, y left. For the Burger its origin is the axle centre.

use std::collections::{BTreeMap, VecDeque};

use nalgebra::{Isometry3, Matrix3, Point2, Point3, Translation3, UnitQuaternion, Vector3};

use crate::RobotError;
use crate::electronics::Electronics;
use crate::hull::{contains, convex_hull, distance_to_segment};
use crate::motor::{DcMotor, MotorConstants};

/// Name of the left wheel joint when found by name.
pub const LEFT_WHEEL_JOINT: &str = "wheel_left_joint";
/// Name of the right wheel joint when found by name.
pub const RIGHT_WHEEL_JOINT: &str = "wheel_right_joint";

/// Points per circle when projecting round collision shapes to the plane (multiples of 90°
/// included, so axis-aligned extremes are exact).
const CIRCLE_SAMPLES: usize = 32;
/// Two wheel axes are parallel when the sine of the angle between them is below this.
const AXIS_PARALLEL_SIN: f64 = 0.01;
/// The axle must be along base y within this cosine.
const AXLE_LATERAL_COS: f64 = 0.99;
/// A joint steers when its axis is vertical within this cosine (about 8°).
const STEER_VERTICAL_COS: f64 = 0.99;
/// Allowed disagreement between the collision radius and the axle height: this fraction of the
/// radius or 2 mm, whichever is larger.
const RADIUS_TOLERANCE_FRACTION: f64 = 0.05;

/// One drive wheel.
#[derive(Debug, Clone, PartialEq)]
pub struct Wheel {
    /// The wheel's joint.
    pub joint: String,
    /// The wheel's link.
    pub link: String,
    /// Ground contact point in the base frame (the joint origin projected to the plane), m.
    pub contact_base_m: Point2<f64>,
    /// The wheel link's moment of inertia about its joint axis (through the joint origin), kg·m².
    /// Excludes the motor's rotor (see [`MotorConstants::reflected_rotor_inertia_kg_m2`]).
    pub spin_inertia_kg_m2: f64,
}

/// The wheels' speed and torque limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelLimits {
    /// Maximum wheel speed, rad/s (`<limit velocity>`, else the motor's no-load speed).
    pub max_speed_rad_s: f64,
    /// Maximum wheel torque, N·m (`<limit effort>`, else the motor's stall torque).
    pub max_torque_n_m: f64,
}

/// The robot's outline in the plane: the convex hull of every collision shape projected to the
/// ground, in the base frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Footprint {
    /// Hull vertices, counter-clockwise, base frame, m.
    pub vertices_base_m: Vec<Point2<f64>>,
    /// Distance from the base origin to the farthest hull vertex, m.
    pub circumscribed_radius_m: f64,
    /// Distance from the base origin to the nearest hull edge (0 if the origin is outside), m.
    pub inscribed_radius_m: f64,
}

/// Left and right wheel speeds, rad/s (positive drives the robot forward).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelSpeeds {
    /// Left wheel, rad/s.
    pub left_rad_s: f64,
    /// Right wheel, rad/s.
    pub right_rad_s: f64,
}

/// A differential-drive robot: geometry, mass, inertia, limits and motors.
#[derive(Debug, Clone, PartialEq)]
pub struct DiffDriveModel {
    /// The URDF robot name.
    pub name: String,
    /// The base link (parent of the wheel joints); its planar projection is the robot frame.
    pub base_link: String,
    /// Left wheel (larger y).
    pub left_wheel: Wheel,
    /// Right wheel.
    pub right_wheel: Wheel,
    /// Wheel radius, m.
    pub wheel_radius_m: f64,
    /// Distance between the wheels' contact points, m.
    pub wheel_separation_m: f64,
    /// Height of the axle above the root link when the root is a ground frame distinct from the
    /// base link (e.g. `base_footprint`), m.
    pub axle_height_m: Option<f64>,
    /// Total mass of all links, kg.
    pub mass_kg: f64,
    /// Centre of mass in the base plane, m.
    pub com_base_m: Point2<f64>,
    /// Yaw moment of inertia about the vertical axis through the base origin, kg·m².
    pub yaw_inertia_about_base_kg_m2: f64,
    /// Yaw moment of inertia about the vertical axis through the centre of mass, kg·m².
    pub yaw_inertia_about_com_kg_m2: f64,
    /// Planar footprint.
    pub footprint: Footprint,
    /// Planar positions of caster links (links whose name contains `caster`), base frame, m.
    pub casters_base_m: Vec<Point2<f64>>,
    /// Wheel limits.
    pub wheel_limits: WheelLimits,
    /// Motor constants (from the sidecar).
    pub motor: MotorConstants,
    /// The other electronics' baseline power (from the sidecar's `[[electronics]]`; empty when
    /// the model is built from URDF text alone).
    pub electronics: Electronics,
}

impl DiffDriveModel {
    /// Builds the model from URDF text. `urdf_name` names it in errors; `motor` holds the motor
    /// constants (normally read from the sidecar, see [`crate::load_urdf_file`]).
    pub fn from_urdf_str(
        urdf: &str,
        urdf_name: &str,
        motor: MotorConstants,
    ) -> Result<Self, RobotError> {
        let robot = urdf_rs::read_from_string(urdf).map_err(|e| RobotError::Urdf {
            urdf: urdf_name.to_owned(),
            message: e.to_string(),
        })?;
        Self::from_urdf(&robot, urdf_name, motor)
    }

    /// Builds the model from a parsed URDF.
    pub fn from_urdf(
        robot: &urdf_rs::Robot,
        urdf_name: &str,
        motor: MotorConstants,
    ) -> Result<Self, RobotError> {
        // Wheels first: a URDF that lost a wheel joint usually also has an orphaned wheel link,
        // and "no wheel joint" is the more useful message.
        let (left_joint, right_joint) = find_wheel_joints(robot, urdf_name)?;
        let tree = Tree::new(robot, urdf_name)?;
        let base = left_joint.parent.link.clone();
        let root_from_base = tree.root_from(&base);
        let base_from_root = root_from_base.inverse();
        let base_from = |link: &str| base_from_root * tree.root_from(link);

        // Wheels: contact points and axle.
        let wheel = |joint: &urdf_rs::Joint| Wheel {
            joint: joint.name.clone(),
            link: joint.child.link.clone(),
            contact_base_m: Point2::new(joint.origin.xyz[0], joint.origin.xyz[1]),
            spin_inertia_kg_m2: robot
                .links
                .iter()
                .find(|l| l.name == joint.child.link)
                .map_or(0.0, |l| spin_inertia(&l.inertial, joint)),
        };
        let left_wheel = wheel(left_joint);
        let right_wheel = wheel(right_joint);
        let axis = joint_axis_in_parent(left_joint);
        if axis.y.abs() < AXLE_LATERAL_COS {
            return Err(RobotError::AxleNotLateral {
                urdf: urdf_name.to_owned(),
                base: base.clone(),
                axis: format!("({:.4}, {:.4}, {:.4})", axis.x, axis.y, axis.z),
            });
        }
        let wheel_separation_m = (left_wheel.contact_base_m - right_wheel.contact_base_m).norm();

        // Wheel radius from the collision geometry, cross-checked with the axle height.
        let axle_height_m = (tree.root != base).then(|| {
            let root_from_joint = root_from_base * pose_to_isometry(&left_joint.origin);
            root_from_joint.translation.vector.z
        });
        let wheel_radius_m = wheel_radius(robot, left_joint, axle_height_m, urdf_name)?;

        // Mass and yaw inertia, summed over links in the base frame (parallel-axis rule).
        let mut mass_kg = 0.0;
        let mut first_moment = Vector3::zeros();
        let mut yaw_inertia_about_base_kg_m2 = 0.0;
        for link in &robot.links {
            let inertial = &link.inertial;
            let m = inertial.mass.value;
            if m.is_nan() || m < 0.0 || !m.is_finite() {
                return Err(RobotError::BadInertial {
                    urdf: urdf_name.to_owned(),
                    link: link.name.clone(),
                    message: format!("mass {m} must be finite and >= 0"),
                });
            }
            if m == 0.0 {
                continue;
            }
            let base_from_inertial = base_from(&link.name) * pose_to_isometry(&inertial.origin);
            let c = base_from_inertial.translation.vector;
            let i = &inertial.inertia;
            let local = Matrix3::new(
                i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
            );
            let r = base_from_inertial
                .rotation
                .to_rotation_matrix()
                .into_inner();
            let rotated = r * local * r.transpose();
            if rotated[(2, 2)] < 0.0 {
                return Err(RobotError::BadInertial {
                    urdf: urdf_name.to_owned(),
                    link: link.name.clone(),
                    message: format!("yaw inertia {} is negative", rotated[(2, 2)]),
                });
            }
            mass_kg += m;
            first_moment += c * m;
            yaw_inertia_about_base_kg_m2 += rotated[(2, 2)] + m * (c.x * c.x + c.y * c.y);
        }
        if mass_kg <= 0.0 {
            return Err(RobotError::ZeroMass {
                urdf: urdf_name.to_owned(),
            });
        }
        let com = first_moment / mass_kg;
        let com_base_m = Point2::new(com.x, com.y);
        let yaw_inertia_about_com_kg_m2 =
            yaw_inertia_about_base_kg_m2 - mass_kg * com_base_m.coords.norm_squared();

        // Footprint.
        let mut points = Vec::new();
        for link in &robot.links {
            let base_from_link = base_from(&link.name);
            for collision in &link.collision {
                let frame = base_from_link * pose_to_isometry(&collision.origin);
                project_geometry(&collision.geometry, &frame, &mut points).map_err(|kind| {
                    RobotError::UnsupportedGeometry {
                        urdf: urdf_name.to_owned(),
                        link: link.name.clone(),
                        kind: kind.to_owned(),
                    }
                })?;
            }
        }
        if points.is_empty() {
            return Err(RobotError::NoFootprint {
                urdf: urdf_name.to_owned(),
            });
        }
        let footprint = footprint(&points);

        let casters_base_m = robot
            .links
            .iter()
            .filter(|l| l.name.to_lowercase().contains("caster"))
            .map(|l| {
                let t = base_from(&l.name).translation.vector;
                Point2::new(t.x, t.y)
            })
            .collect();

        let limit = |f: fn(&urdf_rs::JointLimit) -> f64, fallback: f64| {
            let value = f(&left_joint.limit).min(f(&right_joint.limit));
            if value > 0.0 && value.is_finite() {
                value
            } else {
                fallback
            }
        };
        let wheel_limits = WheelLimits {
            max_speed_rad_s: limit(|l| l.velocity, motor.no_load_speed_rad_s),
            max_torque_n_m: limit(|l| l.effort, motor.stall_torque_n_m),
        };

        Ok(Self {
            name: robot.name.clone(),
            base_link: base,
            left_wheel,
            right_wheel,
            wheel_radius_m,
            wheel_separation_m,
            axle_height_m,
            mass_kg,
            com_base_m,
            yaw_inertia_about_base_kg_m2,
            yaw_inertia_about_com_kg_m2,
            footprint,
            casters_base_m,
            wheel_limits,
            motor,
            electronics: Electronics::default(),
        })
    }

    /// The DC motor model fitted to this robot's motor constants.
    pub fn dc_motor(&self) -> DcMotor {
        DcMotor::from_constants(&self.motor)
    }

    /// Top forward speed with both wheels at their speed limit, m/s.
    pub fn max_linear_speed_m_s(&self) -> f64 {
        self.wheel_limits.max_speed_rad_s * self.wheel_radius_m
    }

    /// Top spin rate with the wheels at their speed limit in opposite directions, rad/s.
    pub fn max_angular_speed_rad_s(&self) -> f64 {
        2.0 * self.max_linear_speed_m_s() / self.wheel_separation_m
    }

    /// The forward acceleration limit of the drivetrain: both wheels at the servo's profile
    /// acceleration, `r·α_profile`, m/s².
    pub fn max_linear_accel_mps2(&self) -> f64 {
        self.wheel_radius_m * self.motor.profile_acceleration_rad_s2
    }

    /// The yaw acceleration limit of the drivetrain: the wheels at the profile acceleration in
    /// opposite directions, `2·r·α_profile / separation`, rad/s².
    pub fn max_angular_accel_radps2(&self) -> f64 {
        2.0 * self.max_linear_accel_mps2() / self.wheel_separation_m
    }

    /// Wheel speeds for a unicycle command (forward speed `v_m_s`, yaw rate `omega_rad_s`),
    /// scaled down together (keeping the curvature) when either wheel would exceed its limit.
    /// Non-finite inputs give zero speeds.
    pub fn wheel_speeds_from_unicycle(&self, v_m_s: f64, omega_rad_s: f64) -> WheelSpeeds {
        if !v_m_s.is_finite() || !omega_rad_s.is_finite() {
            return WheelSpeeds {
                left_rad_s: 0.0,
                right_rad_s: 0.0,
            };
        }
        let half_track = self.wheel_separation_m / 2.0;
        let left = (v_m_s - omega_rad_s * half_track) / self.wheel_radius_m;
        let right = (v_m_s + omega_rad_s * half_track) / self.wheel_radius_m;
        let peak = left.abs().max(right.abs());
        let scale = if peak > self.wheel_limits.max_speed_rad_s {
            self.wheel_limits.max_speed_rad_s / peak
        } else {
            1.0
        };
        WheelSpeeds {
            left_rad_s: left * scale,
            right_rad_s: right * scale,
        }
    }

    /// The unicycle twist (forward speed m/s, yaw rate rad/s) of rolling wheels.
    pub fn unicycle_from_wheel_speeds(&self, wheels: WheelSpeeds) -> (f64, f64) {
        let r = self.wheel_radius_m;
        let v = r * (wheels.left_rad_s + wheels.right_rad_s) / 2.0;
        let omega = r * (wheels.right_rad_s - wheels.left_rad_s) / self.wheel_separation_m;
        (v, omega)
    }
}

/// The joint tree: every link's pose in the root link's frame.
struct Tree {
    root: String,
    root_from_link: BTreeMap<String, Isometry3<f64>>,
}

impl Tree {
    fn new(robot: &urdf_rs::Robot, urdf_name: &str) -> Result<Self, RobotError> {
        let broken = |message: String| RobotError::Tree {
            urdf: urdf_name.to_owned(),
            message,
        };
        let mut names = BTreeMap::new();
        for link in &robot.links {
            if names.insert(link.name.as_str(), ()).is_some() {
                return Err(broken(format!("link `{}` is defined twice", link.name)));
            }
        }
        let mut parent_of: BTreeMap<&str, &urdf_rs::Joint> = BTreeMap::new();
        for joint in &robot.joints {
            for end in [&joint.parent.link, &joint.child.link] {
                if !names.contains_key(end.as_str()) {
                    return Err(broken(format!(
                        "joint `{}` names link `{end}`, which is not defined",
                        joint.name
                    )));
                }
            }
            if let Some(other) = parent_of.insert(joint.child.link.as_str(), joint) {
                return Err(broken(format!(
                    "link `{}` is the child of both `{}` and `{}`",
                    joint.child.link, other.name, joint.name
                )));
            }
        }
        let roots: Vec<&str> = robot
            .links
            .iter()
            .map(|l| l.name.as_str())
            .filter(|n| !parent_of.contains_key(n))
            .collect();
        let root = match roots.as_slice() {
            [root] => (*root).to_owned(),
            [] => return Err(broken("no root link (the joints form a cycle)".to_owned())),
            many => {
                return Err(broken(format!(
                    "{} root links ({}); expected one",
                    many.len(),
                    many.join(", ")
                )));
            }
        };
        let mut root_from_link = BTreeMap::new();
        root_from_link.insert(root.clone(), Isometry3::identity());
        let mut queue = VecDeque::from([root.clone()]);
        while let Some(link) = queue.pop_front() {
            let root_from_parent = root_from_link[&link];
            for joint in robot.joints.iter().filter(|j| j.parent.link == link) {
                let pose = root_from_parent * pose_to_isometry(&joint.origin);
                root_from_link.insert(joint.child.link.clone(), pose);
                queue.push_back(joint.child.link.clone());
            }
        }
        if root_from_link.len() != robot.links.len() {
            return Err(broken(
                "some links are not reachable from the root (a cycle)".to_owned(),
            ));
        }
        Ok(Self {
            root,
            root_from_link,
        })
    }

    fn root_from(&self, link: &str) -> Isometry3<f64> {
        // Every link is in the map (checked in `new`).
        self.root_from_link
            .get(link)
            .copied()
            .unwrap_or_else(Isometry3::identity)
    }
}

/// A URDF pose (xyz, fixed-axis roll-pitch-yaw) as an isometry `parent_from_child`.
fn pose_to_isometry(pose: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = *pose.xyz;
    let [roll, pitch, yaw] = *pose.rpy;
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(roll, pitch, yaw),
    )
}

/// A link's moment of inertia about its joint's axis line through the joint origin (the child
/// frame's origin), parallel-axis term included, kg·m².
fn spin_inertia(inertial: &urdf_rs::Inertial, joint: &urdf_rs::Joint) -> f64 {
    let [x, y, z] = *joint.axis.xyz;
    let axis = Vector3::new(x, y, z);
    let norm = axis.norm();
    if norm == 0.0 {
        return 0.0;
    }
    let axis = axis / norm;
    let frame = pose_to_isometry(&inertial.origin);
    let i = &inertial.inertia;
    let local = Matrix3::new(
        i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
    );
    let r = frame.rotation.to_rotation_matrix().into_inner();
    let about_com = (r * local * r.transpose()).dot(&(axis * axis.transpose()));
    let offset = frame.translation.vector;
    let off_axis_sq = (offset - axis * offset.dot(&axis)).norm_squared();
    about_com + inertial.mass.value * off_axis_sq
}

/// A joint's axis expressed in its parent link's frame (unit length, or zero for a zero axis).
fn joint_axis_in_parent(joint: &urdf_rs::Joint) -> Vector3<f64> {
    let [x, y, z] = *joint.axis.xyz;
    let axis = pose_to_isometry(&joint.origin).rotation * Vector3::new(x, y, z);
    let norm = axis.norm();
    if norm > 0.0 { axis / norm } else { axis }
}

/// The joints that steer a wheel: revolute or continuous about a vertical axis (in their
/// parent's frame), with a continuous joint (the wheel) below them.
fn steering_joints(robot: &urdf_rs::Robot) -> Vec<&urdf_rs::Joint> {
    let below_has_wheel = |link: &str| {
        let mut stack = vec![link.to_owned()];
        let mut seen = std::collections::HashSet::new();
        while let Some(l) = stack.pop() {
            if !seen.insert(l.clone()) {
                continue;
            }
            for j in robot.joints.iter().filter(|j| j.parent.link == l) {
                if j.joint_type == urdf_rs::JointType::Continuous
                    && joint_axis_in_parent(j).z.abs() < STEER_VERTICAL_COS
                {
                    return true;
                }
                stack.push(j.child.link.clone());
            }
        }
        false
    };
    robot
        .joints
        .iter()
        .filter(|j| {
            matches!(
                j.joint_type,
                urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous
            ) && joint_axis_in_parent(j).z.abs() >= STEER_VERTICAL_COS
                && below_has_wheel(&j.child.link)
        })
        .collect()
}

/// Picks the two wheel joints: by name, else as the one coaxial pair of continuous joints on a
/// common parent (preferring a parent named `base_link`). Returns (left, right), left at larger y.
fn find_wheel_joints<'r>(
    robot: &'r urdf_rs::Robot,
    urdf_name: &str,
) -> Result<(&'r urdf_rs::Joint, &'r urdf_rs::Joint), RobotError> {
    let steering = steering_joints(robot);
    if !steering.is_empty() {
        return Err(RobotError::Steered {
            urdf: urdf_name.to_owned(),
            joints: steering
                .iter()
                .map(|j| format!("`{}`", j.name))
                .collect::<Vec<_>>()
                .join(", "),
        });
    }
    let by_name = |name: &str| robot.joints.iter().find(|j| j.name == name);
    if let (Some(left), Some(right)) = (by_name(LEFT_WHEEL_JOINT), by_name(RIGHT_WHEEL_JOINT)) {
        if left.parent.link != right.parent.link {
            return Err(RobotError::WheelsNotCoaxial {
                urdf: urdf_name.to_owned(),
                joints: format!("`{}`, `{}`", left.name, right.name),
                detail: format!(
                    "their parents differ (`{}` and `{}`)",
                    left.parent.link, right.parent.link
                ),
            });
        }
        coaxial(left, right).map_err(|detail| RobotError::WheelsNotCoaxial {
            urdf: urdf_name.to_owned(),
            joints: format!("`{}`, `{}`", left.name, right.name),
            detail,
        })?;
        return Ok((left, right));
    }
    let continuous: Vec<&urdf_rs::Joint> = robot
        .joints
        .iter()
        .filter(|j| j.joint_type == urdf_rs::JointType::Continuous)
        .collect();
    let on_base_link: Vec<&urdf_rs::Joint> = continuous
        .iter()
        .copied()
        .filter(|j| j.parent.link == "base_link")
        .collect();
    let candidates = if on_base_link.len() >= 2 {
        on_base_link
    } else {
        continuous
    };
    match candidates.as_slice() {
        [] => {
            return match by_name(LEFT_WHEEL_JOINT).or_else(|| by_name(RIGHT_WHEEL_JOINT)) {
                Some(one) => Err(RobotError::OneWheelJoint {
                    urdf: urdf_name.to_owned(),
                    joint: one.name.clone(),
                }),
                None => Err(RobotError::NoWheelJoints {
                    urdf: urdf_name.to_owned(),
                }),
            };
        }
        [one] => {
            return Err(RobotError::OneWheelJoint {
                urdf: urdf_name.to_owned(),
                joint: one.name.clone(),
            });
        }
        _ => {}
    }
    let mut pairs = Vec::new();
    let mut first_failure = None;
    for (i, a) in candidates.iter().enumerate() {
        for b in &candidates[i + 1..] {
            let result = if a.parent.link == b.parent.link {
                coaxial(a, b)
            } else {
                Err(format!(
                    "`{}` and `{}` have different parents",
                    a.name, b.name
                ))
            };
            match result {
                Ok(()) => pairs.push((*a, *b)),
                Err(detail) => {
                    first_failure.get_or_insert(detail);
                }
            }
        }
    }
    let joints = candidates
        .iter()
        .map(|j| format!("`{}`", j.name))
        .collect::<Vec<_>>()
        .join(", ");
    match pairs.as_slice() {
        [] => Err(RobotError::WheelsNotCoaxial {
            urdf: urdf_name.to_owned(),
            joints,
            detail: first_failure.unwrap_or_default(),
        }),
        [(a, b)] => Ok(if a.origin.xyz[1] >= b.origin.xyz[1] {
            (*a, *b)
        } else {
            (*b, *a)
        }),
        many => Err(RobotError::AmbiguousWheels {
            urdf: urdf_name.to_owned(),
            pairs: many
                .iter()
                .map(|(a, b)| format!("(`{}`, `{}`)", a.name, b.name))
                .collect::<Vec<_>>()
                .join(", "),
        }),
    }
}

/// Whether two joints on the same parent turn about one axle line.
fn coaxial(a: &urdf_rs::Joint, b: &urdf_rs::Joint) -> Result<(), String> {
    let axis_a = joint_axis_in_parent(a);
    let axis_b = joint_axis_in_parent(b);
    if axis_a.norm() == 0.0 || axis_b.norm() == 0.0 {
        return Err("a joint axis is zero".to_owned());
    }
    let sin = axis_a.cross(&axis_b).norm();
    if sin > AXIS_PARALLEL_SIN {
        return Err(format!(
            "their axes differ by {:.2}° (in `{}`)",
            sin.clamp(-1.0, 1.0).asin().to_degrees(),
            a.parent.link
        ));
    }
    let [ax, ay, az] = *a.origin.xyz;
    let [bx, by, bz] = *b.origin.xyz;
    let offset = Vector3::new(bx - ax, by - ay, bz - az);
    if offset.norm() == 0.0 {
        return Err("their origins coincide".to_owned());
    }
    let off_line_m = offset.cross(&axis_a).norm();
    if off_line_m > AXIS_PARALLEL_SIN * offset.norm() {
        return Err(format!(
            "`{}`'s origin is {off_line_m:.4} m off `{}`'s axle line",
            b.name, a.name
        ));
    }
    Ok(())
}

/// The wheel radius from the wheel link's collision cylinder (or sphere), cross-checked with the
/// axle height when known; the axle height alone when the link has no round collision shape.
fn wheel_radius(
    robot: &urdf_rs::Robot,
    joint: &urdf_rs::Joint,
    axle_height_m: Option<f64>,
    urdf_name: &str,
) -> Result<f64, RobotError> {
    let link_name = &joint.child.link;
    let problem = |message: String| RobotError::WheelRadius {
        urdf: urdf_name.to_owned(),
        link: link_name.clone(),
        message,
    };
    let collision_radius = robot
        .links
        .iter()
        .find(|l| &l.name == link_name)
        .and_then(|link| {
            link.collision.iter().find_map(|c| match c.geometry {
                urdf_rs::Geometry::Cylinder { radius, .. }
                | urdf_rs::Geometry::Sphere { radius } => Some(radius),
                _ => None,
            })
        });
    match (collision_radius, axle_height_m) {
        (Some(r), _) if r.is_nan() || r <= 0.0 || !r.is_finite() => {
            Err(problem(format!("collision radius {r} m is not positive")))
        }
        (Some(r), Some(h)) => {
            if (r - h).abs() > (RADIUS_TOLERANCE_FRACTION * r).max(0.002) {
                Err(problem(format!(
                    "collision radius {r} m disagrees with the axle height {h:.4} m above the root link"
                )))
            } else {
                Ok(r)
            }
        }
        (Some(r), None) => Ok(r),
        (None, Some(h)) if h > 0.0 => Ok(h),
        _ => Err(problem(
            "no collision cylinder or sphere and no ground frame to measure the axle height from"
                .to_owned(),
        )),
    }
}

/// Appends the planar projection of a collision shape (in `base_from_shape`) to `points`.
/// Returns the kind name of an unsupported shape.
fn project_geometry(
    geometry: &urdf_rs::Geometry,
    base_from_shape: &Isometry3<f64>,
    points: &mut Vec<Point2<f64>>,
) -> Result<(), &'static str> {
    let mut push = |p: Point3<f64>| {
        let q = base_from_shape * p;
        points.push(Point2::new(q.x, q.y));
    };
    let circle = |k: usize| {
        let theta = std::f64::consts::TAU * k as f64 / CIRCLE_SAMPLES as f64;
        (theta.cos(), theta.sin())
    };
    match *geometry {
        urdf_rs::Geometry::Box { ref size } => {
            let [a, b, c] = **size;
            for sx in [-0.5, 0.5] {
                for sy in [-0.5, 0.5] {
                    for sz in [-0.5, 0.5] {
                        push(Point3::new(sx * a, sy * b, sz * c));
                    }
                }
            }
        }
        urdf_rs::Geometry::Cylinder { radius, length } => {
            for k in 0..CIRCLE_SAMPLES {
                let (c, s) = circle(k);
                for sz in [-0.5, 0.5] {
                    push(Point3::new(radius * c, radius * s, sz * length));
                }
            }
        }
        urdf_rs::Geometry::Capsule { radius, length } => {
            // The cylinder part plus the end spheres' outlines (a sphere projects to a circle).
            for k in 0..CIRCLE_SAMPLES {
                let (c, s) = circle(k);
                for sz in [-0.5, 0.5] {
                    push(Point3::new(radius * c, radius * s, sz * length));
                }
            }
            for sz in [-0.5, 0.5] {
                let centre = base_from_shape * Point3::new(0.0, 0.0, sz * length);
                for k in 0..CIRCLE_SAMPLES {
                    let (c, s) = circle(k);
                    points.push(Point2::new(centre.x + radius * c, centre.y + radius * s));
                }
            }
        }
        urdf_rs::Geometry::Sphere { radius } => {
            let centre = base_from_shape * Point3::origin();
            for k in 0..CIRCLE_SAMPLES {
                let (c, s) = circle(k);
                points.push(Point2::new(centre.x + radius * c, centre.y + radius * s));
            }
        }
        urdf_rs::Geometry::Mesh { .. } => return Err("mesh"),
    }
    Ok(())
}

fn footprint(points: &[Point2<f64>]) -> Footprint {
    let vertices_base_m = convex_hull(points);
    let origin = Point2::origin();
    let circumscribed_radius_m = vertices_base_m
        .iter()
        .map(|p| p.coords.norm())
        .fold(0.0, f64::max);
    let inscribed_radius_m = if contains(&vertices_base_m, &origin) {
        (0..vertices_base_m.len())
            .map(|i| {
                distance_to_segment(
                    &origin,
                    &vertices_base_m[i],
                    &vertices_base_m[(i + 1) % vertices_base_m.len()],
                )
            })
            .fold(f64::INFINITY, f64::min)
    } else {
        0.0
    };
    Footprint {
        vertices_base_m,
        circumscribed_radius_m,
        inscribed_radius_m,
    }
}
