//! One wheel servo: the velocity profile, the velocity PI loop (the XL430's velocity mode) with
//! its anti-windup, the drive's current limit, and the wheel's spin state.
//!
//! The servo runs its own control period (`SimConfig::servo_period_s`, 1 ms by default) whatever
//! the physics rate: a physics step is split into whole control periods no longer than it, so
//! the loop's discrete-time behaviour (and the energy it draws) does not depend on the physics
//! rate.

use antnav_robot::DcMotor;

/// PI gains and limits of the velocity loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct VelocityLoop {
    /// V per rad/s of error.
    pub kp_v_per_rad_s: f64,
    /// V per rad of integrated error.
    pub ki_v_per_rad: f64,
    /// Output clamp, ±V (the supply).
    pub limit_v: f64,
    /// The set point's rate limit, rad/s².
    pub profile_acceleration_rad_s2: f64,
}

/// The wheel's spin, the profile's set point and the loop's integrator.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Servo {
    /// Wheel speed, rad/s.
    pub speed_rad_s: f64,
    /// Integrated speed error, rad.
    pub integral_rad: f64,
    /// The profiled set point, rad/s.
    pub set_point_rad_s: f64,
}

impl Servo {
    /// Moves the profiled set point towards `goal_rad_s` by at most the profile acceleration
    /// times `dt_s`. Returns the set point at the middle of the step, which the loop tracks over
    /// the step (the value at its end would lead the ramp by a step, a first-order error in
    /// the step length).
    pub(crate) fn profile(&mut self, gains: &VelocityLoop, goal_rad_s: f64, dt_s: f64) -> f64 {
        let max_change = gains.profile_acceleration_rad_s2 * dt_s;
        let start = self.set_point_rad_s;
        self.set_point_rad_s += (goal_rad_s - start).clamp(-max_change, max_change);
        0.5 * (start + self.set_point_rad_s)
    }

    /// The voltage window the drive allows at the present speed: the supply `±U`, narrowed so the
    /// winding current `(V − k_e·ω)/R` stays within the stall current (the drive's current
    /// limit).
    pub(crate) fn voltage_window_v(&self, gains: &VelocityLoop, motor: &DcMotor) -> (f64, f64) {
        let emf_v = motor.back_emf_v_s_per_rad * self.speed_rad_s;
        let headroom_v = motor.resistance_ohm * motor.max_winding_current_a;
        let high = gains.limit_v.min(emf_v + headroom_v);
        let low = (-gains.limit_v).max(emf_v - headroom_v);
        (low.min(high), high)
    }

    /// The loop's voltage for `set_point_rad_s`, advancing the integrator by `dt_s`.
    ///
    /// Anti-windup by clamping the integrator to the voltage headroom: the integral term may
    /// take what the window leaves beside the proportional term, `ki·I ∈ [V_low − P, V_high − P]`
    /// (an integral already outside is only allowed to move back), so the integrator never
    /// freezes while the output has room, at any step length.
    pub(crate) fn voltage(
        &mut self,
        gains: &VelocityLoop,
        motor: &DcMotor,
        set_point_rad_s: f64,
        dt_s: f64,
    ) -> f64 {
        let (low_v, high_v) = self.voltage_window_v(gains, motor);
        let error = set_point_rad_s - self.speed_rad_s;
        let proportional_v = gains.kp_v_per_rad_s * error;
        if gains.ki_v_per_rad > 0.0 {
            let previous = self.integral_rad;
            let candidate = previous + error * dt_s;
            let upper = (high_v - proportional_v) / gains.ki_v_per_rad;
            let lower = (low_v - proportional_v) / gains.ki_v_per_rad;
            self.integral_rad = if candidate > upper {
                upper.max(previous.min(candidate))
            } else if candidate < lower {
                lower.min(previous.max(candidate))
            } else {
                candidate
            };
            let integral_limit = gains.limit_v / gains.ki_v_per_rad;
            self.integral_rad = self.integral_rad.clamp(-integral_limit, integral_limit);
        }
        (proportional_v + gains.ki_v_per_rad * self.integral_rad).clamp(low_v, high_v)
    }

    /// The wheel speed after `dt_s` under the voltage, a constant external torque
    /// `external_n_m` (the ground's reaction) and the Coulomb torque `coulomb_n_m`: the drive,
    /// back-EMF and viscous friction integrated implicitly,
    /// `J (ω' − ω)/dt = k_t (V − k_e ω')/R − b_v ω' + τ_ext`, then the Coulomb torque (gear and
    /// tyre rolling resistance) applied against the motion and never past standstill (it holds
    /// a wheel whose drive is below it). Returns the speed and the Coulomb torque actually
    /// applied (signed, opposing the motion), N·m.
    pub(crate) fn free_speed_rad_s(
        &self,
        motor: &DcMotor,
        inertia_kg_m2: f64,
        voltage_v: f64,
        external_n_m: f64,
        coulomb_n_m: f64,
        dt_s: f64,
    ) -> (f64, f64) {
        let drive = motor.torque_constant_n_m_per_a / motor.resistance_ohm;
        let stiffness = inertia_kg_m2 + dt_s * motor.damping_n_m_s_per_rad();
        let linear = (inertia_kg_m2 * self.speed_rad_s + dt_s * (drive * voltage_v + external_n_m))
            / stiffness;
        let max_change = dt_s * coulomb_n_m / stiffness;
        let speed = if linear > 0.0 {
            (linear - max_change).max(0.0)
        } else {
            (linear + max_change).min(0.0)
        };
        (speed, (linear - speed) * stiffness / dt_s)
    }

    /// Advances the servo over one physics step of `dt_s` in `substeps` control periods: each
    /// period profiles the set point, runs the PI loop and integrates the wheel's spin under
    /// the ground's reaction torque `external_n_m` (held over the step). Returns what the step
    /// drew and did, for the report.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn advance(
        &mut self,
        gains: &VelocityLoop,
        motor: &DcMotor,
        inertia_kg_m2: f64,
        goal_rad_s: f64,
        external_n_m: f64,
        coulomb_n_m: f64,
        dt_s: f64,
        substeps: usize,
    ) -> ServoStep {
        let n = substeps.max(1);
        let h = dt_s / n as f64;
        let mut out = ServoStep::default();
        for j in 0..n {
            let set_point = self.profile(gains, goal_rad_s, h);
            let voltage_v = self.voltage(gains, motor, set_point, h);
            let (speed, coulomb_applied_n_m) = self.free_speed_rad_s(
                motor,
                inertia_kg_m2,
                voltage_v,
                external_n_m,
                coulomb_n_m,
                h,
            );
            let mean_speed = 0.5 * (self.speed_rad_s + speed);
            let current_a = motor.current_a(voltage_v, mean_speed);
            out.motion_energy_j += (voltage_v * current_a).max(0.0) * h;
            out.voltage_time_v_s += voltage_v * h;
            out.current_time_a_s += current_a * h;
            out.speed_time_rad += mean_speed * h;
            out.coulomb_time_n_m_s += coulomb_applied_n_m * h;
            out.ramp_voltage_time_v_s += voltage_v * h * (j as f64 + 0.5) / n as f64;
            out.set_point_rad_s = set_point;
            out.peak_current_a = out.peak_current_a.max(current_a.abs());
            self.speed_rad_s = speed;
        }
        out
    }
}

/// What one servo did over a physics step (sums over its control periods).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct ServoStep {
    /// `Σ max(0, V·i)·h`, J.
    pub motion_energy_j: f64,
    /// `Σ V·h`, V·s.
    pub voltage_time_v_s: f64,
    /// `Σ i·h`, A·s.
    pub current_time_a_s: f64,
    /// `Σ ω̄·h`, rad.
    pub speed_time_rad: f64,
    /// `Σ τ_coulomb·h`, N·m·s.
    pub coulomb_time_n_m_s: f64,
    /// `Σ V·h·(t/dt)` (t the period's mid time), for a correction growing linearly over the
    /// step, V·s.
    pub ramp_voltage_time_v_s: f64,
    /// The last period's (mid-period) set point, rad/s.
    pub set_point_rad_s: f64,
    /// The largest |winding current| of a period, A.
    pub peak_current_a: f64,
}

#[cfg(test)]
mod tests {
    use super::*;
    use antnav_robot::MotorConstants;

    fn gains() -> VelocityLoop {
        VelocityLoop {
            kp_v_per_rad_s: 1.43,
            ki_v_per_rad: 46.4,
            limit_v: 11.1,
            profile_acceleration_rad_s2: 75.0,
        }
    }

    #[test]
    fn profile_ramps_at_the_acceleration() {
        let mut servo = Servo::default();
        // 75 rad/s² × 0.01 s = 0.75 rad/s per step until the goal.
        // The loop gets the mid-step value.
        assert_eq!(servo.profile(&gains(), 2.0, 0.01), 0.375);
        assert_eq!(servo.profile(&gains(), 2.0, 0.01), 1.125);
        assert_eq!(servo.profile(&gains(), 2.0, 0.01), 1.75);
        assert_eq!(servo.set_point_rad_s, 2.0);
        assert_eq!(servo.profile(&gains(), -1.0, 0.1), 0.5);
        assert_eq!(servo.set_point_rad_s, -1.0);
    }

    /// The integrator takes the headroom the proportional term leaves, in one long step,
    /// instead of freezing: error 1 rad/s, P = 1.43 V, headroom 11.1 − 1.43 = 9.67 V.
    #[test]
    fn integrator_fills_the_headroom_in_a_long_step() {
        let motor = DcMotor::from_constants(&MotorConstants::xl430_w250_t());
        let mut servo = Servo {
            speed_rad_s: 5.0,
            ..Servo::default()
        };
        let v = servo.voltage(&gains(), &motor, 6.0, 0.5);
        assert!((v - 11.1).abs() < 1e-12, "{v}");
        assert!((servo.integral_rad - (11.1 - 1.43) / 46.4).abs() < 1e-12);
    }

    /// At standstill the window is the supply; turning at +5 rad/s the current limit keeps
    /// V ≥ k_e·5 − R·1.248 A.
    #[test]
    fn current_limit_narrows_the_window() {
        let motor = DcMotor::from_constants(&MotorConstants::xl430_w250_t());
        let at_rest = Servo::default();
        assert_eq!(at_rest.voltage_window_v(&gains(), &motor), (-11.1, 11.1));
        let turning = Servo {
            speed_rad_s: 5.0,
            ..Servo::default()
        };
        let (low, high) = turning.voltage_window_v(&gains(), &motor);
        let expected_low = motor.back_emf_v_s_per_rad * 5.0 - 11.1;
        assert!((low - expected_low).abs() < 1e-12 && high == 11.1);
    }

    #[test]
    fn coulomb_friction_holds_a_weakly_driven_wheel() {
        let motor = DcMotor::from_constants(&MotorConstants::xl430_w250_t());
        let servo = Servo::default();
        // 0.1 V drives k_t·0.1/R = 0.013 N m, below the 0.05 N m Coulomb friction.
        let (speed, applied) = servo.free_speed_rad_s(&motor, 7e-3, 0.1, 0.0, 0.05, 0.005);
        assert_eq!(speed, 0.0);
        assert!(applied > 0.0 && applied < 0.05);
    }
}
