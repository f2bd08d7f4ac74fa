//! The first stage of a run: the [`RunSpec`] with every setting and its default, and the check
//! of the settings no later stage checks itself.

use antnav_grid::DiagonalRule;
use antnav_metrics::{ObjectiveWeights, SafetyParams};
use antnav_postprocess::{PostProcess, SmoothParams};
use antnav_robot::DiffDriveModel;
use antnav_sim::{EnergyScope, SimConfig};
use antnav_track::TrackerParams;
use antnav_world::World;
use serde::Serialize;

use crate::ScenarioError;
use crate::calibrate::Calibrations;
use crate::energy::RotationThresholds;

/// Acceleration limits of the drive the tracker respects.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AccelLimits {
    /// Linear acceleration, m/s². Default 2.5 (Nav2's TurtleBot3 profile).
    pub linear_mps2: f64,
    /// Linear deceleration, m/s². Default 2.5 (the same profile).
    pub linear_decel_mps2: f64,
    /// Angular acceleration, rad/s². Default 3.2 (Nav2 RPP's `max_angular_accel`).
    pub angular_radps2: f64,
}

impl Default for AccelLimits {
    fn default() -> Self {
        Self {
            linear_mps2: 2.5,
            linear_decel_mps2: 2.5,
            angular_radps2: 3.2,
        }
    }
}

/// Everything a run needs.
#[derive(Debug, Clone)]
pub struct RunSpec {
    /// The world (true shapes; rasterised at its own resolution).
    pub world: World,
    /// The robot.
    pub robot: DiffDriveModel,
    /// Start position, world frame, m.
    pub start_m: [f64; 2],
    /// Start heading, rad; `None`: facing the first segment of the path.
    pub start_yaw_rad: Option<f64>,
    /// Goal position, world frame, m.
    pub goal_m: [f64; 2],
    /// Goal heading, rad; `None`: no final heading is required.
    pub goal_yaw_rad: Option<f64>,
    /// Planner name (see `antnav_planners::registry`).
    pub planner: String,
    /// Planner parameter overrides, `(key, value)`.
    pub overrides: Vec<(String, String)>,
    /// Seed of the planner.
    pub seed: u64,
    /// Diagonal rule of the grid search.
    pub diagonal: DiagonalRule,
    /// Post-processing of the planned path.
    pub post: PostProcess,
    /// Smoother parameters.
    pub smooth: SmoothParams,
    /// Tracker parameters (Nav2's names); `None`: Nav2's defaults fitted to the robot
    /// ([`TrackerParams::for_robot`] with the limits the motors reach), with
    /// `circumscribed_radius` the footprint's, `collision_check_resolution` the grid's and
    /// `use_velocity_scaled_lookahead_dist` on and goal tolerances 0.05 m and 0.1 rad (see
    /// [`tracker_params`](super::tracker_params)).
    pub tracker: Option<TrackerParams>,
    /// Tracker parameter overrides by Nav2 name, applied after the above.
    pub tracker_overrides: Vec<(String, String)>,
    /// Simulation settings.
    pub sim: SimConfig,
    /// Inflation radius, m; `None`: [`default_inflation_m`], the footprint's circumscribed
    /// radius plus half a cell diagonal.
    pub inflation_radius_m: Option<f64>,
    /// Acceleration limits the tracker respects.
    pub accel: AccelLimits,
    /// The run stalls when the robot moves less than 0.02 m and turns less than 0.05 rad in
    /// this long, s. Default 10.
    pub stall_time_s: f64,
    /// Time limit, simulated s; `None`: 60 s plus three times the calibrated time of the
    /// planned path (`t_L + t_θ`).
    pub timeout_s: Option<f64>,
    /// Which power E counts.
    pub energy_basis: EnergyScope,
    /// Weights of R (Eq. 31).
    pub weights: ObjectiveWeights,
    /// Safety index parameters; `None`: `R_s` = inflation radius + one cell.
    pub safety: Option<SafetyParams>,
    /// What counts as turning in place.
    pub rotation: RotationThresholds,
    /// Set by the caller to stop the run (planning stops between iterations, driving at the
    /// next control tick); the result's outcome is then `cancelled`. `None`: never stopped.
    pub cancel: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
    /// The calibrations measured so far, shared with the caller's other runs (a suite hands
    /// every run the same cache, so each robot is calibrated once). Default: a new cache.
    pub calibrations: Calibrations,
}

impl RunSpec {
    /// A run of `planner` from `start_m` to `goal_m` with every other setting at its default.
    pub fn new(
        world: World,
        robot: DiffDriveModel,
        start_m: [f64; 2],
        goal_m: [f64; 2],
        planner: &str,
    ) -> Self {
        Self {
            world,
            robot,
            start_m,
            start_yaw_rad: None,
            goal_m,
            goal_yaw_rad: None,
            planner: planner.to_string(),
            overrides: Vec::new(),
            seed: 1,
            diagonal: DiagonalRule::NoCornerCutting,
            post: PostProcess::Smooth,
            smooth: SmoothParams::default(),
            tracker: None,
            tracker_overrides: Vec::new(),
            sim: SimConfig::default(),
            inflation_radius_m: None,
            accel: AccelLimits::default(),
            stall_time_s: 10.0,
            timeout_s: None,
            energy_basis: EnergyScope::default(),
            weights: ObjectiveWeights::default(),
            safety: None,
            rotation: RotationThresholds::default(),
            cancel: None,
            calibrations: Calibrations::default(),
        }
    }

    /// The inflation radius in use, m.
    pub fn inflation_m(&self) -> f64 {
        self.inflation_radius_m
            .unwrap_or_else(|| default_inflation_m(&self.robot, self.world.resolution_m))
    }
}

/// The default inflation radius for `robot` on a grid of `resolution_m`: the footprint's
/// circumscribed radius `R_c` plus half a cell diagonal `h/√2`.
///
/// Why: the raw raster marks every cell an obstacle touches, and the tracker's collision check
/// ([`FootprintChecker`](super::FootprintChecker)) asks whether any footprint point lies in such a cell. Any point of an
/// occupied cell is within `h/√2` of its centre, and every footprint point is within `R_c` of
/// the robot's origin; so a robot centred on a free cell of a grid inflated by `R_c + h/√2`
/// (distances measured between cell centres) has its whole footprint over free cells, at every
/// heading. With `R_c` alone the check can fire on the planned path itself (measured: 15 of 20
/// office and warehouse runs stopped with "collision ahead" while 5-9 cm from every obstacle).
pub fn default_inflation_m(robot: &DiffDriveModel, resolution_m: f64) -> f64 {
    robot.footprint.circumscribed_radius_m + resolution_m * std::f64::consts::FRAC_1_SQRT_2
}

impl RunSpec {
    /// Checks the settings of the run itself (times, inflation, accelerations, yaws) and those
    /// of the simulator, the smoother and the weights of R, naming the first one at fault.
    pub fn check(&self) -> Result<(), ScenarioError> {
        let spec = self;
        for (name, v) in [("stall_time_s", spec.stall_time_s)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(ScenarioError::bad_input(
                    name,
                    format!("{v} must be a finite positive time"),
                ));
            }
        }
        if let Some(t) = spec.timeout_s
            && !(t.is_finite() && t > 0.0)
        {
            return Err(ScenarioError::bad_input(
                "timeout_s",
                format!("{t} must be a finite positive time"),
            ));
        }
        let inflation_m = spec.inflation_m();
        if !(inflation_m.is_finite() && inflation_m >= 0.0) {
            return Err(ScenarioError::bad_input(
                "inflation_radius_m",
                format!("{inflation_m} must be a finite non-negative radius"),
            ));
        }
        for (name, v) in [
            ("accel.linear_mps2", spec.accel.linear_mps2),
            ("accel.linear_decel_mps2", spec.accel.linear_decel_mps2),
            ("accel.angular_radps2", spec.accel.angular_radps2),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(ScenarioError::bad_input(
                    name,
                    format!("{v} must be a finite positive acceleration"),
                ));
            }
        }
        spec.sim.validate()?;
        spec.smooth.validate()?;
        spec.weights.validate()?;
        if let Some(yaw) = spec
            .start_yaw_rad
            .into_iter()
            .chain(spec.goal_yaw_rad)
            .find(|y| !y.is_finite())
        {
            return Err(ScenarioError::bad_input(
                "yaw",
                format!("{yaw} is not finite"),
            ));
        }
        Ok(())
    }
}
