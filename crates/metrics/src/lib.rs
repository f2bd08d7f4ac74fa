//! The paper's path metrics: length (Eq. 18–19), turns, heading change, safety S (Eq. 20–23),
//! analytic energy E (Eq. 24–28) and the weighted objective R (Eq. 31).
//!
//! Paths are cells from start to goal: every cell of a grid path (consecutive cells
//! 8-adjacent), or the vertices of an any-angle path joined by straight segments between cell
//! centres ([`antnav_plan::anyangle`]). Lengths are in m (Euclidean segment lengths times the grid
//! resolution), so on the paper's unit grids (resolution 1) they are the paper's numbers; turns
//! are counted at the vertices; the points `p_i` of the safety index (Eq. 20–23) are the cells
//! the path passes through ([`antnav_grid::path::traced_cells`]: a grid path's own cells), so an
//! any-angle path and a grid path are scored on the same footing.
//! How each garbled equation is read is in `docs/paper-notes.md`; the choices made here
//! are stated on each item.

pub mod summary;

use antnav_grid::path::{count_turns, path_length_m, total_heading_change_rad};
use antnav_grid::{DistanceField, GridCoord, OccupancyGrid};
use serde::Serialize;

use antnav_params::ParamError;

/// Parameters of the safety index (Eq. 20–23).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SafetyParams {
    /// `R_s`, m: a path point is dangerous (Eq. 20) when its clearance `D_min` is below this.
    /// Default 0.5, Table 5's `R_s` (for unit grids); for metric maps use
    /// [`SafetyParams::for_robot`].
    pub safety_radius_m: f64,
    /// `ϖ` of Eq. 22: a small constant so that a path with no dangerous point does not divide
    /// by zero. Default 1e-6.
    pub varpi: f64,
}

impl Default for SafetyParams {
    fn default() -> Self {
        Self {
            safety_radius_m: 0.5,
            varpi: 1e-6,
        }
    }
}

impl SafetyParams {
    /// The metric-world default of `docs/paper-notes.md`: `R_s` = robot radius + one cell.
    pub fn for_robot(robot_radius_m: f64, resolution_m: f64) -> Self {
        Self {
            safety_radius_m: robot_radius_m + resolution_m,
            ..Self::default()
        }
    }

    /// Checks that `R_s` is finite and non-negative and `ϖ` finite and positive.
    pub fn validate(&self) -> Result<(), ParamError> {
        if !(self.safety_radius_m.is_finite() && self.safety_radius_m >= 0.0) {
            return Err(ParamError {
                name: "safety_radius_m",
                reason: format!(
                    "{} is not a finite non-negative length",
                    self.safety_radius_m
                ),
            });
        }
        if !(self.varpi.is_finite() && self.varpi > 0.0) {
            return Err(ParamError {
                name: "varpi",
                reason: format!("{} is not a finite positive number", self.varpi),
            });
        }
        Ok(())
    }
}

/// The safety index of a path and its parts (Eq. 20–23).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Safety {
    /// `S = Σ D_min(p_i) / (D_path + ϖ)` (Eq. 22); higher is safer.
    pub safety: f64,
    /// `D_path` (Eq. 21): the number of dangerous points (Eq. 20).
    pub dangerous_points: usize,
    /// `Σ D_min(p_i)` over all points, m, after clamping.
    pub clearance_sum_m: f64,
}

/// The safety index (Eq. 20–23) from the clearance `D_min(p_i)` (Eq. 23, m) of every path
/// point, start and goal included.
///
/// An infinite clearance (a map with no obstacle at all) is clamped to `clamp_m`
/// ([`PathMetrics::evaluate`] passes the map's diagonal, which no clearance on a map with an
/// obstacle can exceed), so S stays finite and still grows with clearance. A path with no
/// dangerous point has `D_path = 0` and `S = Σ D_min / ϖ`: very large, as the paper intends.
pub fn safety_index(
    clearances_m: impl IntoIterator<Item = f64>,
    params: &SafetyParams,
    clamp_m: f64,
) -> Result<Safety, ParamError> {
    params.validate()?;
    let (mut sum_m, mut dangerous) = (0.0, 0usize);
    for d in clearances_m {
        let d = if d.is_nan() { 0.0 } else { d.min(clamp_m) };
        if d < params.safety_radius_m {
            dangerous += 1;
        }
        sum_m += d;
    }
    Ok(Safety {
        safety: sum_m / (dangerous as f64 + params.varpi),
        dangerous_points: dangerous,
        clearance_sum_m: sum_m,
    })
}

/// Robot constants of the analytic energy model (Eq. 24–28).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RobotEnergyConstants {
    /// `U` of Eq. 25, V.
    pub voltage_v: f64,
    /// `I` of Eq. 25: supply current while translating, A.
    pub translate_current_a: f64,
    /// `v` of `t_L = L / v`, m/s.
    pub speed_m_per_s: f64,
    /// `P` of Eq. 28: electrical power while rotating in place, W.
    pub rotate_power_w: f64,
    /// `ω` of `t_θ = θ / ω`, rad/s.
    pub rotate_speed_rad_per_s: f64,
    /// `μ1` of Eq. 24, J per rad of heading change.
    pub mu1_j_per_rad: f64,
    /// `μ2` of Eq. 24, J per turn.
    pub mu2_j_per_turn: f64,
}

impl RobotEnergyConstants {
    /// Checks that every constant is finite and non-negative and both speeds positive.
    pub fn validate(&self) -> Result<(), ParamError> {
        let non_negative = [
            ("voltage_v", self.voltage_v),
            ("translate_current_a", self.translate_current_a),
            ("rotate_power_w", self.rotate_power_w),
            ("mu1_j_per_rad", self.mu1_j_per_rad),
            ("mu2_j_per_turn", self.mu2_j_per_turn),
        ];
        for (name, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ParamError {
                    name,
                    reason: format!("{value} is not a finite non-negative number"),
                });
            }
        }
        for (name, value) in [
            ("speed_m_per_s", self.speed_m_per_s),
            ("rotate_speed_rad_per_s", self.rotate_speed_rad_per_s),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(ParamError {
                    name,
                    reason: format!("{value} is not a finite positive speed"),
                });
            }
        }
        Ok(())
    }
}

/// The analytic energy of a path (Eq. 24–28) and its parts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EnergyBreakdown {
    /// `E_L = U I t_L` (Eq. 25), J.
    pub e_translate_j: f64,
    /// `μ1 Σ |φ_{i+1} − φ_i|` (Eq. 24), J.
    pub e_heading_term: f64,
    /// `μ2 N_turn` (Eq. 24), J.
    pub e_turn_count_term: f64,
    /// `E_θ = P t_θ` (Eq. 28), J.
    pub e_rotate_j: f64,
    /// `E` (Eq. 24), J: the sum of the four terms.
    pub total: f64,
    /// `t_L = L / v`, s.
    pub t_translate_s: f64,
    /// `t_θ = θ / ω`, s, with θ the total absolute heading change.
    pub t_rotate_s: f64,
}

/// The analytic energy (Eq. 24–28) of a path of length `length_m` whose headings change by
/// `heading_change_rad` in total (absolute) over `turns` turns.
pub fn energy(
    length_m: f64,
    heading_change_rad: f64,
    turns: usize,
    constants: &RobotEnergyConstants,
) -> Result<EnergyBreakdown, ParamError> {
    constants.validate()?;
    let t_translate_s = length_m / constants.speed_m_per_s;
    let t_rotate_s = heading_change_rad / constants.rotate_speed_rad_per_s;
    let e_translate_j = constants.voltage_v * constants.translate_current_a * t_translate_s;
    let e_heading_term = constants.mu1_j_per_rad * heading_change_rad;
    let e_turn_count_term = constants.mu2_j_per_turn * turns as f64;
    let e_rotate_j = constants.rotate_power_w * t_rotate_s;
    Ok(EnergyBreakdown {
        e_translate_j,
        e_heading_term,
        e_turn_count_term,
        e_rotate_j,
        total: e_translate_j + e_heading_term + e_turn_count_term + e_rotate_j,
        t_translate_s,
        t_rotate_s,
    })
}

/// Weights of the objective R (Eq. 31). All must be finite and non-negative.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ObjectiveWeights {
    /// `h_L`, per m of path length.
    pub h_length: f64,
    /// `h_S`, on `1/S`.
    pub h_safety: f64,
    /// `h_E`, per J.
    pub h_energy: f64,
    /// `h_T`, per s of the time term.
    pub h_time: f64,
}

impl Default for ObjectiveWeights {
    /// Table 5's `K_L = 0.7`, `K_S = 0.1`, `K_E = 0.2` read as `h_L`, `h_S`, `h_E`; the paper
    /// prints no time weight, so `h_T = 0`.
    fn default() -> Self {
        Self {
            h_length: 0.7,
            h_safety: 0.1,
            h_energy: 0.2,
            h_time: 0.0,
        }
    }
}

impl ObjectiveWeights {
    /// Weights that make R the path length (`h_L = 1`, the others 0).
    pub fn length_only() -> Self {
        Self {
            h_length: 1.0,
            h_safety: 0.0,
            h_energy: 0.0,
            h_time: 0.0,
        }
    }

    /// Checks that every weight is finite and non-negative; the error names the weight.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (name, value) in [
            ("h_length", self.h_length),
            ("h_safety", self.h_safety),
            ("h_energy", self.h_energy),
            ("h_time", self.h_time),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ParamError {
                    name,
                    reason: format!("weight {value} is not a finite non-negative number"),
                });
            }
        }
        Ok(())
    }
}

/// The objective `R = h_L L + h_S (1/S) + h_E E + h_T T` (Eq. 31), to be minimised (Eq. 32).
/// A zero weight drops its term entirely (so `h_S = 0` with `S = 0` gives no NaN).
pub fn objective(
    weights: &ObjectiveWeights,
    length_m: f64,
    safety: f64,
    energy_j: f64,
    time_s: f64,
) -> Result<f64, ParamError> {
    weights.validate()?;
    if !(time_s.is_finite() && time_s >= 0.0) {
        return Err(ParamError {
            name: "time_term_s",
            reason: format!("{time_s} is not a finite non-negative time"),
        });
    }
    let term = |h: f64, x: f64| if h == 0.0 { 0.0 } else { h * x };
    Ok(term(weights.h_length, length_m)
        + term(weights.h_safety, 1.0 / safety)
        + term(weights.h_energy, energy_j)
        + term(weights.h_time, time_s))
}

/// Everything [`PathMetrics::evaluate`] needs besides the path, grid and distance field.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MetricsConfig {
    /// Safety index parameters (Eq. 20–23).
    pub safety: SafetyParams,
    /// Robot constants of the energy model (Eq. 24–28): the robot's, from the caller. The
    /// planner crate knows no robot; `antnav_scenario::calibrate` measures them on the
    /// simulated robot. Default `None`, which [`MetricsConfig::energy_constants`] (and so E and
    /// R) refuses.
    pub energy: Option<RobotEnergyConstants>,
    /// Weights of R (Eq. 31).
    pub weights: ObjectiveWeights,
    /// `T` of Eq. 29–31, s: the caller's measured planning time (plus travel time when the
    /// path was driven). Algorithm crates read no clock, so the caller passes it; default 0.
    pub time_term_s: f64,
}

impl Default for MetricsConfig {
    /// Default safety parameters and weights, no energy constants, no time term.
    fn default() -> Self {
        Self {
            safety: SafetyParams::default(),
            energy: None,
            weights: ObjectiveWeights::default(),
            time_term_s: 0.0,
        }
    }
}

impl MetricsConfig {
    /// Default safety parameters and weights with the robot's energy constants `energy`.
    pub fn with_energy(energy: RobotEnergyConstants) -> Self {
        Self {
            energy: Some(energy),
            ..Self::default()
        }
    }

    /// The energy constants, validated; an error saying they were not given when absent.
    pub fn energy_constants(&self) -> Result<&RobotEnergyConstants, ParamError> {
        let k = self.energy.as_ref().ok_or_else(|| ParamError {
            name: "energy",
            reason: "no robot energy constants were given (Eq. 24-28 need the robot's; \
                     antnav_scenario::calibrate measures them on the simulated robot)"
                .into(),
        })?;
        k.validate()?;
        Ok(k)
    }
}

/// The metrics of one path (Eq. 18–31).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PathMetrics {
    /// Path length L (Eq. 18–19), m.
    pub length_m: f64,
    /// Number of turns `N_turn`.
    pub turns: usize,
    /// Total absolute heading change `Σ |Δφ|`, rad.
    pub heading_change_rad: f64,
    /// Safety index S (Eq. 22).
    pub safety: f64,
    /// `D_path` (Eq. 21): points closer to an obstacle than `R_s`.
    pub dangerous_points: usize,
    /// The energy E and its terms (Eq. 24–28).
    pub energy: EnergyBreakdown,
    /// The objective R (Eq. 31).
    pub objective: f64,
}

impl PathMetrics {
    /// Evaluates `path` on `grid`: the clearance `D_min` (Eq. 23) of each point is read from
    /// `distance`, the distance transform of `grid` (cell centre to the nearest non-free cell
    /// centre, m). An infinite clearance (a map without obstacles) is clamped to the map's
    /// diagonal, `hypot(width, height) × resolution`, which no clearance on a map with an
    /// obstacle can exceed.
    pub fn evaluate(
        path: &[GridCoord],
        grid: &OccupancyGrid,
        distance: &DistanceField,
        config: &MetricsConfig,
    ) -> Result<Self, ParamError> {
        if distance.width() != grid.width() || distance.height() != grid.height() {
            return Err(ParamError {
                name: "distance",
                reason: format!(
                    "the distance field is {}x{} but the map is {}x{}",
                    distance.width(),
                    distance.height(),
                    grid.width(),
                    grid.height()
                ),
            });
        }
        Self::evaluate_with_clearance(path, grid, |c| distance.distance_m(c), config)
    }

    /// Evaluates `path` on `grid` with the clearance `D_min` (m) of each point given by
    /// `clearance_m` (normally the distance transform of `grid`); an infinite clearance (no
    /// obstacle) is clamped to the map's diagonal, `hypot(width, height) × resolution`. The
    /// points are the cells the path passes through ([`antnav_grid::path::traced_cells`]): for a
    /// grid path its own cells, for an any-angle path the cells its segments sweep.
    pub fn evaluate_with_clearance(
        path: &[GridCoord],
        grid: &OccupancyGrid,
        clearance_m: impl Fn(GridCoord) -> f64,
        config: &MetricsConfig,
    ) -> Result<Self, ParamError> {
        if path.is_empty() {
            return Err(ParamError {
                name: "path",
                reason: "an empty path has no metrics".to_string(),
            });
        }
        if let Some(c) = path.iter().find(|c| !grid.contains_coord(**c)) {
            return Err(ParamError {
                name: "path",
                reason: format!(
                    "point ({}, {}) is outside the {}x{} map",
                    c.x,
                    c.y,
                    grid.width(),
                    grid.height()
                ),
            });
        }
        let resolution_m = grid.resolution_m();
        let length_m = path_length_m(path, resolution_m);
        let turns = count_turns(path);
        let heading_change_rad = total_heading_change_rad(path);
        let diagonal_m = (grid.width() as f64).hypot(grid.height() as f64) * resolution_m;
        let safety = safety_index(
            antnav_grid::path::traced_cells(path)
                .into_iter()
                .map(&clearance_m),
            &config.safety,
            diagonal_m,
        )?;
        let energy = energy(
            length_m,
            heading_change_rad,
            turns,
            config.energy_constants()?,
        )?;
        let objective = objective(
            &config.weights,
            length_m,
            safety.safety,
            energy.total,
            config.time_term_s,
        )?;
        Ok(Self {
            length_m,
            turns,
            heading_change_rad,
            safety: safety.safety,
            dangerous_points: safety.dangerous_points,
            energy,
            objective,
        })
    }
}
