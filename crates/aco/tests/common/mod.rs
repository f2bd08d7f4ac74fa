//! Fixtures shared by the colony's tests and benchmarks (and the registry's compare example).

use antnav_metrics::{MetricsConfig, RobotEnergyConstants};

/// The energy constants `ieaco-r` ran with before robot constants left the planner crate: the
/// Burger's XL430 torque–current and torque–speed lines at an assumed 0.0125 N·m cruise torque
/// (from the XL430-W250-T e-manual's 11.1 V figures: 1.4 N·m and 1.3 A at stall, 57 rpm no
/// load, 52 mA standby). A fixture, so the colony's pinned outcomes stay comparable; driven
/// runs use constants calibrated on the simulated robot instead.
pub fn pinned_energy_constants() -> RobotEnergyConstants {
    let torque_nm = 0.0125;
    let current_a = 2.0 * (0.052 + 1.25 / 1.4 * torque_nm);
    let speed_m_per_s = 5.97 * (1.0 - torque_nm / 1.4) * 0.033;
    RobotEnergyConstants {
        voltage_v: 11.1,
        translate_current_a: current_a,
        speed_m_per_s,
        rotate_power_w: 11.1 * current_a,
        rotate_speed_rad_per_s: 1.8,
        mu1_j_per_rad: 0.0,
        mu2_j_per_turn: 0.5 * 1.0017 * speed_m_per_s * speed_m_per_s,
    }
}

/// The default objective with [`pinned_energy_constants`].
pub fn pinned_objective() -> MetricsConfig {
    MetricsConfig::with_energy(pinned_energy_constants())
}
