//! Simulation settings: step rate, traction and resistance coefficients.

use crate::SimError;

/// Settings of a simulation run. [`SimConfig::default`] documents each default.
#[derive(Debug, Clone, PartialEq)]
pub struct SimConfig {
    /// Physics rate, Hz (fixed step `1 / physics_hz`). Default 200.
    pub physics_hz: f64,
    /// Tyre-floor friction coefficient μ bounding each wheel's contact force by μ·N.
    /// Default 0.8, rubber on a hard floor. (ROBOTIS's Gazebo models set 0.1, a simulator tuning
    /// value rather than a measurement.)
    pub tyre_friction_mu: f64,
    /// Caster resistance: the caster's contact force is bounded by this times its normal load,
    /// opposing the caster point's motion in any direction. Default 0.05 (a ball caster in a
    /// plastic socket; an assumption, no published figure).
    pub caster_resistance_coeff: f64,
    /// Tyre rolling resistance coefficient: each rolling wheel is braked by a torque of this
    /// times its normal load times the wheel radius (the tyre's hysteresis). Default 0.01, an
    /// assumption: the order of solid rubber on a hard floor; no published figure for the
    /// Burger's tyre.
    pub tyre_rolling_resistance_coeff: f64,
    /// The wheel servos' control period, s: each physics step runs the servos' velocity loop in
    /// whole periods no longer than this, so the loop does not change with the physics rate.
    /// Default 1 ms, assumed (ROBOTIS does not publish the XL430's loop rate).
    pub servo_period_s: f64,
    /// Gravity for the normal loads, m/s². Default 9.81. The plane itself is simulated with zero
    /// gravity, top down.
    pub gravity_m_s2: f64,
    /// Friction between the robot's body and obstacles. Default 0.3.
    pub body_friction: f64,
    /// Projected Gauss-Seidel sweeps finishing the ground-contact solve in the rare case its
    /// active set does not settle (see the `traction` module). Default 50.
    pub traction_iterations: usize,
    /// Step rapier every step, also far from obstacles (where the simulator otherwise integrates
    /// the free body itself, see [`crate::Sim`]). Default false.
    pub always_step_rapier: bool,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            physics_hz: 200.0,
            tyre_friction_mu: 0.8,
            caster_resistance_coeff: 0.05,
            tyre_rolling_resistance_coeff: 0.01,
            servo_period_s: 1e-3,
            gravity_m_s2: 9.81,
            body_friction: 0.3,
            traction_iterations: 50,
            always_step_rapier: false,
        }
    }
}

impl SimConfig {
    /// The fixed step, s.
    pub fn dt_s(&self) -> f64 {
        1.0 / self.physics_hz
    }

    /// Checks every field is in range.
    pub fn validate(&self) -> Result<(), SimError> {
        let check = |ok: bool, field: &'static str, value: f64| {
            if ok {
                Ok(())
            } else {
                Err(SimError::InvalidConfig { field, value })
            }
        };
        check(
            self.physics_hz.is_finite() && self.physics_hz >= 1.0,
            "physics_hz",
            self.physics_hz,
        )?;
        check(
            self.tyre_friction_mu.is_finite() && self.tyre_friction_mu >= 0.0,
            "tyre_friction_mu",
            self.tyre_friction_mu,
        )?;
        check(
            self.caster_resistance_coeff.is_finite() && self.caster_resistance_coeff >= 0.0,
            "caster_resistance_coeff",
            self.caster_resistance_coeff,
        )?;
        check(
            self.tyre_rolling_resistance_coeff.is_finite()
                && self.tyre_rolling_resistance_coeff >= 0.0,
            "tyre_rolling_resistance_coeff",
            self.tyre_rolling_resistance_coeff,
        )?;
        check(
            self.servo_period_s.is_finite() && self.servo_period_s > 0.0,
            "servo_period_s",
            self.servo_period_s,
        )?;
        check(
            self.gravity_m_s2.is_finite() && self.gravity_m_s2 > 0.0,
            "gravity_m_s2",
            self.gravity_m_s2,
        )?;
        check(
            self.body_friction.is_finite() && self.body_friction >= 0.0,
            "body_friction",
            self.body_friction,
        )?;
        check(
            self.traction_iterations >= 1,
            "traction_iterations",
            self.traction_iterations as f64,
        )?;
        Ok(())
    }
}
