//! The colony as a [`Planner`]: a preset's name and its validated configuration, and the one
//! place that chooses between the plain colony and the coarse-to-fine one.

use antnav_plan::ParamError;
use antnav_plan::{PlanError, PlanObserver, PlanOutcome, PlanRequest, Planner};

use crate::config::{AcoConfig, PRESET_NAMES, VARIANT_NAMES};
use crate::{coarse, engine};

/// Every preset name, the Table 2 ladder and ours, then the variants.
fn known_presets() -> String {
    PRESET_NAMES
        .iter()
        .chain(VARIANT_NAMES)
        .copied()
        .collect::<Vec<_>>()
        .join(", ")
}

/// An ant-colony planner: a name (the preset's, for reports) and a validated configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct AcoPlanner {
    name: String,
    config: AcoConfig,
}

impl AcoPlanner {
    /// A planner called `name` running `config` (validated here).
    pub fn new(name: impl Into<String>, config: AcoConfig) -> Result<Self, PlanError> {
        config.validate()?;
        Ok(Self {
            name: name.into(),
            config,
        })
    }

    /// The preset called `name` (see [`PRESET_NAMES`](crate::PRESET_NAMES)) with `overrides` (`key=value` pairs, as
    /// [`AcoConfig::set`] spells them) applied.
    pub fn preset(name: &str, overrides: &[(String, String)]) -> Result<Self, PlanError> {
        let config = AcoConfig::preset(name).ok_or_else(|| ParamError {
            name: "planner",
            reason: format!("unknown ACO preset `{name}` (known: {})", known_presets()),
        })?;
        Self::new(name, config.with_overrides(overrides)?)
    }

    /// [`AcoPlanner::preset`] with the objective R (Eq. 31) scored with `objective`: the
    /// robot's energy constants, safety radius and weights, which presets that rank ants by R
    /// (`ieaco-r`) need. Overrides apply after it (`h-length=...` changes its weights).
    pub fn preset_for(
        name: &str,
        overrides: &[(String, String)],
        objective: &antnav_metrics::MetricsConfig,
    ) -> Result<Self, PlanError> {
        let mut config = AcoConfig::preset(name).ok_or_else(|| ParamError {
            name: "planner",
            reason: format!("unknown ACO preset `{name}` (known: {})", known_presets()),
        })?;
        config.objective = *objective;
        Self::new(name, config.with_overrides(overrides)?)
    }

    /// The configuration.
    pub fn config(&self) -> &AcoConfig {
        &self.config
    }
}

impl Planner for AcoPlanner {
    fn name(&self) -> &str {
        &self.name
    }

    /// Runs the colony (see the `engine` module). Rejects an invalid configuration and an
    /// invalid or unreachable request (`NoPath`) before any ant is released; fails with
    /// `NoAntSucceeded` when no ant reaches the goal in K iterations.
    fn plan(
        &self,
        request: &PlanRequest<'_>,
        seed: u64,
        observer: &mut dyn PlanObserver,
    ) -> Result<PlanOutcome, PlanError> {
        run(&self.config, request, seed, observer)
    }
}

/// The colony of `config` on `request`: the coarse-to-fine colony of the `coarse` option when
/// it acts on the map (it runs the plain colony on its lattice and, when that fails, on the
/// fine map), the plain colony of the `engine` module otherwise. The configuration is checked
/// first.
pub(crate) fn run(
    config: &AcoConfig,
    request: &PlanRequest<'_>,
    seed: u64,
    observer: &mut dyn PlanObserver,
) -> Result<PlanOutcome, PlanError> {
    config.validate()?;
    if config.coarse.acts_on(request.grid) {
        coarse::run(config, request, seed, observer)
    } else {
        engine::run(config, request, seed, observer)
    }
}
