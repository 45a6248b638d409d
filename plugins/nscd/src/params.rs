//! `[contact]` parameters of the NSCD solver.

use serde::Deserialize;

/// Parameters as written in the case file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NscdParams {
    /// Convergence tolerance, a length (m), as MigFlow's: a contact is solved again while
    /// its last update changed the relative displacement over the step by more than this.
    /// Default: 1e-4 × the smallest grain radius.
    #[serde(default)]
    pub tolerance: Option<f64>,
    /// Iteration cap, in equivalent sweeps over all contacts: a solve stops unconverged
    /// after this many times as many contact updates as it has contacts. Default: 2000.
    #[serde(default = "default_max_iterations")]
    pub max_iterations: u32,
    /// Relaxation ω ∈ (0, 1] of the tangential impulse update, p_t ← p_t + ω (p̂_t − p_t).
    /// Default: 1 (none).
    #[serde(default = "default_relaxation")]
    pub relaxation: f64,
    /// Start each solve from the last accepted step's impulses, scaled by the dt ratio.
    /// Default: true.
    #[serde(default = "default_warm_start")]
    pub warm_start: bool,
    /// When a solve has converged. Default: `verified`.
    #[serde(default)]
    pub convergence: Convergence,
    /// When Gauss–Seidel's impulses are handed to the exact active-set solve.
    /// Default: `auto`.
    #[serde(default)]
    pub polish: Polish,
    /// Sweeps between two active-set solves of a step that has not converged.
    /// Default: 50.
    #[serde(default = "default_polish_interval")]
    pub polish_interval: u32,
    /// A contact that starts the solve without impulse and whose gap at the end of the
    /// step, at the velocities the solve starts from, exceeds this length (m) stays out
    /// of the sweeps: it is checked when the worklist empties and taken in if it would
    /// then close by more than the tolerance. `inf`: every contact is swept. Default:
    /// `FAR_GAP_TOLERANCES` tolerances.
    #[serde(default)]
    pub far_gap: Option<f64>,
    /// The order of the sweeps over the listed contacts. Default: `forward`.
    #[serde(default)]
    pub sweeps: Sweeps,
    /// Finish a quiet step that Gauss–Seidel has converged, and whose active-set polish
    /// fails, with the globalised semismooth Newton solve (`newton.rs`): a resting
    /// hyperstatic bed then rests exactly (`tests/settled_bed_rest.rs`); without it such
    /// a bed jiggles at about tolerance / dt. Default: true.
    #[serde(default = "default_newton")]
    pub newton: bool,
}

/// The order in which the sweeps visit the listed contacts (by cell, bottom row first).
#[derive(Clone, Copy, Debug, Default, PartialEq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Sweeps {
    /// Every sweep bottom row first: a floor's reaction climbs a pile in one sweep. It
    /// took 15–50 % fewer updates than `symmetric` on most scenes of the test suite.
    #[default]
    Forward,
    /// Alternately bottom row first and top row first (symmetric Gauss–Seidel): a
    /// weight also goes down in one sweep. Faster on tall thin chains (a column of 100
    /// grains: 1.4 M updates over 0.3 s with the verified criterion, 27 M forward).
    Symmetric,
}

/// When the active-set solve (`polish.rs`) is tried.
#[derive(Clone, Copy, Debug, Default, PartialEq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Polish {
    /// Never: Gauss–Seidel alone (the seed's algorithm).
    Off,
    /// Every `polish_interval` sweeps of a step that has not converged; accepted when
    /// the verified residual is below the tolerance.
    Stalled,
    /// As `stalled`, and also once Gauss–Seidel has converged, so that every step whose
    /// active set Gauss–Seidel found is solved to round-off.
    Always,
    /// Once a solve has spent its cap, before it is given up; and once
    /// Gauss–Seidel has converged on a quiet step, where no grain moves by more than
    /// `QUIET_DISPLACEMENT` tolerances: a pile or a column at rest is then solved
    /// exactly, and the next steps, warm-started from the exact impulses, converge in a
    /// sweep. A flowing bed pays for no factorisation.
    #[default]
    Auto,
}

/// A step is quiet when no grain moves (or turns its rim) by more than this many
/// tolerances over it.
pub const QUIET_DISPLACEMENT: f64 = 100.0;

fn default_polish_interval() -> u32 {
    50
}

/// When the worklist stops.
#[derive(Clone, Copy, Debug, Default, PartialEq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Convergence {
    /// The worklist is empty and, at the final velocities, no contact's local solve
    /// would correct more than the tolerance (so no overlap grows beyond it).
    #[default]
    Verified,
    /// The worklist is empty: the last update of every contact corrected less than the
    /// tolerance (MigFlow's criterion). The residual reported is still the verified one.
    Local,
}

fn default_max_iterations() -> u32 {
    2000
}

fn default_warm_start() -> bool {
    true
}

fn default_newton() -> bool {
    true
}

fn default_relaxation() -> f64 {
    1.0
}

/// Parameters resolved against the scene.
#[derive(Clone, Copy, Debug)]
pub struct NscdSettings {
    pub tolerance: f64,
    pub max_iterations: u32,
    pub relaxation: f64,
    pub warm_start: bool,
    pub convergence: Convergence,
    pub polish: Polish,
    pub polish_interval: u32,
    pub far_gap: f64,
    pub sweeps: Sweeps,
    pub newton: bool,
}

/// Default `far_gap`, in tolerances: 10 to 300 took 20–50 % fewer updates than `inf` on
/// every stress scene and on the 2d_mill, within 10 % of each other; the open contacts
/// that a dense bed keeps within the alert distance are then left out of the sweeps.
pub const FAR_GAP_TOLERANCES: f64 = 30.0;

/// Default tolerance as a fraction of the smallest radius.
pub const DEFAULT_TOLERANCE_FRACTION: f64 = 1e-4;
