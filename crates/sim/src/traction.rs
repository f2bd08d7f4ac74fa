//! Ground contact forces: wheel traction and caster resistance, solved at the velocity level.
//!
//! Each ground contact (two wheels, the casters) has two rows in the robot frame: longitudinal
//! (x) and lateral (y). The solve finds the contact forces `f` that would bring every contact
//! point's slip velocity to zero at the end of the step,
//! `u_free + dt·A·f = 0`, with `A` the contacts' inverse effective mass: the robot body's
//! (`d_a·d_b/m + (r_a×d_a)(r_b×d_b)/I`) plus, on a wheel's longitudinal row, the wheel's own
//! `r_w² / (J + dt·b)` (its spin inertia `J`, stiffened by the back-EMF damping `b` which is
//! integrated implicitly). Each contact's force is then bounded by a friction circle:
//! `|f| ≤ μ·N` for a wheel, `|f| ≤ c·N` for a caster: Coulomb friction with sticking and
//! sliding. A sliding contact's force is `−bound·û` with `û` the direction of its slip at the
//! end of the step.
//!
//! The bounded problem is solved by an active set: sticking contacts are solved exactly with the
//! sliding contacts' forces fixed; a sticking contact over its bound starts sliding, a sliding one
//! whose slip would reverse sticks again; sliding directions are refined until nothing changes
//! (typically two or three passes: a moving robot's caster always slides, its wheels stick). In
//! the robot frame `A` is constant, so the inverse of every sticking subset's block is built once.
//! Should the active set not settle, projected Gauss-Seidel over the 2×2 contact blocks finishes
//! the solve.
//!
//! Three contacts on a rigid body over-constrain it (six rows, five degrees of freedom with the
//! wheels' spin): the internal force between the wheels' lateral rows and the caster is not
//! determined by rigid contacts. A tiny compliance `ε = 1e-6·tr(A)/rows` on every row (tyre and
//! caster elasticity in spirit) makes `A` invertible and picks the least-norm split.
//!
//! The wheel's longitudinal slip is `u = (ground velocity of the contact point)·x − r_w·ω_w`:
//! a sticking wheel rolls without slip, a saturated one slides (spinning against a wall, locking
//! when braking hard).

use nalgebra::{DMatrix, Matrix2, Vector2};

/// The solve stops once no sliding force changes by more than this, N.
const CONVERGED_N: f64 = 1e-9;
/// Relative regularisation of `A` (see the module docs).
const COMPLIANCE_FRACTION: f64 = 1e-6;
/// Active-set passes before falling back to Gauss-Seidel.
const ACTIVE_SET_PASSES: usize = 40;
/// Subset inverses are precomputed up to this many contacts (2^n subsets).
const MAX_ACTIVE_SET_CONTACTS: usize = 6;

/// A ground contact in the robot frame.
#[derive(Debug, Clone, Copy)]
pub(crate) struct GroundContact {
    /// Contact point relative to the centre of mass, robot frame, m.
    pub from_com_m: Vector2<f64>,
    /// Bound on the contact force magnitude, N.
    pub bound_n: f64,
    /// Extra compliance of the longitudinal row (a wheel's `r_w² / (J + dt·b)`), 1/kg.
    pub longitudinal_compliance_per_kg: f64,
}

/// The inverse of one sticking subset's block of `A`.
#[derive(Debug, Clone)]
struct SubsetInverse {
    /// Rows of `A` in the subset.
    rows: Vec<usize>,
    /// Inverse of `A[rows, rows]`.
    inverse: DMatrix<f64>,
}

/// The solver, with `A` and the inverses it needs built for a fixed step.
#[derive(Debug, Clone)]
pub(crate) struct TractionSolver {
    contacts: Vec<GroundContact>,
    /// `A + εI`, full, `2n × 2n`.
    a: DMatrix<f64>,
    /// `(dt·A_kk)⁻¹` for Gauss-Seidel.
    diagonal_inverse: Vec<Matrix2<f64>>,
    /// Indexed by the bit mask of sticking contacts (empty when there are too many contacts).
    subsets: Vec<Option<SubsetInverse>>,
    dt_s: f64,
    iterations: usize,
    /// Scratch: right-hand side and solution of a subset solve.
    rhs: Vec<f64>,
    solution: Vec<f64>,
}

impl TractionSolver {
    pub(crate) fn new(
        contacts: Vec<GroundContact>,
        inverse_mass_per_kg: f64,
        inverse_inertia_per_kg_m2: f64,
        dt_s: f64,
        iterations: usize,
    ) -> Self {
        let n = contacts.len();
        let direction = |row: usize| {
            if row.is_multiple_of(2) {
                Vector2::x()
            } else {
                Vector2::y()
            }
        };
        let mut a = DMatrix::from_fn(2 * n, 2 * n, |i, j| {
            let (ci, cj) = (&contacts[i / 2], &contacts[j / 2]);
            let (di, dj) = (direction(i), direction(j));
            di.dot(&dj) * inverse_mass_per_kg
                + ci.from_com_m.perp(&di) * cj.from_com_m.perp(&dj) * inverse_inertia_per_kg_m2
        });
        for (k, c) in contacts.iter().enumerate() {
            a[(2 * k, 2 * k)] += c.longitudinal_compliance_per_kg;
        }
        let epsilon = COMPLIANCE_FRACTION * a.trace() / (2 * n).max(1) as f64;
        for i in 0..2 * n {
            a[(i, i)] += epsilon;
        }
        let diagonal_inverse = (0..n)
            .map(|k| {
                let block = a.fixed_view::<2, 2>(2 * k, 2 * k).into_owned() * dt_s;
                block.try_inverse().unwrap_or_else(Matrix2::zeros)
            })
            .collect();
        let subsets = if n <= MAX_ACTIVE_SET_CONTACTS {
            (0..1usize << n)
                .map(|mask| {
                    let rows: Vec<usize> = (0..n)
                        .filter(|k| mask & (1 << k) != 0)
                        .flat_map(|k| [2 * k, 2 * k + 1])
                        .collect();
                    let block =
                        DMatrix::from_fn(rows.len(), rows.len(), |i, j| a[(rows[i], rows[j])]);
                    block
                        .try_inverse()
                        .map(|inverse| SubsetInverse { rows, inverse })
                })
                .collect()
        } else {
            Vec::new()
        };
        Self {
            contacts,
            a,
            diagonal_inverse,
            subsets,
            dt_s,
            iterations,
            rhs: vec![0.0; 2 * n],
            solution: vec![0.0; 2 * n],
        }
    }

    /// Slip velocity of contact `k` at the end of the step under `forces`.
    fn slip_after(
        &self,
        k: usize,
        free_slip_m_s: &[Vector2<f64>],
        forces: &[Vector2<f64>],
    ) -> Vector2<f64> {
        let mut u = free_slip_m_s[k];
        for (l, f) in forces.iter().enumerate() {
            u += self.a.fixed_view::<2, 2>(2 * k, 2 * l) * f * self.dt_s;
        }
        u
    }

    /// Solves for the contact forces (robot frame, N) given each contact's slip velocity without
    /// ground forces (`free_slip_m_s`, robot frame), writing them to `forces`.
    pub(crate) fn solve(&mut self, free_slip_m_s: &[Vector2<f64>], forces: &mut [Vector2<f64>]) {
        let n = self.contacts.len();
        forces.iter_mut().for_each(|f| *f = Vector2::zeros());
        let settled = !self.subsets.is_empty() && self.solve_active_set(free_slip_m_s, forces);
        if settled {
            return;
        }
        self.gauss_seidel(free_slip_m_s, forces, n);
    }

    /// The active-set solve; false if it did not settle.
    fn solve_active_set(
        &mut self,
        free_slip_m_s: &[Vector2<f64>],
        forces: &mut [Vector2<f64>],
    ) -> bool {
        let n = self.contacts.len();
        let all = (1usize << n) - 1;
        let mut sliding = 0usize;
        for _ in 0..ACTIVE_SET_PASSES {
            let sticking = all & !sliding;
            let Some(subset) = &self.subsets[sticking] else {
                return false;
            };
            // Sticking rows: A_SS f_S = −u_S/dt − A_SF f_F.
            for (i, &row) in subset.rows.iter().enumerate() {
                let mut rhs =
                    -[free_slip_m_s[row / 2].x, free_slip_m_s[row / 2].y][row % 2] / self.dt_s;
                for k in (0..n).filter(|k| sliding & (1 << k) != 0) {
                    rhs -=
                        self.a[(row, 2 * k)] * forces[k].x + self.a[(row, 2 * k + 1)] * forces[k].y;
                }
                self.rhs[i] = rhs;
            }
            let m = subset.rows.len();
            for i in 0..m {
                self.solution[i] = (0..m).map(|j| subset.inverse[(i, j)] * self.rhs[j]).sum();
            }
            for (i, &row) in subset.rows.iter().enumerate() {
                if row.is_multiple_of(2) {
                    forces[row / 2].x = self.solution[i];
                } else {
                    forces[row / 2].y = self.solution[i];
                }
            }
            let mut changed = false;
            for k in (0..n).filter(|k| sticking & (1 << k) != 0) {
                let bound = self.contacts[k].bound_n;
                let norm = forces[k].norm();
                if norm > bound {
                    forces[k] *= bound / norm;
                    sliding |= 1 << k;
                    changed = true;
                }
            }
            if changed {
                continue;
            }
            let mut largest_change_n: f64 = 0.0;
            let was_sliding = sliding;
            for k in (0..n).filter(|k| was_sliding & (1 << k) != 0) {
                let u = self.slip_after(k, free_slip_m_s, forces);
                let speed = u.norm();
                if speed <= f64::EPSILON || u.dot(&forces[k]) >= 0.0 {
                    sliding &= !(1 << k);
                    changed = true;
                    continue;
                }
                // Damped: halfway between the old direction and the one the slip asks for
                // (undamped, strongly coupled sliding wheels oscillate).
                let bound = self.contacts[k].bound_n;
                let blended = forces[k] / bound - u / speed;
                let blended_norm = blended.norm();
                let updated = if blended_norm > f64::EPSILON {
                    blended * (bound / blended_norm)
                } else {
                    u * (-bound / speed)
                };
                largest_change_n = largest_change_n.max((updated - forces[k]).amax());
                forces[k] = updated;
            }
            if !changed && largest_change_n < CONVERGED_N {
                return true;
            }
        }
        false
    }

    /// Projected Gauss-Seidel over the contact blocks, from the forces given.
    fn gauss_seidel(
        &mut self,
        free_slip_m_s: &[Vector2<f64>],
        forces: &mut [Vector2<f64>],
        n: usize,
    ) {
        for _ in 0..self.iterations {
            let mut largest_change_n: f64 = 0.0;
            for k in 0..n {
                let u = self.slip_after(k, free_slip_m_s, forces);
                let unbounded = forces[k] - self.diagonal_inverse[k] * u;
                let bound = self.contacts[k].bound_n;
                let norm = unbounded.norm();
                let bounded = if norm > bound {
                    unbounded * (bound / norm)
                } else {
                    unbounded
                };
                largest_change_n = largest_change_n.max((bounded - forces[k]).amax());
                forces[k] = bounded;
            }
            if largest_change_n < CONVERGED_N {
                break;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn contact(x: f64, y: f64, bound_n: f64, compliance: f64) -> GroundContact {
        GroundContact {
            from_com_m: Vector2::new(x, y),
            bound_n,
            longitudinal_compliance_per_kg: compliance,
        }
    }

    /// A point mass on one unbounded contact: the force stops it in one step exactly.
    #[test]
    fn unbounded_contact_stops_the_slip_in_one_step() {
        let mut solver = TractionSolver::new(
            vec![contact(0.0, 0.0, f64::INFINITY, 0.0)],
            0.5,
            1.0,
            0.01,
            4,
        );
        let mut forces = [Vector2::zeros()];
        solver.solve(&[Vector2::new(0.3, -0.1)], &mut forces);
        // m = 2 kg, dt = 0.01 s: F = -m u / dt, less the 1e-6 relative regularisation.
        let expected = Vector2::new(-60.0, 20.0) / (1.0 + COMPLIANCE_FRACTION);
        assert!((forces[0] - expected).norm() < 1e-9, "{}", forces[0]);
    }

    #[test]
    fn bounded_contact_slides_at_the_bound() {
        let mut solver = TractionSolver::new(vec![contact(0.0, 0.0, 2.0, 0.0)], 0.5, 1.0, 0.01, 4);
        let mut forces = [Vector2::zeros()];
        solver.solve(&[Vector2::new(0.3, 0.4)], &mut forces);
        assert!(
            (forces[0] - Vector2::new(-1.2, -1.6)).norm() < 1e-12,
            "{}",
            forces[0]
        );
    }

    /// The Burger's layout: two wheels and a caster, in sticking and sliding cases (a moving
    /// robot's caster slides while the wheels stick; hard braking; wheels spinning sideways).
    /// Every contact must satisfy its friction law exactly: it sticks (zero slip) inside its
    /// bound, or slides at its bound with the force opposing the slip. That is the optimality
    /// condition of the strictly convex regularised problem, so it pins the unique solution.
    #[test]
    fn active_set_satisfies_the_friction_law() {
        let wheel = 0.1625;
        let contacts = vec![
            contact(0.004, 0.08, 2.6, wheel),
            contact(0.004, -0.08, 2.6, wheel),
            contact(-0.077, 0.0, 0.16, 0.0),
        ];
        let cases = [
            [
                Vector2::new(-0.01, 0.0),
                Vector2::new(-0.01, 0.0),
                Vector2::new(0.2, 0.0),
            ],
            [
                Vector2::new(0.05, 0.01),
                Vector2::new(-0.02, 0.0),
                Vector2::new(0.1, -0.15),
            ],
            [
                Vector2::new(-0.3, 0.0),
                Vector2::new(0.3, 0.0),
                Vector2::new(0.0, 0.02),
            ],
            [
                Vector2::new(1e-4, 0.0),
                Vector2::new(1e-4, 0.0),
                Vector2::new(1e-4, 0.0),
            ],
            [
                Vector2::new(0.2, 0.0),
                Vector2::new(0.2, 0.0),
                Vector2::new(0.2, 0.0),
            ],
        ];
        for free in cases {
            let mut exact = TractionSolver::new(contacts.clone(), 1.0, 370.0, 0.005, 4);
            let mut forces = [Vector2::zeros(); 3];
            assert!(
                exact.solve_active_set(&free, &mut forces),
                "case {free:?} did not settle"
            );
            for k in 0..3 {
                let bound = contacts[k].bound_n;
                assert!(forces[k].norm() <= bound * (1.0 + 1e-12));
                let u = exact.slip_after(k, &free, &forces);
                let sticks = u.norm() < 1e-9;
                let slides_opposed = (forces[k].norm() - bound).abs() < 1e-9
                    && (forces[k] / bound + u / u.norm()).norm() < 1e-6;
                assert!(
                    sticks || slides_opposed,
                    "case {free:?} contact {k}: slip {u}, force {}",
                    forces[k]
                );
            }
        }
    }
}
