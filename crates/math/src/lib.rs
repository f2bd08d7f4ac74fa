//! Numerical helpers shared by every crate of antnav that needs them, so each exists once:
//! angles wrapped to one interval.
//!
//! Knows nothing of grids, robots or planners; depends on no other crate.

use std::f64::consts::{PI, TAU};

/// `angle_rad` wrapped to (−π, π], rad.
///
/// Exact for angles already in (−π, π] (returned unchanged, `%` of a float is exact); an angle
/// outside is moved by one multiple of 2π after the remainder, one rounding.
pub fn wrap_angle_rad(angle_rad: f64) -> f64 {
    let mut a = angle_rad % TAU;
    if a > PI {
        a -= TAU;
    } else if a <= -PI {
        a += TAU;
    }
    a
}

#[cfg(test)]
mod tests {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

    use super::wrap_angle_rad;

    #[test]
    fn angles_wrap_to_minus_pi_exclusive_pi_inclusive() {
        assert_eq!(wrap_angle_rad(PI), PI);
        assert_eq!(wrap_angle_rad(-PI), PI);
        assert_eq!(wrap_angle_rad(0.25), 0.25);
        assert_eq!(wrap_angle_rad(-FRAC_PI_4), -FRAC_PI_4);
        assert!((wrap_angle_rad(3.0 * FRAC_PI_2) + FRAC_PI_2).abs() < 1e-15);
        assert!((wrap_angle_rad(-3.0 * FRAC_PI_2) - FRAC_PI_2).abs() < 1e-15);
        assert!((wrap_angle_rad(7.0 * PI) - PI).abs() < 1e-14);
    }
}
