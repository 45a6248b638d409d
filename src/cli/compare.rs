//! `sablier compare`: one case run once per contact model, side by side.
//!
//! Per model, into `DIR/<model>/` (the usual outputs), and one row of the table:
//! - `wall_time_s`, `steps`, `grains_lost`: from the run's summary;
//! - `max_penetration_m`, `mean_penetration_m`: largest and mean of the `max_penetration`
//!   column of `series.csv` over the output rows after t = 0;
//! - `energy_drift`: (E_end − E_start) / max(|P_end − P_start|, K_start), where
//!   E = K + P is the grains' mechanical energy (K translational and rotational, P = −Σ m g·x)
//!   — the energy gained (> 0) or dissipated (< 0) as a fraction of the potential energy
//!   released (or of the initial kinetic energy when nothing falls). A rolling grain keeps
//!   it at 0; inelastic contacts make it negative; a positive value is energy created.
//!   Empty (`NaN`) where an energy source exists: a moving wall or a fluid;
//! - `oracle_error`: the largest |value| of the scenario's `error*` columns over the
//!   output rows after t = 0 (the inclined plane's `error_v`, relative to the analytic
//!   speed); empty (`NaN`) when the scenario has no oracle.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use crate::framework::output::Summary;

use crate::cli::{EXIT_INPUT, EXIT_RUN};
use crate::framework::{InputError, Simulation, Vec2};
use crate::load_case_with;
use sablier_framework::Registry;

/// One model's row.
#[derive(Clone, Debug)]
pub struct Row {
    pub model: String,
    /// `completed`, or `failed: <error>`.
    pub status: String,
    pub wall_time: f64,
    pub steps: u64,
    pub max_penetration: f64,
    pub mean_penetration: f64,
    pub energy_drift: f64,
    pub grains_lost: usize,
    pub oracle_error: f64,
}

/// Loads the case once per model (every model is checked before any runs), then runs
/// each into `out/<model>/`. Bad input (an unknown model, a bad override) is an
/// `InputError` and nothing runs.
pub fn compare(
    registry: &Registry,
    case: &Path,
    models: &[String],
    overrides: &[String],
    out: &Path,
) -> Result<Vec<Row>, InputError> {
    if models.is_empty() {
        return Err(InputError::new(
            "--contact: give at least one contact model",
        ));
    }
    let mut simulations = Vec::with_capacity(models.len());
    for model in models {
        let mut with_model = overrides.to_vec();
        with_model.push(format!("contact.solver=\"{model}\""));
        let (_, sim) = load_case_with(registry, case, &with_model)?;
        simulations.push(sim);
    }
    let mut rows = Vec::with_capacity(models.len());
    for (model, mut sim) in models.iter().zip(simulations) {
        let dir = out.join(model);
        let start = Energy::of(&sim);
        let energy_source = sim.fluid.is_some() || sim.state.walls.iter().any(moves);
        let result = crate::framework::run::run(&mut sim, &dir, case, &mut |_| {});
        let end = Energy::of(&sim);
        let summary: Option<Summary> = result.as_ref().ok().cloned();
        let status = match &result {
            Ok(_) => "completed".to_owned(),
            Err(e) => format!("failed: {e}"),
        };
        let series = Columns::read(&dir.join("series.csv"));
        let penetration = series.after_start("max_penetration");
        let energy_drift = match energy_source {
            true => f64::NAN,
            false => start.drift_to(&end),
        };
        rows.push(Row {
            model: model.clone(),
            status,
            wall_time: summary.as_ref().map_or(f64::NAN, |s| s.wall_time),
            steps: sim.state.steps,
            max_penetration: penetration.iter().copied().fold(0.0, f64::max),
            mean_penetration: penetration.iter().sum::<f64>() / penetration.len().max(1) as f64,
            energy_drift,
            grains_lost: sim.state.grains.lost_count(),
            oracle_error: series.oracle_error(),
        });
    }
    Ok(rows)
}

fn moves(wall: &crate::framework::model::Wall) -> bool {
    wall.motion.velocity != Vec2::zeros() || wall.motion.angular_velocity != 0.0
}

/// Kinetic and potential energy of the grains.
struct Energy {
    kinetic: f64,
    potential: f64,
}

impl Energy {
    fn of(sim: &Simulation) -> Energy {
        let grains = &sim.state.grains;
        let potential = (0..grains.len())
            .filter(|&i| grains.inv_mass[i] > 0.0)
            .map(|i| -grains.mass[i] * sim.state.gravity.dot(&grains.position[i]))
            .sum();
        Energy {
            kinetic: grains.kinetic_energy(),
            potential,
        }
    }

    fn drift_to(&self, end: &Energy) -> f64 {
        let change = (end.kinetic + end.potential) - (self.kinetic + self.potential);
        let scale = (end.potential - self.potential).abs().max(self.kinetic);
        if scale > 0.0 { change / scale } else { 0.0 }
    }
}

/// `series.csv` by column name.
struct Columns {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Columns {
    fn read(path: &Path) -> Columns {
        let text = std::fs::read_to_string(path).unwrap_or_default();
        let mut lines = text.lines();
        let header = lines
            .next()
            .map(|h| h.split(',').map(String::from).collect())
            .unwrap_or_default();
        let rows = lines
            .map(|l| l.split(',').map(String::from).collect())
            .collect();
        Columns { header, rows }
    }

    /// The numbers of column `k` in the rows after t = 0.
    fn numbers_after_start(&self, k: usize) -> Vec<f64> {
        self.rows
            .iter()
            .filter(|r| r.first().and_then(|t| t.parse::<f64>().ok()) > Some(0.0))
            .filter_map(|r| r.get(k).and_then(|v| v.parse().ok()))
            .collect()
    }

    fn after_start(&self, name: &str) -> Vec<f64> {
        match self.header.iter().position(|h| h == name) {
            Some(k) => self.numbers_after_start(k),
            None => Vec::new(),
        }
    }

    fn oracle_error(&self) -> f64 {
        let columns: Vec<usize> = (0..self.header.len())
            .filter(|&k| self.header[k].starts_with("error"))
            .collect();
        if columns.is_empty() {
            return f64::NAN;
        }
        columns
            .into_iter()
            .flat_map(|k| self.numbers_after_start(k))
            .map(f64::abs)
            .fold(0.0, f64::max)
    }
}

const HEADER: [&str; 9] = [
    "model",
    "status",
    "wall_time_s",
    "steps",
    "max_penetration_m",
    "mean_penetration_m",
    "energy_drift",
    "grains_lost",
    "oracle_error",
];

fn number(x: f64) -> String {
    if x.is_nan() {
        String::new()
    } else {
        format!("{x:.3e}")
    }
}

/// A row's cells in `HEADER` order, wall time through `time` and other reals through
/// `number`.
fn cells(row: &Row, time: fn(f64) -> String, number: fn(f64) -> String) -> [String; 9] {
    [
        row.model.clone(),
        row.status.clone(),
        time(row.wall_time),
        row.steps.to_string(),
        number(row.max_penetration),
        number(row.mean_penetration),
        number(row.energy_drift),
        row.grains_lost.to_string(),
        number(row.oracle_error),
    ]
}

/// The table as aligned text (empty cells read `—`).
pub fn table(rows: &[Row]) -> String {
    let body: Vec<[String; 9]> = rows
        .iter()
        .map(|row| cells(row, |t| format!("{t:.2}"), number))
        .collect();
    let width = |k: usize| {
        body.iter()
            .map(|c| c[k].chars().count().max(1))
            .chain([HEADER[k].len()])
            .max()
            .unwrap_or(0)
    };
    let widths: Vec<usize> = (0..HEADER.len()).map(width).collect();
    let mut text = String::new();
    let line = |text: &mut String, values: &[&str]| {
        for (k, value) in values.iter().enumerate() {
            let value = if value.is_empty() { "—" } else { value };
            let _ = write!(text, "{value:<w$}  ", w = widths[k]);
        }
        text.truncate(text.trim_end().len());
        text.push('\n');
    };
    line(&mut text, &HEADER);
    for row in &body {
        line(&mut text, &row.each_ref().map(String::as_str));
    }
    text
}

/// Writes the table as CSV (numbers at full precision, NaN as an empty cell).
pub fn write_csv(rows: &[Row], path: &Path) -> std::io::Result<()> {
    let full = |x: f64| {
        if x.is_nan() {
            String::new()
        } else {
            x.to_string()
        }
    };
    let mut text = HEADER.join(",") + "\n";
    for row in rows {
        let mut values = cells(row, full, full);
        values[1] = values[1].replace([',', '\n'], ";");
        text += &(values.join(",") + "\n");
    }
    std::fs::write(path, text)
}

/// Default output folder: `out/<case name>-compare`.
pub fn default_out(case: &Path) -> PathBuf {
    let stem = case.file_stem().unwrap_or_default().to_string_lossy();
    PathBuf::from("out").join(format!("{stem}-compare"))
}

/// The `compare` subcommand: runs, prints the table and writes `DIR/compare.csv`.
pub fn command(
    registry: &Registry,
    case: &Path,
    contact: &[String],
    out: Option<PathBuf>,
    overrides: &[String],
) -> ExitCode {
    let out = out.unwrap_or_else(|| default_out(case));
    let rows = match compare(registry, case, contact, overrides, &out) {
        Ok(rows) => rows,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(EXIT_INPUT);
        }
    };
    print!("{}", table(&rows));
    let csv = out.join("compare.csv");
    if let Err(e) = write_csv(&rows, &csv) {
        eprintln!("error: cannot write {}: {e}", csv.display());
        return ExitCode::from(EXIT_RUN);
    }
    println!("table written to {}", csv.display());
    match rows.iter().all(|r| r.status == "completed") {
        true => ExitCode::SUCCESS,
        false => ExitCode::from(EXIT_RUN),
    }
}
