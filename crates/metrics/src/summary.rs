//! Aggregation of repeated runs of one planner into the paper's table columns (Tables 4, 6, 7,
//! 9, 11): optimal (best), mean and standard deviation of the path length; best, mean and
//! standard deviation of the convergence iteration; turns of the best path; plus success rate,
//! hits of a known optimum and the median compute time. `antnav plan`, the benchmarks and the
//! suites' reports all aggregate through [`RunSummary::from_samples`]; compute time is always
//! the median (robust to the odd slow run of a loaded machine).
//!
//! Standard deviations are sample deviations (divisor n − 1, MATLAB's `std`, which the paper's
//! figures were most likely computed with); one value gives 0. Compute times are measured by
//! the caller (this crate reads no clock) and passed in.

use serde::{Deserialize, Serialize};

use antnav_plan::{Convergence, PlanError, PlanOutcome};

/// Relative tolerance for counting a length as a hit of the optimum.
pub const OPTIMUM_TOLERANCE: f64 = 1e-6;

/// Best, mean and sample standard deviation of a set of values.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Spread {
    /// The smallest value.
    pub best: f64,
    /// The mean.
    pub mean: f64,
    /// Sample standard deviation (n − 1; 0 for one value).
    pub std: f64,
    /// How many values.
    pub count: usize,
}

impl Spread {
    /// The spread of `values`, `None` when empty.
    pub fn of(values: &[f64]) -> Option<Self> {
        if values.is_empty() {
            return None;
        }
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let best = values.iter().copied().fold(f64::INFINITY, f64::min);
        let std = if values.len() > 1 {
            (values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0)).sqrt()
        } else {
            0.0
        };
        Some(Self {
            best,
            mean,
            std,
            count: values.len(),
        })
    }
}

/// The summary of repeated runs of one planner on one request.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// The planner's name.
    pub planner: String,
    /// Runs made.
    pub runs: usize,
    /// Runs that returned a path.
    pub successes: usize,
    /// `successes / runs`.
    pub success_rate: f64,
    /// Path length over the successful runs, m: `best` is the paper's "optimal path".
    pub length_m: Option<Spread>,
    /// The longest path of the successful runs, m.
    pub worst_length_m: Option<f64>,
    /// Convergence iteration over the runs that have one, by the first definition of
    /// `docs/paper-notes.md`: the first iteration at which the best-so-far length reaches its final
    /// value. This is the column the tables show.
    pub convergence_best_so_far: Option<Spread>,
    /// Convergence iteration by the second definition: the iteration from which the
    /// iteration-best stays at the final value (runs where it never settles are left out and
    /// counted in [`RunSummary::never_settled`]).
    pub convergence_settled: Option<Spread>,
    /// Successful runs whose iteration-best never settled ("–" in the paper's tables).
    pub never_settled: usize,
    /// Turns of the best path (the shortest; among equally short, the one with fewest turns).
    pub best_path_turns: Option<usize>,
    /// The optimum length given, m.
    pub optimum_m: Option<f64>,
    /// Runs whose length equals the optimum (relative tolerance [`OPTIMUM_TOLERANCE`]).
    pub optimum_hits: Option<usize>,
    /// Median compute time per run, s (all runs, failed ones included).
    pub median_compute_time_s: Option<f64>,
    /// Failed runs by error message, in order of first appearance.
    pub errors: Vec<(String, usize)>,
}

/// One run as the summary counts it: its path's length and turns, its convergence iterations
/// (iterative planners), its compute time, or its error.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RunSample {
    /// Path length, m (`None`: no path).
    pub length_m: Option<f64>,
    /// Turns of the path.
    pub turns: Option<usize>,
    /// Convergence iterations (`None` for exact searches and failed runs).
    pub convergence: Option<Convergence>,
    /// Compute time, s.
    pub compute_time_s: f64,
    /// Why there is no path.
    pub error: Option<String>,
}

impl RunSample {
    /// The sample of a planner's result and its compute time.
    pub fn of(result: &Result<PlanOutcome, PlanError>, compute_time_s: f64) -> Self {
        match result {
            Ok(o) => Self {
                length_m: Some(o.length_m),
                turns: Some(o.turns),
                convergence: o.stats.convergence,
                compute_time_s,
                error: None,
            },
            Err(e) => Self {
                compute_time_s,
                error: Some(e.to_string()),
                ..Self::default()
            },
        }
    }
}

impl RunSummary {
    /// Summarises `results` (each run's outcome and its compute time, s) of `planner`;
    /// `optimum_m` is the known optimal length (Dijkstra's, same diagonal rule), if any.
    pub fn from_outcomes(
        planner: &str,
        results: &[(Result<PlanOutcome, PlanError>, f64)],
        optimum_m: Option<f64>,
    ) -> Self {
        let samples: Vec<RunSample> = results.iter().map(|(r, t)| RunSample::of(r, *t)).collect();
        Self::from_samples(planner, &samples, optimum_m)
    }

    /// Summarises `samples` of `planner`: the one aggregation of the paper's table columns,
    /// for `antnav plan` and the suites' reports alike.
    pub fn from_samples(planner: &str, samples: &[RunSample], optimum_m: Option<f64>) -> Self {
        let mut lengths = Vec::new();
        let mut conv_first = Vec::new();
        let mut conv_settled = Vec::new();
        let mut never_settled = 0;
        let mut best: Option<(f64, usize)> = None;
        let mut errors: Vec<(String, usize)> = Vec::new();
        let mut hits = 0;
        for sample in samples {
            if let Some(length_m) = sample.length_m {
                lengths.push(length_m);
                if let Some(opt) = optimum_m
                    && (length_m - opt).abs() <= OPTIMUM_TOLERANCE * opt.abs().max(1.0)
                {
                    hits += 1;
                }
                if let Some(turns) = sample.turns
                    && best.is_none_or(|(l, t)| length_m < l || (length_m == l && turns < t))
                {
                    best = Some((length_m, turns));
                }
                if let Some(c) = sample.convergence {
                    if let Some(k) = c.best_so_far_reached {
                        conv_first.push(k as f64);
                    }
                    match c.iteration_best_settled {
                        Some(k) => conv_settled.push(k as f64),
                        None => never_settled += 1,
                    }
                }
            }
            if let Some(msg) = &sample.error {
                match errors.iter_mut().find(|(m, _)| m == msg) {
                    Some((_, n)) => *n += 1,
                    None => errors.push((msg.clone(), 1)),
                }
            }
        }
        let mut times: Vec<f64> = samples.iter().map(|s| s.compute_time_s).collect();
        times.sort_by(f64::total_cmp);
        let median = (!times.is_empty()).then(|| {
            let n = times.len();
            if n % 2 == 1 {
                times[n / 2]
            } else {
                0.5 * (times[n / 2 - 1] + times[n / 2])
            }
        });
        Self {
            planner: planner.to_string(),
            runs: samples.len(),
            successes: lengths.len(),
            success_rate: if samples.is_empty() {
                0.0
            } else {
                lengths.len() as f64 / samples.len() as f64
            },
            length_m: Spread::of(&lengths),
            worst_length_m: lengths.iter().copied().reduce(f64::max),
            convergence_best_so_far: Spread::of(&conv_first),
            convergence_settled: Spread::of(&conv_settled),
            never_settled,
            best_path_turns: best.map(|(_, t)| t),
            optimum_m,
            optimum_hits: optimum_m.map(|_| hits),
            median_compute_time_s: median,
            errors,
        }
    }

    /// The header of [`RunSummary::row`].
    pub fn header() -> String {
        format!(
            "{:<15} {:>8} {:>8} {:>7} | {:>4} {:>6} {:>5} | {:>4} {:>6} {:>5} | {:>5} {:>6} {:>5} {:>9}",
            "planner",
            "optimal",
            "mean",
            "std",
            "cv",
            "mean",
            "std",
            "set",
            "mean",
            "n/s",
            "turns",
            "succ",
            "hits",
            "median_s"
        )
    }

    /// One fixed-width text row: optimal, mean and std of length; best, mean and std of the
    /// convergence iteration (first definition), then best and mean of the second definition and
    /// the runs that never settled; turns of the best path; success rate; optimum hits; median
    /// compute time.
    pub fn row(&self) -> String {
        let f = |x: Option<f64>, p: usize| x.map_or("–".to_string(), |v| format!("{v:.p$}"));
        let l = self.length_m;
        let c = self.convergence_best_so_far;
        let s = self.convergence_settled;
        format!(
            "{:<15} {:>8} {:>8} {:>7} | {:>4} {:>6} {:>5} | {:>4} {:>6} {:>5} | {:>5} {:>5.0}% {:>5} {:>9}",
            self.planner,
            f(l.map(|x| x.best), 3),
            f(l.map(|x| x.mean), 3),
            f(l.map(|x| x.std), 3),
            f(c.map(|x| x.best), 0),
            f(c.map(|x| x.mean), 1),
            f(c.map(|x| x.std), 1),
            f(s.map(|x| x.best), 0),
            f(s.map(|x| x.mean), 1),
            self.never_settled,
            self.best_path_turns
                .map_or("–".to_string(), |t| t.to_string()),
            100.0 * self.success_rate,
            match (self.optimum_hits, self.runs) {
                (Some(h), n) => format!("{h}/{n}"),
                (None, _) => "–".to_string(),
            },
            f(self.median_compute_time_s, 4),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use antnav_grid::GridCoord;
    use antnav_plan::{Convergence, PlanStats};

    fn outcome(length_m: f64, turns: usize, first: usize, settled: Option<usize>) -> PlanOutcome {
        PlanOutcome {
            path: vec![GridCoord::new(0, 0)],
            length_m,
            turns,
            stats: PlanStats {
                convergence: Some(Convergence {
                    best_so_far_reached: Some(first),
                    iteration_best_settled: settled,
                }),
                ..PlanStats::default()
            },
        }
    }

    #[test]
    fn the_paper_columns_from_four_runs() {
        let results = vec![
            (Ok(outcome(30.0, 5, 10, Some(12))), 0.4),
            (Ok(outcome(30.0, 3, 20, None)), 0.1),
            (Ok(outcome(32.0, 2, 30, Some(40))), 0.3),
            (
                Err(antnav_plan::Stopped::NoAntSucceeded {
                    iterations: 100,
                    ants_failed: 5000,
                }
                .into()),
                0.2,
            ),
        ];
        let s = RunSummary::from_outcomes("ieaco", &results, Some(30.0));
        assert_eq!((s.runs, s.successes), (4, 3));
        assert_eq!(s.success_rate, 0.75);
        let l = s.length_m.unwrap();
        assert_eq!((l.best, l.count), (30.0, 3));
        assert!((l.mean - 92.0 / 3.0).abs() < 1e-12);
        // Sample std of 30, 30, 32: sqrt((4/9 + 4/9 + 16/9) / 2).
        assert!((l.std - (24.0f64 / 9.0 / 2.0).sqrt()).abs() < 1e-12);
        let c = s.convergence_best_so_far.unwrap();
        assert_eq!((c.best, c.mean, c.std), (10.0, 20.0, 10.0));
        let st = s.convergence_settled.unwrap();
        assert_eq!((st.best, st.mean, st.count), (12.0, 26.0, 2));
        assert_eq!(s.never_settled, 1);
        assert_eq!(s.best_path_turns, Some(3));
        assert_eq!(s.optimum_hits, Some(2));
        assert_eq!(s.median_compute_time_s, Some(0.25));
        assert_eq!(s.errors.len(), 1);
        assert_eq!(s.errors[0].1, 1);
        let json = serde_json::to_string(&s).unwrap();
        let back: RunSummary = serde_json::from_str(&json).unwrap();
        assert_eq!(
            (back.runs, back.optimum_hits, back.errors),
            (4, Some(2), s.errors.clone())
        );
        assert_eq!(back.length_m.map(|l| l.best), Some(30.0));
        assert!(s.row().starts_with("ieaco"));
        assert!(RunSummary::header().contains("optimal"));
    }

    #[test]
    fn no_runs_give_empty_columns() {
        let s = RunSummary::from_outcomes("aco", &[], None);
        assert_eq!(s.length_m, None);
        assert_eq!(s.optimum_hits, None);
        assert_eq!(s.median_compute_time_s, None);
        assert_eq!(s.success_rate, 0.0);
        assert!(s.row().contains('–'));
    }
}
