//! The dropped block of `cases/stress/drop_block.toml` at full size (2000 grains,
//! r = 2.5 ± 0.25 mm, μ = 0.5, from 0.5 m into a closed 0.4 × 1 m box) at the solver's
//! defaults, for `SABLIER_BENCH_END` simulated seconds (default 1), and MigFlow 1.4 on
//! the same grains side by side: `benches/migflow/drop_block.py` reads this run's first
//! frame and steps it with `time_integration.iterate` (its default queue solver,
//! dt = 1 ms, the same tolerance). `SABLIER_MIGFLOW_PYTHON` names a Python with
//! `migflow==1.4` installed; unset, the MigFlow row is left out.
//!
//! Writes `benches/results/drop_block.csv` (one row per code: wall time, steps, retried
//! steps, accepted and rejected contact updates, equivalent sweeps per step, grains
//! lost, grains overlapping a wall beyond the tolerance, largest overlap) and
//! `drop_block.png` (wall time per code).

mod common;

use std::path::Path;
use std::process::Command;
use std::time::Instant;

use common::{PlotResult, Series, Table, cell, text};
use sablier::plot::{Bar, bar_chart};

/// One code's run of the block.
struct Row {
    code: String,
    grains: usize,
    wall_time: f64,
    simulated_time: f64,
    steps: u64,
    retried_steps: Option<u64>,
    accepted_updates: Option<u64>,
    rejected_updates: Option<u64>,
    sweeps_per_step: Option<f64>,
    grains_lost: usize,
    /// Grains overlapping a wall by more than the tolerance (MigFlow's script counts them).
    grains_into_walls: Option<usize>,
    max_overlap: f64,
    tolerance: f64,
}

const HEADER: [&str; 16] = [
    "code",
    "grains",
    "wall_time_s",
    "simulated_time_s",
    "steps",
    "retried_steps",
    "accepted_updates",
    "rejected_updates",
    "rejected_share",
    "sweeps_per_step",
    "grains_lost",
    "grains_into_walls",
    "max_overlap_m",
    "tolerance_m",
    "max_overlap_over_tolerance",
    "wall_time_over_sablier",
];

fn main() {
    let end_time: f64 = common::env_number("SABLIER_BENCH_END", 1.0);
    let out = common::scratch("drop_block");
    let mut rows = vec![run_sablier(end_time, &out)];
    match std::env::var("SABLIER_MIGFLOW_PYTHON") {
        Ok(python) if !python.trim().is_empty() => rows.push(run_migflow(&python, end_time, &out)),
        _ => println!("SABLIER_MIGFLOW_PYTHON unset: MigFlow not run"),
    }
    let table = table(&rows);
    table.print();
    let results = common::results_dir();
    let csv = table.write_csv(&results.join("drop_block.csv"));
    let png = results.join("drop_block.png");
    plot(&rows, &png).expect("drop_block.png is written");
    println!("wrote {} and {}", csv.display(), png.display());
}

fn run_sablier(end_time: f64, out: &Path) -> Row {
    let overrides = vec![format!("case.end_time={end_time}")];
    let start = Instant::now();
    let s = common::run_case(&common::case("stress/drop_block.toml"), &overrides, out);
    let wall_time = common::seconds_since(start);
    let series = Series::read(&out.join("series.csv"));
    let max_overlap = series
        .numbers("max_penetration")
        .into_iter()
        .fold(0.0, f64::max);
    println!("sablier: {wall_time:.1} s wall");
    Row {
        code: "sablier".into(),
        grains: s.grains,
        wall_time,
        simulated_time: s.simulated_time,
        steps: s.steps,
        retried_steps: Some(s.solver.retried_steps),
        accepted_updates: Some(s.solver.contact_updates),
        rejected_updates: Some(s.solver.rejected_updates),
        sweeps_per_step: Some(s.solver.mean_iterations),
        grains_lost: s.grains_lost,
        grains_into_walls: None,
        max_overlap,
        tolerance: s.solver.tolerance.expect("NSCD has a tolerance"),
    }
}

/// Runs the MigFlow script on the grains of Sablier's first frame and reads its row.
fn run_migflow(python: &str, end_time: f64, sablier_out: &Path) -> Row {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/migflow/drop_block.py");
    let csv = sablier_out.join("migflow.csv");
    let status = Command::new(python)
        .arg(&script)
        .arg(sablier_out)
        .arg(&csv)
        .arg(end_time.to_string())
        .status()
        .unwrap_or_else(|e| panic!("{python}: {e}"));
    assert!(status.success(), "{} failed: {status}", script.display());
    let text = std::fs::read_to_string(&csv).expect("the MigFlow script's CSV");
    let line = text.lines().nth(1).expect("a MigFlow row");
    let f: Vec<&str> = line.split(',').collect();
    let number = |k: usize| -> f64 { f[k].parse().expect("a number") };
    Row {
        code: f[0].into(),
        grains: number(1) as usize,
        wall_time: number(2),
        simulated_time: number(3),
        steps: number(4) as u64,
        retried_steps: None,
        accepted_updates: None,
        rejected_updates: None,
        sweeps_per_step: None,
        grains_lost: number(5) as usize,
        grains_into_walls: Some(number(6) as usize),
        max_overlap: number(7),
        tolerance: number(8),
    }
}

fn table(rows: &[Row]) -> Table {
    let mut table = Table::new(&HEADER);
    let sablier_wall = rows[0].wall_time;
    let optional = |v: Option<u64>| v.map_or(String::new(), text);
    for r in rows {
        let share = match (r.accepted_updates, r.rejected_updates) {
            (Some(a), Some(b)) => cell(b as f64 / (a + b).max(1) as f64, 3),
            _ => String::new(),
        };
        table.push(vec![
            r.code.clone(),
            text(r.grains),
            cell(r.wall_time, 4),
            cell(r.simulated_time, 4),
            text(r.steps),
            optional(r.retried_steps),
            optional(r.accepted_updates),
            optional(r.rejected_updates),
            share,
            r.sweeps_per_step.map_or(String::new(), |s| cell(s, 4)),
            text(r.grains_lost),
            r.grains_into_walls.map_or(String::new(), text),
            cell(r.max_overlap, 4),
            cell(r.tolerance, 4),
            cell(r.max_overlap / r.tolerance, 4),
            cell(r.wall_time / sablier_wall, 4),
        ]);
    }
    table
}

fn plot(rows: &[Row], path: &Path) -> PlotResult {
    let bars: Vec<Bar> = rows
        .iter()
        .enumerate()
        .map(|(k, r)| Bar {
            label: r.code.clone(),
            height: r.wall_time,
            ours: k == 0,
            note: format!(
                "{:.0} s, overlap {:.2} tol.",
                r.wall_time,
                r.max_overlap / r.tolerance
            ),
        })
        .collect();
    let caption = format!("Dropped block of {} grains: wall time", rows[0].grains);
    bar_chart(path, &caption, "wall time (s)", &bars)
}
