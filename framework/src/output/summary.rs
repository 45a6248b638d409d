//! `summary.json`: what ran, how long each stage took, how the solver did, where it ended.

use serde::Serialize;
use std::collections::BTreeMap;

use super::OutputFolder;
use crate::RunError;
use crate::setup::PluginChoice;
use crate::step::StageTimes;

#[derive(Clone, Debug, Default, Serialize)]
pub struct SolverStatistics {
    pub mean_contacts: f64,
    pub max_contacts: usize,
    /// Mean iterations per step, in equivalent sweeps.
    pub mean_iterations: f64,
    pub max_iterations: f64,
    /// Single-contact updates of accepted steps.
    pub contact_updates: u64,
    /// Single-contact updates of attempts rejected and retried with a smaller dt.
    pub rejected_updates: u64,
    /// Largest final residual of any accepted step (m); absent for a solver that
    /// measures none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_residual: Option<f64>,
    /// The contact solver's tolerance (m); absent for a solver that has none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
    pub retried_steps: u64,
    /// Fluid steps taken (0 without a fluid); the grains sub-step within them.
    pub fluid_steps: u64,
    /// Fluid steps that failed, were restored and retried with dt / 2.
    pub fluid_retries: u64,
    /// The contact solver's own counts (`ContactSolver::counters`), by name; absent for
    /// a solver that keeps none.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub contact_counters: BTreeMap<String, u64>,
}

#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    pub case: String,
    pub case_file: String,
    pub plugins: PluginChoice,
    /// "completed", "failed" or "interrupted".
    pub status: String,
    pub error: Option<String>,
    pub steps: u64,
    pub simulated_time: f64,
    pub wall_time: f64,
    pub stage_time: StageTimes,
    pub grains: usize,
    pub grains_lost: usize,
    pub solver: SolverStatistics,
    /// FNV-1a hash of the final state's bits (`crate::fingerprint`), 16 hex digits: two
    /// runs with the same hash ended in the same state.
    pub state_hash: String,
    /// FNV-1a hash of the whole case after `--set` (`crate::checkpoint::text_hash`), 16
    /// hex digits: a sweep takes a completed point with this hash as done.
    pub case_hash: String,
    /// The last row of `series.csv` (numbers only).
    pub final_observables: BTreeMap<String, f64>,
}

impl Summary {
    /// Writes `summary.json` through a temporary file and a rename: it is whole or absent.
    pub fn write(&self, folder: &mut OutputFolder) -> Result<(), RunError> {
        let text = serde_json::to_string_pretty(self).expect("summary serialises");
        let path = folder.file("summary.json")?;
        let temporary = folder.file("summary.json.tmp")?;
        std::fs::write(&temporary, text + "\n").map_err(|e| RunError::io(&temporary, e))?;
        std::fs::rename(&temporary, &path).map_err(|e| RunError::io(&path, e))
    }
}
