//! How the variants rank ant paths: IAACO's path index J, from a path's turns and heading
//! change (also the turns of MAACO's tie-break and of HGA-ACO's fitness). Sources in
//! [`crate::variants`].

use std::f64::consts::FRAC_PI_4;

use crate::topology::turn_class;

/// Turns (direction changes) and total heading change (rad) of a path given by its move
/// directions (`MOVES` indices).
pub fn turns_and_heading_change(dirs: &[u8]) -> (usize, f64) {
    let mut turns = 0;
    let mut total = 0.0;
    for w in dirs.windows(2) {
        let class = turn_class(w[0] as usize, w[1] as usize);
        if class > 0 {
            turns += 1;
            total += class as f64 * FRAC_PI_4;
        }
    }
    (turns, total)
}

/// IAACO's path index `J = K_L L + K_S S + K_E E`, with L the length (cells), S the number of
/// turns and E the total heading change (rad). **Guessed**: what S and E measure (the summary
/// names them smoothness and energy; a turn costs the robot a stop and a rotation, so both are
/// read off the turns).
pub fn path_index(
    length_cells: f64,
    dirs: &[u8],
    k_length: f64,
    k_smooth: f64,
    k_energy: f64,
) -> f64 {
    let (turns, heading) = turns_and_heading_change(dirs);
    k_length * length_cells + k_smooth * turns as f64 + k_energy * heading
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use super::*;

    fn close(a: f64, b: f64) {
        assert!((a - b).abs() < 1e-12, "{a} != {b}");
    }

    #[test]
    fn path_index_is_hand_computed() {
        // E, E, NE, N, N: turns at E→NE and NE→N, each π/4.
        let dirs = [0u8, 0, 1, 2, 2];
        let (turns, heading) = turns_and_heading_change(&dirs);
        assert_eq!(turns, 2);
        close(heading, PI / 2.0);
        let l = 4.0 + std::f64::consts::SQRT_2;
        close(
            path_index(l, &dirs, 0.7, 0.1, 0.2),
            0.7 * l + 0.1 * 2.0 + 0.2 * PI / 2.0,
        );
    }
}
