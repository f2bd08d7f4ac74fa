//! Per-iteration statistics of iterative planners and the two convergence iterations the
//! project reports (the paper does not define the term).

use crate::{Convergence, IterationStats};

/// The statistics of iteration `k` from the lengths (cells) of its successful ants.
pub fn iteration_stats(
    k: usize,
    lengths_cells: &[f64],
    ants: usize,
    best_so_far_cells: Option<f64>,
    resolution_m: f64,
) -> IterationStats {
    let m = |x: f64| x * resolution_m;
    let (mut lo, mut hi, mut sum) = (f64::INFINITY, f64::NEG_INFINITY, 0.0);
    for &l in lengths_cells {
        lo = lo.min(l);
        hi = hi.max(l);
        sum += l;
    }
    let any = !lengths_cells.is_empty();
    IterationStats {
        iteration: k,
        best_length_m: any.then(|| m(lo)),
        mean_length_m: any.then(|| m(sum / lengths_cells.len() as f64)),
        worst_length_m: any.then(|| m(hi)),
        best_so_far_length_m: best_so_far_cells.map(m),
        success_rate: lengths_cells.len() as f64 / ants as f64,
    }
}

/// Both convergence iterations (1-based) from the iteration-best and best-so-far values of the
/// ranking key (length, or R under Sec. 4.6), one entry per iteration:
/// - `best_so_far_reached`: the first iteration whose best-so-far equals the final value;
/// - `iteration_best_settled`: the iteration from which the iteration-best equals the final
///   value in every remaining iteration (`None` when the last iteration's best is not it).
pub fn convergence(iteration_best: &[Option<f64>], best_so_far: &[Option<f64>]) -> Convergence {
    let Some(final_value) = best_so_far.last().copied().flatten() else {
        return Convergence::default();
    };
    let best_so_far_reached = best_so_far
        .iter()
        .position(|&b| b == Some(final_value))
        .map(|i| i + 1);
    let tail = iteration_best
        .iter()
        .rev()
        .take_while(|&&b| b == Some(final_value))
        .count();
    let iteration_best_settled = (tail > 0).then(|| iteration_best.len() - tail + 1);
    Convergence {
        best_so_far_reached,
        iteration_best_settled,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn convergence_iterations_follow_both_definitions() {
        let ib = [
            Some(40.0),
            Some(35.0),
            Some(33.0),
            Some(34.0),
            Some(33.0),
            Some(33.0),
        ];
        let bsf = [
            Some(40.0),
            Some(35.0),
            Some(33.0),
            Some(33.0),
            Some(33.0),
            Some(33.0),
        ];
        let c = convergence(&ib, &bsf);
        assert_eq!(c.best_so_far_reached, Some(3));
        assert_eq!(c.iteration_best_settled, Some(5));
        // The last iteration-best is worse than the best so far: never settled.
        let ib2 = [Some(33.0), Some(34.0)];
        let bsf2 = [Some(33.0), Some(33.0)];
        let c2 = convergence(&ib2, &bsf2);
        assert_eq!(c2.best_so_far_reached, Some(1));
        assert_eq!(c2.iteration_best_settled, None);
        // No success at all.
        assert_eq!(convergence(&[None], &[None]), Convergence::default());
    }

    #[test]
    fn iteration_stats_scale_by_the_resolution() {
        let s = iteration_stats(3, &[2.0, 4.0, 3.0], 4, Some(2.0), 0.5);
        assert_eq!(s.iteration, 3);
        assert_eq!(s.best_length_m, Some(1.0));
        assert_eq!(s.mean_length_m, Some(1.5));
        assert_eq!(s.worst_length_m, Some(2.0));
        assert_eq!(s.best_so_far_length_m, Some(1.0));
        assert_eq!(s.success_rate, 0.75);
        let none = iteration_stats(1, &[], 5, None, 1.0);
        assert_eq!(none.best_length_m, None);
        assert_eq!(none.success_rate, 0.0);
    }
}
