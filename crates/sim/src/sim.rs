//! The simulator: a rapier2d world (zero gravity, top down) with the robot as one dynamic body
//! driven by wheel force elements.
//!
//! Each step (fixed `dt = 1 / physics_hz`):
//! 1. the command becomes wheel-speed goals within the wheel speed limit (both wheels scaled
//!    together, so the curvature is kept);
//! 2. each servo runs the step in whole control periods (`SimConfig::servo_period_s`, 1 ms):
//!    its velocity profile ramps the set point at the profile acceleration, its PI loop sets
//!    the motor voltage within the supply and the drive's current limit (the stall current),
//!    and the wheel's spin is integrated under the voltage, the back-EMF, the gear friction, the
//!    tyre's rolling resistance and the previous step's ground reaction;
//! 3. the ground forces (wheel traction bounded by μ·N, caster resistance bounded by c·N) are
//!    solved at the velocity level together with the wheels' spin (see [`crate::traction`]);
//!    each wheel's end speed is corrected by the change of its ground force from the previous
//!    step;
//! 4. those forces are applied to the body at the contact points and rapier steps the body
//!    against the static obstacles (CCD on, so nothing tunnels);
//! 5. the wheel speeds, motor currents, torques and powers are updated and reported.
//!
//! Because the servos keep their own period, the loop and the energy it draws do not depend on
//! the physics rate: the stop-go-spin script's motion energy is within 0.1 % of its 1000 Hz
//! value from 20 Hz up, and within 0.6 % at 1 Hz (`tests/energy.rs`).
//!
//! Normal loads: the weight `m·g` is shared equally by the ground contacts — two wheels and
//! each caster (a third each on the Burger, 3.276 N), with no load transfer. A lever-rule
//! split from the centre of mass would put ~5 % on the caster, and load transfer needs the
//! centre of mass's height; but the published base inertial origin at the axle centre is a
//! modelling convention, not a measured centre of mass, so neither is known. What the normal
//! loads change is small: they bound the traction (μ·N, not reached below the profile
//! acceleration of 2.475 m/s²) and set the caster's and tyres' resistance, whose ±50 % change
//! the motion energy by ±1.5 % and ±0.6 %. Transfer at the profile's 2.475 m/s² with a centre
//! of mass 5 cm high would move `m·a·h / 0.081 m` ≈ 1.5 N between caster and wheels for the
//! ~0.1 s of a start or stop: under 0.1 % of the script's motion energy. The drivetrain's
//! limits that matter are modelled instead: the profile acceleration
//! ([`antnav_robot::DiffDriveModel::max_linear_accel_mps2`]) and the current limit.
//!
//! Open space: rapier is stepped whenever an obstacle's bounding box is within a margin of the
//! robot's circumscribed circle (and always when [`SimConfig::always_step_rapier`] is set). Far
//! from every obstacle nothing can touch the robot, so the body's free motion under the ground
//! forces is integrated directly with rapier's own scheme (its substeps of symplectic Euler,
//! constant force over the step) and written back to rapier before it is needed again. This
//! skips rapier's fixed per-step cost where it has nothing to do; a test checks the two paths
//! agree.
//!
//! Power: each servo draws `U·I_standby + max(0, V·i)` (no regeneration into the supply). It is
//! reported in three parts: motion (the servos' draw above standby, what the path changes),
//! standby (`2·U·I_standby`), and the baseline of the robot's other electronics (the model's
//! [`antnav_robot::Electronics`], constant, not part of `power_w`). Energy is the sum of
//! power × dt over the steps, per part.

use antnav_robot::{DcMotor, DiffDriveModel, WheelSpeeds};
use antnav_world::World;
use nalgebra::{Isometry2, Point2, Vector2};
use rapier2d::prelude::{
    BroadPhaseBvh, CCDSolver, ColliderBuilder, ColliderHandle, ColliderSet, ImpulseJointSet,
    IntegrationParameters, IslandManager, MassProperties, MultibodyJointSet, NarrowPhase,
    PhysicsPipeline, Pose, RigidBodyBuilder, RigidBodyHandle, RigidBodySet, SoftBodySet, Vector,
};

use crate::obstacles::{collider_for, from_glam, to_glam};
use crate::servo::{Servo, ServoStep, VelocityLoop};
use crate::telemetry::{Contact, SimObserver, SimStep, Twist, WheelTelemetry};
use crate::traction::{GroundContact, TractionSolver};
use crate::{SimConfig, SimError};

/// What the robot is told to do for one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DriveCommand {
    /// Forward speed and yaw rate (converted to wheel speeds with the model's limits).
    Unicycle {
        /// Forward speed, m/s.
        v_m_s: f64,
        /// Yaw rate, rad/s.
        omega_rad_s: f64,
    },
    /// Wheel speeds directly (scaled together into the speed limit).
    Wheels(WheelSpeeds),
}

impl DriveCommand {
    /// Stand still.
    pub const STOP: DriveCommand = DriveCommand::Unicycle {
        v_m_s: 0.0,
        omega_rad_s: 0.0,
    };
}

/// rapier's state, owned by the simulator (nothing global).
struct Physics {
    pipeline: PhysicsPipeline,
    params: IntegrationParameters,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd: CCDSolver,
}

impl Physics {
    fn step(&mut self) {
        self.pipeline.step(
            Vector::ZERO,
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            &(),
            &(),
        );
    }
}

/// A differential-drive robot in a world of static obstacles.
pub struct Sim {
    config: SimConfig,
    model: DiffDriveModel,
    motor: DcMotor,
    gains: VelocityLoop,
    dt_s: f64,
    wheel_inertia_kg_m2: f64,
    physics: Physics,
    robot: RigidBodyHandle,
    robot_collider: ColliderHandle,
    servos: [Servo; 2],
    traction: TractionSolver,
    /// Ground contacts in the robot frame relative to the base origin: left, right, casters.
    contacts_base_m: Vec<Point2<f64>>,
    /// Solver scratch and warm start (robot frame, N).
    forces_n: Vec<Vector2<f64>>,
    free_slip_m_s: Vec<Vector2<f64>>,
    /// The body's state (the truth in open space; read back from rapier after each rapier step).
    body: BodyState,
    /// Whether rapier's copy of the body is current.
    rapier_current: bool,
    clearance: Clearance,
    step_index: u64,
    /// Normal load on each drive wheel, N.
    wheel_normal_load_n: f64,
    energy_j: f64,
    /// Both servos' standby power, W.
    power_standby_w: f64,
    /// The other electronics' power, W.
    power_baseline_w: f64,
    energy_motion_j: f64,
    energy_standby_j: f64,
    energy_baseline_j: f64,
}

/// The robot body's planar state, world frame, f64.
#[derive(Debug, Clone, Copy, PartialEq)]
struct BodyState {
    com_m: Vector2<f64>,
    yaw_rad: f64,
    com_velocity_m_s: Vector2<f64>,
    yaw_rate_rad_s: f64,
}

/// Distance bookkeeping for the open-space shortcut.
#[derive(Debug, Clone)]
struct Clearance {
    /// Obstacle bounding boxes (min, max), world frame.
    boxes: Vec<(Vector2<f64>, Vector2<f64>)>,
    /// The robot's circumscribed radius about its base origin, m.
    robot_radius_m: f64,
    /// Where the clearance was last measured (base origin).
    measured_at_m: Vector2<f64>,
    /// Gap between the robot's circle and the nearest box there, m (infinite when none).
    gap_m: f64,
}

/// Obstacles nearer than this (plus three steps of travel) make the step go through rapier, m.
const NEAR_MARGIN_M: f64 = 0.05;

impl Clearance {
    /// Whether an obstacle box may be within `margin_m` of the robot at `base_m`.
    fn near(&mut self, base_m: Vector2<f64>, margin_m: f64) -> bool {
        let moved_m = (base_m - self.measured_at_m).norm();
        if self.gap_m - moved_m > margin_m {
            return false;
        }
        self.measured_at_m = base_m;
        self.gap_m = self
            .boxes
            .iter()
            .map(|(min, max)| {
                let dx = (min.x - base_m.x).max(base_m.x - max.x).max(0.0);
                let dy = (min.y - base_m.y).max(base_m.y - max.y).max(0.0);
                dx.hypot(dy)
            })
            .fold(f64::INFINITY, f64::min)
            - self.robot_radius_m;
        self.gap_m <= margin_m
    }
}

impl std::fmt::Debug for Sim {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Sim")
            .field("robot", &self.model.name)
            .field("time_s", &self.time_s())
            .field("world_from_robot", &self.world_from_robot())
            .finish_non_exhaustive()
    }
}

impl Sim {
    /// Sets up `world` with the robot `model` at `world_from_robot` (its base origin and heading).
    pub fn new(
        world: &World,
        model: &DiffDriveModel,
        world_from_robot: Isometry2<f64>,
        config: SimConfig,
    ) -> Result<Self, SimError> {
        config.validate()?;
        let start = world_from_robot.translation.vector;
        let yaw = world_from_robot.rotation.angle();
        if !(start.x.is_finite() && start.y.is_finite() && yaw.is_finite()) {
            return Err(SimError::BadStart {
                x_m: start.x,
                y_m: start.y,
                yaw_rad: yaw,
            });
        }
        let dt_s = config.dt_s();
        let mut params = IntegrationParameters {
            dt: dt_s as f32,
            ..IntegrationParameters::default()
        };
        // The robot is ~0.1 m across: scale rapier's tolerances (slop 0.5 mm, prediction 2 mm).
        params.length_unit = 0.1;
        params.min_ccd_dt = params.dt / 100.0;
        let mut physics = Physics {
            pipeline: PhysicsPipeline::new(),
            params,
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            bodies: RigidBodySet::new(),
            colliders: ColliderSet::new(),
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
        };

        // Static obstacles on one fixed body.
        let ground = physics.bodies.insert(RigidBodyBuilder::fixed());
        for (index, shape) in world.obstacles.iter().enumerate() {
            let collider = collider_for(index, shape)?
                .friction(config.body_friction as f32)
                .restitution(0.0);
            physics
                .colliders
                .insert_with_parent(collider, ground, &mut physics.bodies);
        }

        // The robot: its frame is the base frame; mass and inertia from the model.
        let footprint: Vec<Vector> = model
            .footprint
            .vertices_base_m
            .iter()
            .map(to_glam)
            .collect();
        let robot_shape = ColliderBuilder::convex_polyline(footprint)
            .ok_or_else(|| SimError::BadFootprint("the footprint hull is degenerate".to_owned()))?
            .density(0.0)
            .friction(config.body_friction as f32)
            .restitution(0.0);
        let mass_properties = MassProperties::new(
            to_glam(&model.com_base_m),
            model.mass_kg as f32,
            model.yaw_inertia_about_com_kg_m2 as f32,
        );
        let robot = physics.bodies.insert(
            RigidBodyBuilder::dynamic()
                .pose(Pose::new(
                    Vector::new(start.x as f32, start.y as f32),
                    yaw as f32,
                ))
                .additional_mass_properties(mass_properties)
                .ccd_enabled(true)
                .can_sleep(false),
        );
        let robot_collider =
            physics
                .colliders
                .insert_with_parent(robot_shape, robot, &mut physics.bodies);
        check_start_clear(&physics, robot_collider)?;
        let boxes = physics
            .colliders
            .iter()
            .filter(|(h, _)| *h != robot_collider)
            .map(|(_, c)| {
                let aabb = c.compute_aabb();
                (from_glam(aabb.mins), from_glam(aabb.maxs))
            })
            .collect();
        let clearance = Clearance {
            boxes,
            robot_radius_m: model.footprint.circumscribed_radius_m,
            measured_at_m: start,
            gap_m: f64::NEG_INFINITY,
        };
        let body = BodyState {
            com_m: start + world_from_robot.rotation * model.com_base_m.coords,
            yaw_rad: yaw,
            com_velocity_m_s: Vector2::zeros(),
            yaw_rate_rad_s: 0.0,
        };

        // Ground contacts and the traction solver.
        let motor = model.dc_motor();
        let wheel_inertia_kg_m2 = model
            .left_wheel
            .spin_inertia_kg_m2
            .max(model.right_wheel.spin_inertia_kg_m2)
            + model.motor.reflected_rotor_inertia_kg_m2();
        let mut contacts_base_m = vec![
            model.left_wheel.contact_base_m,
            model.right_wheel.contact_base_m,
        ];
        contacts_base_m.extend(model.casters_base_m.iter().copied());
        let normal_load_n = model.mass_kg * config.gravity_m_s2 / contacts_base_m.len() as f64;
        let r = model.wheel_radius_m;
        let wheel_compliance = r * r / (wheel_inertia_kg_m2 + dt_s * motor.damping_n_m_s_per_rad());
        let ground_contacts = contacts_base_m
            .iter()
            .enumerate()
            .map(|(k, p)| {
                let is_wheel = k < 2;
                GroundContact {
                    from_com_m: p - model.com_base_m,
                    bound_n: normal_load_n
                        * if is_wheel {
                            config.tyre_friction_mu
                        } else {
                            config.caster_resistance_coeff
                        },
                    longitudinal_compliance_per_kg: if is_wheel { wheel_compliance } else { 0.0 },
                }
            })
            .collect();
        let traction = TractionSolver::new(
            ground_contacts,
            1.0 / model.mass_kg,
            1.0 / model.yaw_inertia_about_com_kg_m2,
            dt_s,
            config.traction_iterations,
        );
        let n = contacts_base_m.len();
        Ok(Self {
            gains: VelocityLoop {
                kp_v_per_rad_s: model.motor.velocity_kp_v_per_rad_s,
                ki_v_per_rad: model.motor.velocity_ki_v_per_rad,
                limit_v: motor.supply_voltage_v,
                profile_acceleration_rad_s2: model.motor.profile_acceleration_rad_s2,
            },
            config,
            model: model.clone(),
            motor,
            dt_s,
            wheel_inertia_kg_m2,
            physics,
            robot,
            robot_collider,
            servos: [Servo::default(); 2],
            traction,
            contacts_base_m,
            forces_n: vec![Vector2::zeros(); n],
            free_slip_m_s: vec![Vector2::zeros(); n],
            body,
            rapier_current: true,
            clearance,
            step_index: 0,
            wheel_normal_load_n: normal_load_n,
            energy_j: 0.0,
            power_standby_w: 2.0 * motor.supply_voltage_v * motor.standby_current_a,
            power_baseline_w: model.electronics.total_power_w(),
            energy_motion_j: 0.0,
            energy_standby_j: 0.0,
            energy_baseline_j: 0.0,
        })
    }

    /// The settings.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// The robot model.
    pub fn model(&self) -> &DiffDriveModel {
        &self.model
    }

    /// The fixed step, s.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// The wheel's spin inertia used (wheel link + rotor reflected through the gear), kg·m².
    pub fn wheel_inertia_kg_m2(&self) -> f64 {
        self.wheel_inertia_kg_m2
    }

    /// Simulated time, s (steps × dt, so it does not drift).
    pub fn time_s(&self) -> f64 {
        self.step_index as f64 * self.dt_s
    }

    /// Energy drawn by the servos so far (motion + standby), J.
    pub fn energy_j(&self) -> f64 {
        self.energy_j
    }

    /// The servos' energy above standby so far, J.
    pub fn energy_motion_j(&self) -> f64 {
        self.energy_motion_j
    }

    /// Both servos' standby power, W (`2 · U · I_standby`).
    pub fn power_standby_w(&self) -> f64 {
        self.power_standby_w
    }

    /// The other electronics' baseline power, W (the model's [`antnav_robot::Electronics`]).
    pub fn power_baseline_w(&self) -> f64 {
        self.power_baseline_w
    }

    /// The robot's current pose.
    pub fn world_from_robot(&self) -> Isometry2<f64> {
        let rotation = nalgebra::UnitComplex::new(self.body.yaw_rad);
        Isometry2::from_parts(
            (self.body.com_m - rotation * self.model.com_base_m.coords).into(),
            rotation,
        )
    }

    /// Wheel-speed set points for a command, within the model's speed limit.
    pub fn wheel_set_points(&self, command: DriveCommand) -> WheelSpeeds {
        match command {
            DriveCommand::Unicycle { v_m_s, omega_rad_s } => {
                self.model.wheel_speeds_from_unicycle(v_m_s, omega_rad_s)
            }
            DriveCommand::Wheels(w) => {
                if !(w.left_rad_s.is_finite() && w.right_rad_s.is_finite()) {
                    return WheelSpeeds {
                        left_rad_s: 0.0,
                        right_rad_s: 0.0,
                    };
                }
                let peak = w.left_rad_s.abs().max(w.right_rad_s.abs());
                let limit = self.model.wheel_limits.max_speed_rad_s;
                let scale = if peak > limit { limit / peak } else { 1.0 };
                WheelSpeeds {
                    left_rad_s: w.left_rad_s * scale,
                    right_rad_s: w.right_rad_s * scale,
                }
            }
        }
    }

    /// Advances one fixed step under `command` and reports it.
    pub fn step(&mut self, command: DriveCommand) -> SimStep {
        let dt = self.dt_s;
        let set_points = self.wheel_set_points(command);
        let commanded = [set_points.left_rad_s, set_points.right_rad_s];

        // Profiles, servo loops and the wheels' free spin (gear Coulomb friction and the tyre's
        // rolling resistance act on the wheel's spin).
        let rolling_n_m = self.config.tyre_rolling_resistance_coeff
            * self.wheel_normal_load_n
            * self.model.wheel_radius_m;
        let coulomb_n_m = self.motor.coulomb_friction_n_m + rolling_n_m;
        let gear_share = if coulomb_n_m > 0.0 {
            self.motor.coulomb_friction_n_m / coulomb_n_m
        } else {
            0.0
        };
        // The ground's reaction on each wheel is taken from the previous step over the servo's
        // control periods; the traction solve then corrects the end speed by the change of force
        // (`ω' = ω_servo − c·r·(F − F_prev)`, c the wheel's compliance over the step).
        let r_w = self.model.wheel_radius_m;
        let compliance = dt / (self.wheel_inertia_kg_m2 + dt * self.motor.damping_n_m_s_per_rad());
        let substeps = (dt / self.config.servo_period_s - 1e-9).ceil().max(1.0) as usize;
        let previous_force_n = [self.forces_n[0].x, self.forces_n[1].x];
        let mut servo_steps = [ServoStep::default(); 2];
        let mut free_speed = [0.0; 2];
        for k in 0..2 {
            servo_steps[k] = self.servos[k].advance(
                &self.gains,
                &self.motor,
                self.wheel_inertia_kg_m2,
                commanded[k],
                -r_w * previous_force_n[k],
                coulomb_n_m,
                dt,
                substeps,
            );
            free_speed[k] = self.servos[k].speed_rad_s + compliance * r_w * previous_force_n[k];
        }

        // Body state in the robot frame.
        let (world_from_robot, com_velocity, yaw_rate) = self.body_state();
        let robot_from_world = world_from_robot.rotation.inverse();
        let v_com = robot_from_world * com_velocity;
        for (k, p) in self.contacts_base_m.iter().enumerate() {
            let from_com = p - self.model.com_base_m;
            let ground = v_com + Vector2::new(-from_com.y, from_com.x) * yaw_rate;
            self.free_slip_m_s[k] = if k < 2 {
                Vector2::new(ground.x - r_w * free_speed[k], ground.y)
            } else {
                ground
            };
        }
        self.traction.solve(&self.free_slip_m_s, &mut self.forces_n);

        // Wheels after the step.
        let mut wheels = [WheelTelemetry::default(); 2];
        let mut motion_power_w = [0.0; 2];
        for k in 0..2 {
            let speed = free_speed[k] - compliance * r_w * self.forces_n[k].x;
            let correction_rad_s = speed - self.servos[k].speed_rad_s;
            self.servos[k].speed_rad_s = speed;
            let st = &servo_steps[k];
            // The correction grows linearly over the step: it shifts the mean speed by half of
            // it and the drawn energy by −(k_e/R)·Δω·Σ V·h·(t/dt).
            let emf_per_ohm = self.motor.back_emf_v_s_per_rad / self.motor.resistance_ohm;
            let motion_energy_j = (st.motion_energy_j
                - emf_per_ohm * correction_rad_s * st.ramp_voltage_time_v_s)
                .max(0.0);
            motion_power_w[k] = motion_energy_j / dt;
            let mean_speed = st.speed_time_rad / dt + 0.5 * correction_rad_s;
            let current_a = st.current_time_a_s / dt - emf_per_ohm * 0.5 * correction_rad_s;
            wheels[k] = WheelTelemetry {
                commanded_rad_s: commanded[k],
                set_point_rad_s: st.set_point_rad_s,
                speed_rad_s: speed,
                voltage_v: st.voltage_time_v_s / dt,
                current_a,
                peak_current_a: st.peak_current_a.max(current_a.abs()),
                torque_n_m: self.motor.torque_constant_n_m_per_a * current_a
                    - self.motor.viscous_friction_n_m_s_per_rad * mean_speed
                    - gear_share * st.coulomb_time_n_m_s / dt,
                power_w: self.motor.supply_voltage_v * self.motor.standby_current_a
                    + motion_power_w[k],
                traction_force_n: self.forces_n[k].x,
                lateral_force_n: self.forces_n[k].y,
                slip_m_s: 0.0,
            };
        }

        // The rigid-body step: through rapier near obstacles, directly in open space.
        let margin_m = NEAR_MARGIN_M + 3.0 * dt * (self.body.com_velocity_m_s.norm() + 1.0);
        let near = self
            .clearance
            .near(world_from_robot.translation.vector, margin_m);
        let through_rapier = self.config.always_step_rapier || near;
        if through_rapier {
            self.step_rapier(&world_from_robot);
        } else {
            self.step_free(&world_from_robot);
        }
        self.step_index += 1;

        // Report.
        let (world_from_robot, com_velocity, yaw_rate) = self.body_state();
        let robot_from_world = world_from_robot.rotation.inverse();
        let v_com = robot_from_world * com_velocity;
        let com_to_base = -self.model.com_base_m.coords;
        let v_base = v_com + Vector2::new(-com_to_base.y, com_to_base.x) * yaw_rate;
        for (k, wheel) in wheels.iter_mut().enumerate() {
            let from_com = self.contacts_base_m[k] - self.model.com_base_m;
            let ground = v_com + Vector2::new(-from_com.y, from_com.x) * yaw_rate;
            wheel.slip_m_s = ground.x - r_w * wheel.speed_rad_s;
        }
        let power_w = wheels[0].power_w + wheels[1].power_w;
        let power_motion_w = power_w - self.power_standby_w;
        self.energy_j += power_w * dt;
        self.energy_motion_j += power_motion_w * dt;
        self.energy_standby_j += self.power_standby_w * dt;
        self.energy_baseline_j += self.power_baseline_w * dt;
        SimStep {
            index: self.step_index,
            time_s: self.time_s(),
            dt_s: dt,
            world_from_robot,
            twist: Twist {
                forward_m_s: v_base.x,
                lateral_m_s: v_base.y,
                yaw_rate_rad_s: yaw_rate,
            },
            wheels,
            power_w,
            energy_j: self.energy_j,
            power_motion_w,
            power_standby_w: self.power_standby_w,
            power_baseline_w: self.power_baseline_w,
            energy_motion_j: self.energy_motion_j,
            energy_standby_j: self.energy_standby_j,
            energy_baseline_j: self.energy_baseline_j,
            contacts: if through_rapier {
                self.contacts()
            } else {
                Vec::new()
            },
        }
    }

    /// Steps until `duration_s` more simulated seconds have passed (rounded to whole steps),
    /// asking `command` for each step's command (given the time at the step's start) and handing
    /// every step to `observer`. Returns the last step, or `None` for a duration under one step.
    pub fn run(
        &mut self,
        duration_s: f64,
        mut command: impl FnMut(f64) -> DriveCommand,
        observer: &mut dyn SimObserver,
    ) -> Option<SimStep> {
        let steps = if duration_s.is_finite() && duration_s > 0.0 {
            (duration_s / self.dt_s).round() as u64
        } else {
            0
        };
        let mut last = None;
        for _ in 0..steps {
            let step = self.step(command(self.time_s()));
            observer.on_step(&step);
            last = Some(step);
        }
        last
    }

    /// Pose, COM velocity (world) and yaw rate of the body.
    fn body_state(&self) -> (Isometry2<f64>, Vector2<f64>, f64) {
        (
            self.world_from_robot(),
            self.body.com_velocity_m_s,
            self.body.yaw_rate_rad_s,
        )
    }

    /// Steps the body through rapier under the ground forces (robot frame) at their points.
    fn step_rapier(&mut self, world_from_robot: &Isometry2<f64>) {
        let body = &mut self.physics.bodies[self.robot];
        if !self.rapier_current {
            let t = world_from_robot.translation.vector;
            body.set_position(
                Pose::new(
                    Vector::new(t.x as f32, t.y as f32),
                    self.body.yaw_rad as f32,
                ),
                true,
            );
            let v = self.body.com_velocity_m_s;
            body.set_linvel(Vector::new(v.x as f32, v.y as f32), true);
            body.set_angvel(self.body.yaw_rate_rad_s as f32, true);
            self.rapier_current = true;
        }
        body.reset_forces(true);
        body.reset_torques(true);
        for (p, f) in self.contacts_base_m.iter().zip(&self.forces_n) {
            let point = world_from_robot * p;
            let force = world_from_robot.rotation * f;
            body.add_force_at_point(
                Vector::new(force.x as f32, force.y as f32),
                Vector::new(point.x as f32, point.y as f32),
                true,
            );
        }
        self.physics.step();
        let body = &self.physics.bodies[self.robot];
        self.body = BodyState {
            com_m: from_glam(body.center_of_mass()),
            yaw_rad: f64::from(body.rotation().angle()),
            com_velocity_m_s: from_glam(body.linvel()),
            yaw_rate_rad_s: f64::from(body.angvel()),
        };
    }

    /// Integrates the free body under the ground forces the way rapier does: `n` substeps of
    /// symplectic Euler with the force held constant, i.e. `v' = v + a·dt` and
    /// `x' = x + v·dt + a·dt²·(n + 1)/(2n)`.
    fn step_free(&mut self, world_from_robot: &Isometry2<f64>) {
        let mut force = Vector2::zeros();
        let mut torque = 0.0;
        for (p, f) in self.contacts_base_m.iter().zip(&self.forces_n) {
            let f_world = world_from_robot.rotation * f;
            let arm = world_from_robot.rotation * (p - self.model.com_base_m);
            force += f_world;
            torque += arm.perp(&f_world);
        }
        let dt = self.dt_s;
        let n = self.physics.params.num_solver_iterations.max(1) as f64;
        let position_weight = dt * dt * (n + 1.0) / (2.0 * n);
        let acceleration = force / self.model.mass_kg;
        let angular_acceleration = torque / self.model.yaw_inertia_about_com_kg_m2;
        let b = &mut self.body;
        b.com_m += b.com_velocity_m_s * dt + acceleration * position_weight;
        b.yaw_rad = antnav_math::wrap_angle_rad(
            b.yaw_rad + b.yaw_rate_rad_s * dt + angular_acceleration * position_weight,
        );
        b.com_velocity_m_s += acceleration * dt;
        b.yaw_rate_rad_s += angular_acceleration * dt;
        self.rapier_current = false;
    }

    /// The robot's current contacts with obstacles.
    fn contacts(&self) -> Vec<Contact> {
        let mut contacts = Vec::new();
        for pair in self
            .physics
            .narrow_phase
            .contact_pairs_with(self.robot_collider)
        {
            if !pair.has_any_active_contact() {
                continue;
            }
            let robot_is_first = pair.collider1 == self.robot_collider;
            let other = if robot_is_first {
                pair.collider2
            } else {
                pair.collider1
            };
            let Some(obstacle) = self.physics.colliders.get(other) else {
                continue;
            };
            let Some((manifold, deepest)) = pair.find_deepest_contact() else {
                continue;
            };
            // The manifold normal points from collider 1 to collider 2.
            let normal = from_glam(manifold.data.normal);
            let normal_world = if robot_is_first { -normal } else { normal };
            let robot = &self.physics.colliders[self.robot_collider];
            let (robot_pose, local) = if robot_is_first {
                (robot.position(), deepest.local_p1)
            } else {
                (robot.position(), deepest.local_p2)
            };
            let point = from_glam(robot_pose.transform_point(local));
            contacts.push(Contact {
                obstacle_index: obstacle.user_data as usize,
                point_world_m: Point2::from(point),
                normal_world,
                impulse_n_s: f64::from(pair.total_impulse_magnitude()),
                depth_m: f64::from((-deepest.dist).max(0.0)),
            });
        }
        contacts.sort_by_key(|c| c.obstacle_index);
        contacts
    }
}

/// Fails when the robot's collider overlaps an obstacle where it starts.
fn check_start_clear(physics: &Physics, robot_collider: ColliderHandle) -> Result<(), SimError> {
    let robot = &physics.colliders[robot_collider];
    for (handle, collider) in physics.colliders.iter() {
        if handle == robot_collider {
            continue;
        }
        let overlap = rapier2d::parry::query::intersection_test(
            robot.position(),
            robot.shape(),
            collider.position(),
            collider.shape(),
        );
        if overlap.is_ok_and(|o| o.intersecting) {
            return Err(SimError::StartInCollision {
                index: collider.user_data as usize,
            });
        }
    }
    Ok(())
}
