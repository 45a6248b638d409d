//! The shipped `cases/obstacle_channel.toml` at full size (9500 grains, 0.3 × 1.4 m, the
//! fluid on the flow zone), immersed and dry (the same file less its `[fluid]` and
//! `[drag]` tables), against MigFlow 1.4's `2d_drag` at its own size, side by side:
//! `benches/migflow/obstacle_channel.py` meshes 2d_drag's geometry with the gmsh API and
//! runs its loop, with and without its fluid. Each run spins up for `SABLIER_BENCH_SPINUP`
//! simulated seconds (default 0.1) and is timed over the next `SABLIER_BENCH_WINDOW`
//! (default 0.2). `SABLIER_MIGFLOW_PYTHON` names a Python with `migflow==1.4` and gmsh;
//! unset, the MigFlow rows are left out.
//!
//! Writes `benches/results/obstacle_channel.csv` (per code and variant: grains, fluid
//! nodes, the window, its wall time, wall time per simulated second, steps, the mean
//! drag over the window, and the wall time over Sablier's) and `obstacle_channel.png`.

mod common;

use std::path::Path;
use std::process::Command;
use std::time::Instant;

use common::{PlotResult, Series, Table, cell, text};
use sablier::plot::{Bar, bar_chart};

struct Row {
    code: String,
    variant: &'static str,
    grains: usize,
    nodes: usize,
    window: f64,
    wall_time: f64,
    steps: u64,
    mean_drag: f64,
    /// "completed", or why the run stopped (the window then ends at its last output).
    status: String,
}

const HEADER: [&str; 12] = [
    "code",
    "variant",
    "grains",
    "fluid_nodes",
    "window_s",
    "wall_time_s",
    "wall_per_simulated_s",
    "steps",
    "mean_drag_n_per_m",
    "spin_up_s",
    "wall_over_sablier",
    "status",
];

fn main() {
    let spin_up: f64 = common::env_number("SABLIER_BENCH_SPINUP", 0.1);
    let window: f64 = common::env_number("SABLIER_BENCH_WINDOW", 0.2);
    let python = std::env::var("SABLIER_MIGFLOW_PYTHON").unwrap_or_default();
    let mut rows = Vec::new();
    for variant in ["immersed", "dry"] {
        rows.push(run_sablier(variant, spin_up, window));
        match python.trim().is_empty() {
            true => println!("SABLIER_MIGFLOW_PYTHON unset: MigFlow not run"),
            false => rows.push(run_migflow(&python, variant, spin_up, window)),
        }
    }
    let table = table(&rows, spin_up);
    table.print();
    let results = common::results_dir();
    let csv = table.write_csv(&results.join("obstacle_channel.csv"));
    let png = results.join("obstacle_channel.png");
    plot(&rows, &png).expect("obstacle_channel.png is written");
    println!("wrote {} and {}", csv.display(), png.display());
}

/// The shipped case's text without its `[fluid…]` and `[drag]` tables.
fn dry_text(text: &str) -> String {
    let mut keep = true;
    let mut out = String::new();
    for line in text.lines() {
        if line.starts_with('[') {
            keep = !(line.starts_with("[fluid") || line.starts_with("[drag"));
        }
        if keep {
            out += line;
            out.push('\n');
        }
    }
    out
}

fn run_sablier(variant: &'static str, spin_up: f64, window: f64) -> Row {
    let out = common::scratch(&format!("obstacle_channel_{variant}"));
    let mut case = common::case("obstacle_channel.toml");
    if variant == "dry" {
        let text = std::fs::read_to_string(&case).expect("the shipped case");
        std::fs::create_dir_all(&out).unwrap();
        case = out.with_extension("toml");
        std::fs::write(&case, dry_text(&text)).unwrap();
    }
    let mut overrides = vec![
        format!("case.end_time={}", spin_up + window),
        "case.vtk=false".into(),
    ];
    overrides.extend(common::extra_overrides());
    let (_, mut sim) = sablier::load_case(&case, &overrides).expect("the case loads");
    let nodes = sim
        .fluid
        .as_ref()
        .and_then(|f| f.frame())
        .map_or(0, |f| f.nodes.len());
    // (wall clock, simulated time, steps) at the end of the spin-up and at the last output.
    let (mut mark, mut last) = (None, None);
    let result = sablier::framework::run::run(&mut sim, &out, &case, &mut |p| {
        let now = (Instant::now(), p.time, p.steps);
        if mark.is_none() && p.time >= spin_up * (1.0 - 1e-9) {
            mark = Some(now);
        }
        last = Some(now);
    });
    let status = match result {
        Ok(s) if s.status == "completed" => "completed".into(),
        Ok(s) => s.error.unwrap_or(s.status),
        Err(e) => format!("stopped: {e}"),
    };
    // A run stopped before the window's start times nothing (NaN).
    let (end, t1, end_steps) = last.expect("an output");
    let (start, t0, steps) = mark.unwrap_or((end, f64::NAN, end_steps));
    let wall_time = match t0.is_nan() {
        true => f64::NAN,
        false => (end - start).as_secs_f64(),
    };
    let series = Series::read(&out.join("series.csv"));
    let drag = series.since(spin_up * (1.0 + 1e-9)).numbers("channel.drag");
    println!(
        "sablier {variant}: {wall_time:.1} s wall over {:.3} s ({status})",
        t1 - t0
    );
    Row {
        code: "sablier".into(),
        variant,
        grains: sim.state.grains.len(),
        nodes,
        window: t1 - t0,
        wall_time,
        steps: end_steps - steps,
        mean_drag: common::mean(&drag),
        status: status.replace(',', ";"),
    }
}

fn run_migflow(python: &str, variant: &'static str, spin_up: f64, window: f64) -> Row {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/migflow/obstacle_channel.py");
    let out = common::scratch(&format!("obstacle_channel_migflow_{variant}"));
    let csv = out.with_extension("csv");
    let mut command = Command::new(python);
    command.arg(&script).arg(&out).arg(&csv);
    command.args([spin_up.to_string(), window.to_string()]);
    if variant == "dry" {
        command.arg("dry");
    }
    let status = command.status().unwrap_or_else(|e| panic!("{python}: {e}"));
    assert!(status.success(), "{} failed: {status}", script.display());
    let text = std::fs::read_to_string(&csv).expect("the MigFlow script's CSV");
    let f: Vec<String> = text
        .lines()
        .nth(1)
        .expect("a row")
        .split(',')
        .map(String::from)
        .collect();
    let number = |k: usize| -> f64 { f[k].parse().expect("a number") };
    println!(
        "{} {variant}: {:.1} s wall over {window} s",
        f[0],
        number(2)
    );
    Row {
        code: f[0].replace("-dry", ""),
        variant,
        grains: number(1) as usize,
        nodes: number(5) as usize,
        window: number(3),
        wall_time: number(2),
        steps: number(4) as u64,
        mean_drag: number(6),
        status: "completed".into(),
    }
}

fn table(rows: &[Row], spin_up: f64) -> Table {
    let mut table = Table::new(&HEADER);
    for r in rows {
        let sablier = rows
            .iter()
            .find(|s| s.code == "sablier" && s.variant == r.variant)
            .map_or(f64::NAN, |s| s.wall_time / s.window);
        table.push(vec![
            r.code.clone(),
            r.variant.into(),
            text(r.grains),
            text(r.nodes),
            cell(r.window, 3),
            cell(r.wall_time, 4),
            cell(r.wall_time / r.window, 4),
            text(r.steps),
            cell(r.mean_drag, 4),
            cell(spin_up, 3),
            cell(r.wall_time / r.window / sablier, 3),
            r.status.clone(),
        ]);
    }
    table
}

/// Wall time per simulated second, one bar per code and variant.
fn plot(rows: &[Row], path: &Path) -> PlotResult {
    let bars: Vec<Bar> = rows
        .iter()
        .map(|r| {
            let per = r.wall_time / r.window;
            Bar {
                label: format!("{} {}", r.code, r.variant),
                height: per,
                ours: r.code == "sablier",
                note: format!("{per:.0} s/s"),
            }
        })
        .collect();
    let caption = "Obstacle channel at full size: wall time per simulated second";
    bar_chart(path, caption, "wall time per simulated second (s)", &bars)
}
