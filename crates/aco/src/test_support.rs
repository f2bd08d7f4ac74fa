//! Fixtures of the crate's unit tests.

use antnav_metrics::RobotEnergyConstants;

/// Valid energy constants for the crate's unit tests (any valid numbers do).
pub(crate) fn energy() -> RobotEnergyConstants {
    RobotEnergyConstants {
        voltage_v: 10.0,
        translate_current_a: 0.2,
        speed_m_per_s: 0.2,
        rotate_power_w: 2.0,
        rotate_speed_rad_per_s: 1.5,
        mu1_j_per_rad: 0.0,
        mu2_j_per_turn: 0.02,
    }
}
