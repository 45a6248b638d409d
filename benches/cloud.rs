//! MigFlow's 2D falling cloud (`cases/cloud.toml`: 3485 grains, fluid step 1e-2 s, a
//! mesh that follows the grains, rebuilt every 10 steps): wall time per fluid step over
//! the run, grain sub-steps included, split into the stages the code times
//! (`summary.json`'s `stage_time` and its `fluid_parts`).
//!
//! Settings: `SABLIER_BENCH_CLOUD_END` simulated seconds (default the case's 10 s);
//! `SABLIER_BENCH_RUNS` runs per variant (default 1), variants taking turns;
//! `SABLIER_BENCH_CLOUD_VARIANTS`, variants beside the default separated by '|', each a
//! ';'-separated list of `--set` overrides (the default run takes `SABLIER_BENCH_SET`).
//! Per variant, the median over the runs of each stage's ms per fluid step.
//!
//! Writes `benches/results/cloud.csv` and `cloud.png` (stacked stages per variant, with
//! MigFlow 1.4's 88 ms per step with MKL PARDISO and the 10 ms aim; its 1453 ms with
//! scipy is off the scale, in the legend).

mod common;

use std::path::Path;

use common::{PlotResult, Table, cell, median, text};
use plotters::prelude::*;
use sablier::framework::output::Summary;

/// MigFlow 1.4 on this case, ms per fluid step over the whole run (issue 12).
const MIGFLOW_PARDISO_MS: f64 = 88.0;
const MIGFLOW_SCIPY_MS: f64 = 1453.0;
const AIM_MS: f64 = 10.0;

/// The stages, in the order of the table and the stacked bars.
const STAGES: [&str; 8] = [
    "projection",
    "drag",
    "assembly",
    "factorisation",
    "solve",
    "remesh",
    "contacts",
    "other",
];

/// One run's ms per fluid step for each of `STAGES`, then the total, and its counts.
struct Run {
    stages: [f64; 8],
    total: f64,
    fluid_steps: u64,
    grain_steps: u64,
    newton: u64,
    krylov: u64,
    factorisations: u64,
    remeshes: u64,
    symbolic: f64,
}

impl Run {
    fn from_summary(s: &Summary) -> Run {
        let (t, f) = (&s.stage_time, &s.stage_time.fluid_parts);
        let steps = s.solver.fluid_steps;
        let per_step = |seconds: f64| seconds * 1e3 / steps as f64;
        let fluid_parts = f.projection + f.drag + f.assembly + f.factorisation + f.solve + f.remesh;
        let contacts = t.free_velocity + t.contact + t.integrate + t.scenario;
        let other = s.wall_time - fluid_parts - contacts;
        Run {
            stages: [
                f.projection,
                f.drag,
                f.assembly,
                f.factorisation,
                f.solve,
                f.remesh,
                contacts,
                other,
            ]
            .map(per_step),
            total: per_step(s.wall_time),
            fluid_steps: steps,
            grain_steps: s.steps,
            newton: f.newton_iterations,
            krylov: f.krylov_iterations,
            factorisations: f.factorisations,
            remeshes: f.remeshes,
            symbolic: per_step(f.symbolic),
        }
    }
}

fn main() {
    let end: f64 = common::env_number("SABLIER_BENCH_CLOUD_END", 10.0);
    let runs: usize = common::env_number("SABLIER_BENCH_RUNS", 1);
    let mut variants = vec![("default".to_string(), common::extra_overrides())];
    let extra = std::env::var("SABLIER_BENCH_CLOUD_VARIANTS").unwrap_or_default();
    for variant in extra.split('|').map(str::trim).filter(|v| !v.is_empty()) {
        let sets = variant.split(';').map(|s| s.trim().to_string()).collect();
        variants.push((variant.to_string(), sets));
    }
    println!(
        "cloud: {end} s, {runs} run(s) of {} variant(s)",
        variants.len()
    );
    let case = common::case("cloud.toml");
    let mut measured: Vec<Vec<Run>> = (0..variants.len()).map(|_| Vec::new()).collect();
    for run in 0..runs {
        for (k, (name, sets)) in variants.iter().enumerate() {
            let mut overrides = vec![format!("case.end_time={end}"), "case.vtk=false".into()];
            overrides.extend(sets.iter().cloned());
            let out = common::scratch(&format!("cloud-{k}-{run}"));
            let summary = common::run_case(&case, &overrides, &out);
            let r = Run::from_summary(&summary);
            println!(
                "{name}, run {run}: {:.1} ms per fluid step ({} fluid steps, {} grain steps)",
                r.total, r.fluid_steps, r.grain_steps
            );
            measured[k].push(r);
        }
    }
    let table = table(end, &variants, &measured);
    table.print();
    let results = common::results_dir();
    let csv = table.write_csv(&results.join("cloud.csv"));
    let png = results.join("cloud.png");
    plot(&variants, &measured, &png).expect("cloud.png is written");
    println!("wrote {} and {}", csv.display(), png.display());
}

const HEADER: [&str; 25] = [
    "variant",
    "end_time_s",
    "runs",
    "fluid_steps",
    "grain_steps_per_fluid_step",
    "newton_per_step",
    "krylov_per_step",
    "factorisations_per_step",
    "remeshes",
    "projection_ms",
    "drag_ms",
    "assembly_ms",
    "factorisation_ms",
    "solve_ms",
    "remesh_ms",
    "contacts_ms",
    "other_ms",
    "total_ms",
    "symbolic_lu_ms",
    "assembly_ms_per_newton",
    "solve_ms_per_krylov",
    "migflow_pardiso_ms",
    "migflow_scipy_ms",
    "aim_ms",
    "runs_total_ms",
];

/// Medians over the runs of each variant; counts from its first run (deterministic).
fn table(end: f64, variants: &[(String, Vec<String>)], measured: &[Vec<Run>]) -> Table {
    let mut table = Table::new(&HEADER);
    for ((name, _), runs) in variants.iter().zip(measured) {
        let med = |f: &dyn Fn(&Run) -> f64| median(&runs.iter().map(f).collect::<Vec<_>>());
        let r = &runs[0];
        let steps = r.fluid_steps as f64;
        let stage = |j: usize| cell(med(&|r: &Run| r.stages[j]), 3);
        let all_totals: Vec<String> = runs.iter().map(|r| cell(r.total, 3)).collect();
        let mut row = vec![
            name.replace(',', ";"),
            text(end),
            text(runs.len()),
            text(r.fluid_steps),
            cell(r.grain_steps as f64 / steps, 3),
            cell(r.newton as f64 / steps, 3),
            cell(r.krylov as f64 / steps, 3),
            cell(r.factorisations as f64 / steps, 3),
            text(r.remeshes),
        ];
        row.extend((0..STAGES.len()).map(stage));
        row.extend([
            cell(med(&|r: &Run| r.total), 3),
            cell(med(&|r: &Run| r.symbolic), 3),
            cell(med(&|r: &Run| r.stages[2] / (r.newton as f64 / steps)), 3),
            cell(med(&|r: &Run| r.stages[4] / (r.krylov as f64 / steps)), 3),
            text(MIGFLOW_PARDISO_MS),
            text(MIGFLOW_SCIPY_MS),
            text(AIM_MS),
            all_totals.join(" / "),
        ]);
        table.push(row);
    }
    table
}

fn plot(variants: &[(String, Vec<String>)], measured: &[Vec<Run>], path: &Path) -> PlotResult {
    common::register_font();
    let root = BitMapBackend::new(path, (1000, 650)).into_drawing_area();
    root.fill(&WHITE)?;
    let stacks: Vec<[f64; 8]> = measured
        .iter()
        .map(|runs| {
            std::array::from_fn(|j| median(&runs.iter().map(|r| r.stages[j]).collect::<Vec<_>>()))
        })
        .collect();
    let tallest = stacks
        .iter()
        .map(|s| s.iter().sum::<f64>())
        .fold(0.0, f64::max);
    let top = tallest.max(MIGFLOW_PARDISO_MS) * 1.25;
    let n = variants.len() as f64;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Falling cloud: wall ms per fluid step (dt = 1e-2 s)",
            ("sans-serif", 24),
        )
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..n + 1.5, 0.0..top)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(variants.len() + 2)
        .x_label_formatter(&|x| {
            let k = x.round();
            match (x - k).abs() < 0.01 && k >= 1.0 && k <= variants.len() as f64 {
                true => short(&variants[k as usize - 1].0),
                false => String::new(),
            }
        })
        .label_style(("sans-serif", 14))
        .y_desc("ms per fluid step")
        .draw()?;
    for (j, name) in STAGES.iter().enumerate() {
        let colour = Palette99::pick(j).mix(0.85);
        let bars: Vec<_> = stacks
            .iter()
            .enumerate()
            .map(|(k, s)| {
                let (low, high) = (s[..j].iter().sum::<f64>(), s[..=j].iter().sum::<f64>());
                let x = k as f64 + 1.0;
                Rectangle::new([(x - 0.3, low), (x + 0.3, high)], colour.filled())
            })
            .collect();
        chart
            .draw_series(bars)?
            .label(*name)
            .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 14, y + 6)], colour.filled()));
    }
    chart.draw_series(stacks.iter().enumerate().map(|(k, s)| {
        let total = s.iter().sum::<f64>();
        Text::new(
            format!("{total:.1}"),
            (k as f64 + 0.8, total + 0.02 * top),
            ("sans-serif", 16),
        )
    }))?;
    let levels = [
        (
            MIGFLOW_PARDISO_MS,
            RED,
            "MigFlow 1.4, PARDISO (88; scipy: 1453)",
        ),
        (AIM_MS, BLACK, "aim (10)"),
    ];
    common::draw_levels(&mut chart, &levels, n + 1.5)?;
    common::draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    root.present()?;
    Ok(())
}

/// A variant's label under its bar.
fn short(variant: &str) -> String {
    match variant.chars().count() > 40 {
        true => format!("{}…", variant.chars().take(40).collect::<String>()),
        false => variant.to_string(),
    }
}
