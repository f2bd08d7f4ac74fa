//! Numerical helpers shared by every crate of antnav that needs them, so each exists once:
//! angles wrapped to one interval.
//!
//! Knows nothing of grids, robots or planners; depends on no other crate.

use std::f64::consts::{PI, TAU};

/// `angle_rad` wrapped to (−π, π], rad: the Euclidean remainder by 2π, less 2π above π.
///
/// Angles in [0, π] come back unchanged; an angle in (−π, 0) comes back within one rounding of
/// itself (it goes through `angle + 2π`, whose last bit is coarser). The simulator integrates
/// its heading through this function at every step, so its arithmetic is part of every driven
/// trajectory.
pub fn wrap_angle_rad(angle_rad: f64) -> f64 {
    let wrapped = angle_rad.rem_euclid(TAU);
    if wrapped > PI { wrapped - TAU } else { wrapped }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

    use super::wrap_angle_rad;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 4.0 * f64::EPSILON * b.abs().max(1.0)
    }

    #[test]
    fn angles_wrap_to_minus_pi_exclusive_pi_inclusive() {
        assert_eq!(wrap_angle_rad(PI), PI);
        assert_eq!(wrap_angle_rad(-PI), PI);
        assert_eq!(wrap_angle_rad(0.25), 0.25);
        assert_eq!(wrap_angle_rad(0.0), 0.0);
        assert!(close(wrap_angle_rad(-FRAC_PI_4), -FRAC_PI_4));
        assert!(close(wrap_angle_rad(-1e-3), -1e-3));
        assert!(close(wrap_angle_rad(3.0 * FRAC_PI_2), -FRAC_PI_2));
        assert!(close(wrap_angle_rad(-3.0 * FRAC_PI_2), FRAC_PI_2));
        assert!(close(wrap_angle_rad(7.0 * PI), PI));
        for k in -40..=40 {
            let a = wrap_angle_rad(0.1 * k as f64);
            assert!(a > -PI && a <= PI, "{k}: {a}");
        }
    }
}
