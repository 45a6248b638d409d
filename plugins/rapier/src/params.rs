//! `[contact.rapier]` parameters. rapier's defaults are tuned for metre-sized bodies; these
//! defaults are the ones that keep millimetre grains from overlapping (docs/design.md).

use serde::Deserialize;

use sablier_framework::InputError;
use sablier_framework::check::{self, Interval};

/// Parameters as written in the case file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RapierParams {
    /// Solver substeps per step (rapier's `num_solver_iterations`). Default: 4 (rapier's).
    #[serde(default = "default_substeps")]
    pub substeps: usize,
    /// Projected Gauss–Seidel iterations per substep (`num_internal_pgs_iterations`).
    /// Default: 1 (rapier's).
    #[serde(default = "default_one")]
    pub iterations: usize,
    /// Unbiased (stabilisation) iterations per substep
    /// (`num_internal_stabilization_iterations`). Default: 1 (rapier's).
    #[serde(default = "default_one")]
    pub stabilization_iterations: usize,
    /// Natural frequency (Hz) of the soft contact constraint, for every contact (grain or
    /// wall). Default: 3000 (rapier's is 30, which lets millimetre grains overlap by 20 %).
    #[serde(default = "default_natural_frequency")]
    pub natural_frequency: f64,
    /// Damping ratio of the soft contact constraint. Default: 1 (critical).
    #[serde(default = "default_one_f64")]
    pub damping_ratio: f64,
    /// rapier's `length_unit` (m), which scales its internal tolerances. Default: the
    /// smallest grain radius.
    #[serde(default)]
    pub length_unit: Option<f64>,
    /// Largest speed at which an overlap is pushed out, in length units per second
    /// (`normalized_max_corrective_velocity`). Default: 100 (rapier's is 3).
    #[serde(default = "default_max_corrective_velocity")]
    pub normalized_max_corrective_velocity: f64,
    /// Distance (m) below which a pair gets a (speculative) contact. Default: the case's
    /// `alert_distance` (the smallest radius unless given), so that, like NSCD, every
    /// contact a step can close is in the solve: the adaptive step moves no grain more
    /// than half of it.
    #[serde(default)]
    pub prediction_distance: Option<f64>,
    /// Scale of last step's impulses applied at the start of a step. Default: 1 (rapier's).
    #[serde(default = "default_one_f64")]
    pub warmstart_coefficient: f64,
}

fn default_substeps() -> usize {
    4
}
fn default_one() -> usize {
    1
}
fn default_one_f64() -> f64 {
    1.0
}
fn default_natural_frequency() -> f64 {
    3000.0
}
fn default_max_corrective_velocity() -> f64 {
    100.0
}

/// Parameters resolved against the scene.
#[derive(Clone, Copy, Debug)]
pub struct RapierSettings {
    pub substeps: usize,
    pub iterations: usize,
    pub stabilization_iterations: usize,
    pub natural_frequency: f64,
    pub damping_ratio: f64,
    /// Length unit (m).
    pub length_unit: f64,
    pub normalized_max_corrective_velocity: f64,
    /// Prediction distance (m); `None`: the problem's alert distance.
    pub prediction_distance: Option<f64>,
    pub warmstart_coefficient: f64,
}

impl RapierParams {
    /// Checks every value; `section` is `contact.rapier`, for the error's key.
    pub fn resolve(&self, section: &str, min_radius: f64) -> Result<RapierSettings, InputError> {
        let key = |name: &str| format!("{section}.{name}");
        for (value, name) in [(self.substeps, "substeps"), (self.iterations, "iterations")] {
            check::at_least(&key(name), value, 1)?;
        }
        check::positive(&key("natural_frequency"), self.natural_frequency)?;
        check::non_negative(&key("damping_ratio"), self.damping_ratio)?;
        let length_unit = self.length_unit.unwrap_or(min_radius);
        check::positive(&key("length_unit"), length_unit)?;
        check::positive(
            &key("normalized_max_corrective_velocity"),
            self.normalized_max_corrective_velocity,
        )?;
        if let Some(d) = self.prediction_distance {
            check::positive(&key("prediction_distance"), d)?;
        }
        check::within(
            &key("warmstart_coefficient"),
            self.warmstart_coefficient,
            Interval::closed(0.0, 1.0),
        )?;
        Ok(RapierSettings {
            substeps: self.substeps,
            iterations: self.iterations,
            stabilization_iterations: self.stabilization_iterations,
            natural_frequency: self.natural_frequency,
            damping_ratio: self.damping_ratio,
            length_unit,
            normalized_max_corrective_velocity: self.normalized_max_corrective_velocity,
            prediction_distance: self.prediction_distance,
            warmstart_coefficient: self.warmstart_coefficient,
        })
    }
}
