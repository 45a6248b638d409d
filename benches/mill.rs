//! MigFlow's `2d_mill` drum (cases/mill_2d.toml: R = 0.5 m, r = 1 cm, μ = 0.8, Fr = 2.5,
//! tolerance 1e-4 r), run `SABLIER_BENCH_RUNS` times (default 3) for `SABLIER_BENCH_END`
//! simulated seconds (default 0.5). Extra overrides in `SABLIER_BENCH_SET`, separated by
//! ';', give a variant written beside the default one (`mill-<variant>.csv`).
//!
//! Writes `benches/results/mill.csv` (one row per run and a median row) and `mill.png`
//! (wall ms per simulated ms per run against MigFlow 1.4's 33.7 and the 10x goal 3.37).

mod common;

use std::path::Path;
use std::time::Instant;

use common::{PlotResult, Table, cell, median, text};
use plotters::prelude::*;

/// MigFlow 1.4 on the same drum: wall milliseconds per simulated millisecond.
const MIGFLOW_MS_PER_MS: f64 = 33.7;
/// The goal: ten times faster than MigFlow.
const GOAL_MS_PER_MS: f64 = MIGFLOW_MS_PER_MS / 10.0;

/// What one run measured.
struct MillRun {
    wall_time: f64,
    simulated_time: f64,
    steps: u64,
    mean_iterations: f64,
    contact_updates_per_second: f64,
    grains: usize,
    grains_lost: usize,
    retried_steps: u64,
}

impl MillRun {
    fn ms_per_ms(&self) -> f64 {
        self.wall_time / self.simulated_time
    }
}

fn main() {
    let runs: usize = common::env_number("SABLIER_BENCH_RUNS", 3);
    let end_time: f64 = common::env_number("SABLIER_BENCH_END", 0.5);
    let extra = common::extra_overrides();
    let variant = match extra.join(";") {
        v if v.is_empty() => "default".to_string(),
        v => v,
    };
    let mut overrides = vec![format!("case.end_time={end_time}"), "case.vtk=false".into()];
    overrides.extend(extra);
    println!("mill_2d: {runs} run(s) of {end_time} s simulated, overrides {overrides:?}");
    let measured: Vec<MillRun> = (0..runs).map(|k| run_once(k, &overrides)).collect();
    let table = table(&measured, &variant);
    table.print();
    let med = median_ms_per_ms(&measured);
    println!(
        "median {med:.3} ms wall per ms simulated = {:.3} x MigFlow 1.4's {MIGFLOW_MS_PER_MS} \
         (speed-up {:.3}; the 10x goal is {GOAL_MS_PER_MS:.2})",
        med / MIGFLOW_MS_PER_MS,
        MIGFLOW_MS_PER_MS / med
    );
    let stem = file_stem(&variant);
    let results = common::results_dir();
    let csv = table.write_csv(&results.join(format!("{stem}.csv")));
    let png = results.join(format!("{stem}.png"));
    plot(&measured, &variant, &png).expect("mill.png is written");
    println!("wrote {} and {}", csv.display(), png.display());
}

fn run_once(k: usize, overrides: &[String]) -> MillRun {
    let out = common::scratch(&format!("mill/run-{k}"));
    let start = Instant::now();
    let s = common::run_case(&common::case("mill_2d.toml"), overrides, &out);
    let wall_time = common::seconds_since(start);
    let run = MillRun {
        wall_time,
        simulated_time: s.simulated_time,
        steps: s.steps,
        mean_iterations: s.solver.mean_iterations,
        // Rejected attempts take contact time too: count their updates.
        contact_updates_per_second: (s.solver.contact_updates + s.solver.rejected_updates) as f64
            / s.stage_time.contact,
        grains: s.grains,
        grains_lost: s.grains_lost,
        retried_steps: s.solver.retried_steps,
    };
    println!(
        "run {}: {:.1} s wall, {:.3} ms/ms",
        k + 1,
        run.wall_time,
        run.ms_per_ms()
    );
    run
}

fn median_ms_per_ms(runs: &[MillRun]) -> f64 {
    median(&runs.iter().map(MillRun::ms_per_ms).collect::<Vec<_>>())
}

const HEADER: [&str; 13] = [
    "variant",
    "run",
    "wall_time_s",
    "simulated_time_s",
    "ms_per_ms",
    "speedup_vs_migflow",
    "steps",
    "mean_iterations",
    "contact_updates_per_s",
    "grains",
    "grains_lost",
    "retried_steps",
    "migflow_ms_per_ms",
];

fn table(runs: &[MillRun], variant: &str) -> Table {
    let mut table = Table::new(&HEADER);
    for (k, r) in runs.iter().enumerate() {
        table.push(row(variant, &text(k + 1), r));
    }
    let med = |f: fn(&MillRun) -> f64| median(&runs.iter().map(f).collect::<Vec<_>>());
    let median_run = MillRun {
        wall_time: med(|r| r.wall_time),
        simulated_time: med(|r| r.simulated_time),
        steps: med(|r| r.steps as f64).round() as u64,
        mean_iterations: med(|r| r.mean_iterations),
        contact_updates_per_second: med(|r| r.contact_updates_per_second),
        grains: med(|r| r.grains as f64).round() as usize,
        grains_lost: med(|r| r.grains_lost as f64).round() as usize,
        retried_steps: med(|r| r.retried_steps as f64).round() as u64,
    };
    let mut cells = row(variant, "median", &median_run);
    // The median of the ratios, not the ratio of the median wall and simulated times.
    cells[4] = cell(median_ms_per_ms(runs), 4);
    cells[5] = cell(MIGFLOW_MS_PER_MS / median_ms_per_ms(runs), 4);
    table.push(cells);
    table
}

fn row(variant: &str, label: &str, r: &MillRun) -> Vec<String> {
    vec![
        format!("\"{variant}\""),
        label.into(),
        cell(r.wall_time, 4),
        cell(r.simulated_time, 4),
        cell(r.ms_per_ms(), 4),
        cell(MIGFLOW_MS_PER_MS / r.ms_per_ms(), 4),
        text(r.steps),
        cell(r.mean_iterations, 4),
        cell(r.contact_updates_per_second, 4),
        text(r.grains),
        text(r.grains_lost),
        text(r.retried_steps),
        text(MIGFLOW_MS_PER_MS),
    ]
}

/// `mill`, or `mill-<variant>` with the overrides made file-name safe.
fn file_stem(variant: &str) -> String {
    if variant == "default" {
        return "mill".into();
    }
    let safe: String = variant
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    format!("mill-{safe}")
}

fn plot(runs: &[MillRun], variant: &str, path: &Path) -> PlotResult {
    common::register_font();
    let root = BitMapBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE)?;
    let values: Vec<f64> = runs.iter().map(MillRun::ms_per_ms).collect();
    let top = values.iter().cloned().fold(MIGFLOW_MS_PER_MS, f64::max) * 1.4;
    let n = runs.len() as f64;
    let caption = match variant {
        "default" => "2d_mill drum: wall ms per simulated ms".to_string(),
        v => format!("2d_mill drum ({v}): wall ms per simulated ms"),
    };
    let mut chart = ChartBuilder::on(&root)
        .caption(caption, ("sans-serif", 24))
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..n + 2.0, 0.0..top)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(runs.len() + 3)
        .x_label_formatter(&|x| bar_label(*x, runs.len()))
        .label_style(("sans-serif", 16))
        .y_desc("ms wall / ms simulated")
        .draw()?;
    let bars = values.iter().enumerate().map(|(k, &v)| {
        let x = k as f64 + 0.5;
        Rectangle::new([(x + 0.1, 0.0), (x + 0.9, v)], BLUE.mix(0.7).filled())
    });
    chart.draw_series(bars)?;
    let med = median(&values);
    let median_bar = Rectangle::new([(n + 0.6, 0.0), (n + 1.4, med)], GREEN.filled());
    chart.draw_series([median_bar])?;
    let tops = values.iter().chain([&med]).enumerate();
    chart.draw_series(tops.map(|(k, &v)| {
        let label = format!("{v:.2}");
        Text::new(label, (k as f64 + 0.85, v + 0.05 * top), ("sans-serif", 16))
    }))?;
    let levels = [
        (MIGFLOW_MS_PER_MS, RED, "MigFlow 1.4 (33.7)"),
        (GOAL_MS_PER_MS, BLACK, "10x goal (3.37)"),
    ];
    common::draw_levels(&mut chart, &levels, n + 2.0)?;
    common::draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    root.present()?;
    Ok(())
}

/// "run k" under bar k, "median" under the last one.
fn bar_label(x: f64, runs: usize) -> String {
    let k = x.round();
    if (x - k).abs() > 0.01 || k < 1.0 {
        return String::new();
    }
    match k as usize {
        k if k <= runs => format!("run {k}"),
        k if k == runs + 1 => "median".into(),
        _ => String::new(),
    }
}
