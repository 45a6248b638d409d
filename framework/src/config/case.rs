//! The case file: the framework's own sections, parsed with unknown keys rejected.
//! Plugin sections (`[contact]`, `[fluid]`, `[drag]`, `[scenario]`) are kept as tables
//! and parsed by the plugin chosen in them.

use std::collections::BTreeMap;

use serde::Deserialize;

use crate::model::{CircleSide, InertiaModel};

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    pub case: CaseSection,
    #[serde(default)]
    pub contact: Option<toml::Table>,
    #[serde(default)]
    pub fluid: Option<toml::Table>,
    #[serde(default)]
    pub drag: Option<toml::Table>,
    /// Coulomb μ per material pair, keyed `"a/b"`.
    #[serde(default)]
    pub friction: BTreeMap<String, f64>,
    #[serde(default)]
    pub walls: Vec<WallEntry>,
    #[serde(default)]
    pub grains: Vec<GrainEntry>,
    #[serde(default)]
    pub generate: Vec<GenerateEntry>,
    #[serde(default)]
    pub scenario: Option<toml::Table>,
}

/// `[case]`: what every run has.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseSection {
    pub name: String,
    /// Simulated seconds.
    pub end_time: f64,
    /// Largest time step (s); the step adapts below it.
    pub dt_max: f64,
    /// The fluid's time step (s), when a fluid is on: the grains take as many sub-steps
    /// of at most `dt_max` as they need within it, the fluid's force held over them.
    /// Default: `dt_max`. Must be at least `dt_max`.
    #[serde(default)]
    pub fluid_dt: Option<f64>,
    /// Simulated seconds between rows of `series.csv` and VTK frames.
    pub output_every: f64,
    /// Default: `sphere` (I = 2/5 m r², as the seed and MigFlow).
    #[serde(default = "default_inertia")]
    pub inertia: InertiaModel,
    /// A grain leaving it is counted lost. Default: the scenario's, else required.
    #[serde(default)]
    pub domain: Option<DomainEntry>,
    /// Default: [0, −9.81] m/s².
    #[serde(default = "default_gravity")]
    pub gravity: [f64; 2],
    /// Contacts are detected when surfaces are closer than this (m). The step adapts
    /// so that no grain moves more than half of it. Default: the smallest radius.
    #[serde(default)]
    pub alert_distance: Option<f64>,
    /// Bound the grains' displacements per step relative to one another and to the
    /// walls (their spread about a common velocity) instead of in the lab frame: a
    /// cloud that translates as a whole then takes steps by its internal motion. No
    /// pair is missed either way (`step::stable_dt`). Default: false.
    #[serde(default)]
    pub relative_displacement: bool,
    /// Times a step is retried with half the dt before the run stops. Default: 4.
    #[serde(default = "default_retries")]
    pub max_step_retries: u32,
    /// After a step whose contact solve converged only at a smaller dt, the next steps
    /// start from that dt, grown by this factor (> 1) per step, instead of retrying
    /// from the full dt each time. Default: none (off: the dt returns to its limit at
    /// once, and steady scenes keep their regular steps).
    #[serde(default)]
    pub retry_dt_growth: Option<f64>,
    /// Write ParaView frames. Default: true.
    #[serde(default = "default_true")]
    pub vtk: bool,
    /// Write `steps.csv`: one row per accepted step with its dt, contacts, iterations
    /// and residual. Default: false.
    #[serde(default)]
    pub step_log: bool,
    /// Simulated seconds between checkpoints (`checkpoint.bin`, taken at the first output
    /// time at least this long after the last). Default: none (off).
    #[serde(default)]
    pub checkpoint_every: Option<f64>,
}

fn default_inertia() -> InertiaModel {
    InertiaModel::Sphere
}
fn default_gravity() -> [f64; 2] {
    [0.0, -9.81]
}
fn default_retries() -> u32 {
    4
}
fn default_true() -> bool {
    true
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DomainEntry {
    pub min: [f64; 2],
    pub max: [f64; 2],
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq)]
#[serde(rename_all = "lowercase")]
pub enum WallKind {
    Segment,
    Circle,
}

/// `[[walls]]`: a segment (`from`, `to`) or a circle (`centre`, `radius`, `side`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallEntry {
    pub name: String,
    pub kind: WallKind,
    pub material: String,
    pub from: Option<[f64; 2]>,
    pub to: Option<[f64; 2]>,
    pub centre: Option<[f64; 2]>,
    pub radius: Option<f64>,
    pub side: Option<CircleSide>,
    /// Translation velocity (m/s). Default: at rest.
    pub velocity: Option<[f64; 2]>,
    /// Rotation rate (rad/s, counter-clockwise) about `pivot` or the circle's centre.
    pub angular_velocity: Option<f64>,
    pub pivot: Option<[f64; 2]>,
}

/// `[[grains]]`: one explicit grain.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GrainEntry {
    pub position: [f64; 2],
    pub radius: f64,
    pub density: f64,
    pub material: String,
    #[serde(default)]
    pub velocity: [f64; 2],
    #[serde(default)]
    pub omega: f64,
    /// A fixed grain never moves (infinite mass). Default: false.
    #[serde(default)]
    pub fixed: bool,
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq)]
#[serde(rename_all = "lowercase")]
pub enum Packing {
    /// Hexagonal lattice, spacing 2 r_max (1 + `gap`), filled from the bottom row up,
    /// each site moved at random by at most half the clearance.
    Lattice,
    /// Random sequential addition, deterministic for a given seed.
    Random,
}

/// `[[generate]]`: many grains in the box [`min`, `max`].
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GenerateEntry {
    pub packing: Packing,
    pub min: [f64; 2],
    pub max: [f64; 2],
    /// Number of grains. Default: as many as the region holds (lattice only).
    pub count: Option<usize>,
    pub radius_mean: f64,
    /// Standard deviation of the radius (normal law truncated at ±3σ). Default: 0.
    #[serde(default)]
    pub radius_std: f64,
    /// Seed of the radius and position draws. Default: 0.
    #[serde(default)]
    pub seed: u64,
    /// Relative clearance between lattice neighbours. Default: 0.01.
    #[serde(default = "default_gap")]
    pub gap: f64,
    pub density: f64,
    pub material: String,
    #[serde(default)]
    pub velocity: [f64; 2],
}

fn default_gap() -> f64 {
    0.01
}
