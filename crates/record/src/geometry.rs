//! Small pieces shared by the recorders: time stamps, decimation, yaw quaternions, wheel angles,
//! the pheromone colour ramp.

use nalgebra::Isometry2;

use crate::RobotSample;

/// Simulated seconds to nanoseconds, rounded to the nearest nanosecond; negative or non-finite
/// times map to 0.
pub(crate) fn ns_from_s(time_s: f64) -> u64 {
    if time_s.is_finite() && time_s > 0.0 {
        (time_s * 1e9).round() as u64
    } else {
        0
    }
}

/// Quaternion `(x, y, z, w)` of a rotation by `yaw_rad` about z.
pub(crate) fn quat_from_yaw(yaw_rad: f64) -> [f64; 4] {
    let half = 0.5 * yaw_rad;
    [0.0, 0.0, half.sin(), half.cos()]
}

/// Quaternion `(x, y, z, w)` of a rotation by `angle_rad` about y.
pub(crate) fn quat_about_y(angle_rad: f64) -> [f64; 4] {
    let half = 0.5 * angle_rad;
    [0.0, half.sin(), 0.0, half.cos()]
}

/// `world_from_odom = world_from_robot * odom_from_robot^-1`.
pub(crate) fn world_from_odom(s: &RobotSample<'_>) -> Isometry2<f64> {
    s.world_from_robot * s.odom_from_robot.inverse()
}

/// Keeps the first sample of each period of `1 / rate_hz` simulated seconds.
#[derive(Debug, Clone)]
pub(crate) struct Decimator {
    rate_hz: f64,
    last_period: Option<i64>,
}

impl Decimator {
    pub(crate) fn new(rate_hz: f64) -> Self {
        Self {
            rate_hz,
            last_period: None,
        }
    }

    /// Whether the sample at `time_s` starts a new period. A tolerance of 1e-6 of a period keeps
    /// samples on the period boundary (t = k / rate in floating point) in the period they start.
    pub(crate) fn keep(&mut self, time_s: f64) -> bool {
        let period = (time_s * self.rate_hz + 1e-6).floor() as i64;
        match self.last_period {
            Some(last) if period <= last => false,
            _ => {
                self.last_period = Some(period);
                true
            }
        }
    }
}

/// Whether a `/contacts` message is due: when contact starts or ends (at any physics step, so
/// a short contact between two kept samples is not lost), and at kept samples while in contact.
pub(crate) fn contacts_due(kept: bool, in_contact: bool, contact_was_open: bool) -> bool {
    in_contact != contact_was_open || (kept && in_contact)
}

/// Integrates the wheel angles from their speeds over every sample (trapezoidal rule).
#[derive(Debug, Clone, Default)]
pub(crate) struct WheelAngles {
    last: Option<(f64, [f64; 2])>,
    angle_rad: [f64; 2],
}

impl WheelAngles {
    pub(crate) fn update(&mut self, s: &RobotSample<'_>) -> [f64; 2] {
        let speeds = [s.wheels[0].speed_radps, s.wheels[1].speed_radps];
        if let Some((t0, w0)) = self.last {
            let dt = s.time_s - t0;
            if dt.is_finite() && dt > 0.0 {
                for i in 0..2 {
                    self.angle_rad[i] += 0.5 * (w0[i] + speeds[i]) * dt;
                }
            }
        }
        self.last = Some((s.time_s, speeds));
        self.angle_rad
    }
}

/// The largest finite value of `field`, or `None` if there is none above 0.
pub(crate) fn positive_max(field: &[f64]) -> Option<f64> {
    let max = field
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(f64::NEG_INFINITY, f64::max);
    (max > 0.0).then_some(max)
}

/// `value / max` scaled to 0..=255 and rounded; non-finite or negative values give 0.
pub(crate) fn normalized_u8(value: f64, max: f64) -> u8 {
    if !(value.is_finite() && value > 0.0 && max > 0.0) {
        return 0;
    }
    (value / max * 255.0).round().clamp(0.0, 255.0) as u8
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::WheelSample;

    fn sample(time_s: f64, speed_radps: f64) -> RobotSample<'static> {
        let w = WheelSample {
            speed_radps,
            ..WheelSample::default()
        };
        RobotSample {
            time_s,
            world_from_robot: Isometry2::identity(),
            odom_from_robot: Isometry2::identity(),
            linear_mps: 0.0,
            angular_radps: 0.0,
            wheels: [w, w],
            power_w: 0.0,
            energy_j: 0.0,
            contacts: &[],
        }
    }

    #[test]
    fn decimator_keeps_one_sample_in_four_from_200_to_50_hz() {
        let mut d = Decimator::new(50.0);
        let kept: Vec<usize> = (0..20).filter(|&k| d.keep(k as f64 * 0.005)).collect();
        // 200 Hz -> 50 Hz: steps 0, 4, 8, 12, 16 start the 20 ms periods.
        assert_eq!(kept, vec![0, 4, 8, 12, 16]);
    }

    #[test]
    fn contacts_are_due_at_start_end_and_kept_samples_in_contact() {
        // (kept, in_contact, was_open) -> due
        assert!(contacts_due(false, true, false)); // starts between kept samples
        assert!(contacts_due(false, false, true)); // ends between kept samples
        assert!(contacts_due(true, true, true)); // continues, kept
        assert!(!contacts_due(false, true, true)); // continues, not kept
        assert!(!contacts_due(true, false, false)); // no contact
    }

    #[test]
    fn wheel_angle_of_constant_speed_is_speed_times_time() {
        let mut a = WheelAngles::default();
        let mut last = [0.0; 2];
        for k in 0..=200 {
            last = a.update(&sample(k as f64 * 0.005, 2.0));
        }
        // 2 rad/s for 1 s.
        assert!((last[0] - 2.0).abs() < 1e-12 && (last[1] - 2.0).abs() < 1e-12);
    }

    #[test]
    fn yaw_quaternion_of_a_quarter_turn() {
        let q = quat_from_yaw(std::f64::consts::FRAC_PI_2);
        let h = std::f64::consts::FRAC_1_SQRT_2;
        assert!((q[2] - h).abs() < 1e-15 && (q[3] - h).abs() < 1e-15);
    }

    #[test]
    fn world_from_odom_composes_the_two_poses() {
        // The robot is at (2, 1) facing +y in the world and at (1, 0) facing +x in odom:
        // odom's origin is then where the robot is after going back 1 m along its own -x... i.e.
        // world_from_odom maps odom (1, 0) to world (2, 1) with a quarter turn.
        let mut s = sample(0.0, 0.0);
        s.world_from_robot = Isometry2::new(
            nalgebra::Vector2::new(2.0, 1.0),
            std::f64::consts::FRAC_PI_2,
        );
        s.odom_from_robot = Isometry2::new(nalgebra::Vector2::new(1.0, 0.0), 0.0);
        let w = world_from_odom(&s);
        // Translation: (2, 1) - R(90deg) * (1, 0) = (2, 1) - (0, 1) = (2, 0).
        assert!((w.translation.x - 2.0).abs() < 1e-12 && w.translation.y.abs() < 1e-12);
        assert!((w.rotation.angle() - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    }

    #[test]
    fn normalized_values_span_0_to_255() {
        assert_eq!(normalized_u8(0.0, 2.0), 0);
        assert_eq!(normalized_u8(1.0, 2.0), 128); // 127.5 rounds up
        assert_eq!(normalized_u8(2.0, 2.0), 255);
        assert_eq!(normalized_u8(f64::NAN, 2.0), 0);
        assert_eq!(positive_max(&[0.0, 3.0, f64::INFINITY, 1.0]), Some(3.0));
        assert_eq!(positive_max(&[0.0, -1.0]), None);
    }
}
