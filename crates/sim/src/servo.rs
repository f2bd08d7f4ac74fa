//! One wheel servo: the velocity PI loop (the XL430's velocity mode) and the wheel's spin state.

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
}

/// The wheel's spin and the loop's integrator.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Servo {
    /// Wheel speed, rad/s.
    pub speed_rad_s: f64,
    /// Integrated speed error, rad.
    pub integral_rad: f64,
}

impl Servo {
    /// The loop's voltage for `command_rad_s`, advancing the integrator by `dt_s`. Anti-windup by
    /// conditional integration: the integrator holds while the output is saturated in the
    /// direction the error pushes, and its own contribution never exceeds the supply.
    pub(crate) fn voltage(&mut self, gains: &VelocityLoop, command_rad_s: f64, dt_s: f64) -> f64 {
        let error = command_rad_s - self.speed_rad_s;
        let candidate = self.integral_rad + error * dt_s;
        let unclamped = gains.kp_v_per_rad_s * error + gains.ki_v_per_rad * candidate;
        let saturated_same_way = (unclamped > gains.limit_v && error > 0.0)
            || (unclamped < -gains.limit_v && error < 0.0);
        if !saturated_same_way {
            self.integral_rad = candidate;
        }
        if gains.ki_v_per_rad > 0.0 {
            let integral_limit = gains.limit_v / gains.ki_v_per_rad;
            self.integral_rad = self.integral_rad.clamp(-integral_limit, integral_limit);
        }
        (gains.kp_v_per_rad_s * error + gains.ki_v_per_rad * self.integral_rad)
            .clamp(-gains.limit_v, gains.limit_v)
    }

    /// The wheel speed after `dt_s` with no ground force, the back-EMF integrated implicitly:
    /// `J (ω' − ω)/dt = k_t (V − k_e ω') / R`.
    pub(crate) fn free_speed_rad_s(
        &self,
        motor: &DcMotor,
        inertia_kg_m2: f64,
        voltage_v: f64,
        dt_s: f64,
    ) -> f64 {
        let drive = motor.torque_constant_n_m_per_a / motor.resistance_ohm;
        (inertia_kg_m2 * self.speed_rad_s + dt_s * drive * voltage_v)
            / (inertia_kg_m2 + dt_s * motor.back_emf_damping_n_m_s_per_rad())
    }
}
