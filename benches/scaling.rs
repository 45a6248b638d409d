//! How the contact solve's cost grows with the size of a bed: `cases/stress/settling_bed.toml`
//! (r = 2.5 ± 0.25 mm, μ = 0.3, a loose lattice with 5 % clearance settling onto a floor)
//! at N grains, its box and lattice scaled by s = √(N / 1000) in both directions, so the
//! depth grows as √N (1000 grains make a bed about 0.15 m wide and deep). Each bed
//! settles for T_s = 0.2 (N / 1000)^¼ s and then rests for 0.1 s, at the solver's
//! defaults. The lattice's collapse is a fall through a height that grows as √N, so its
//! time grows as N^¼; at 1000 grains the kinetic energy peaks near 0.1 s and has fallen
//! below 1e-3 of its peak by 0.2 s. The table gives the kinetic energy at the end of each
//! phase over its peak, to show that the bed did settle.
//!
//! The figure of merit is wall time per simulated second (not per step: a smaller dt must
//! not look cheaper), for each phase, against N on log–log axes, with the fitted
//! exponent; the process's CPU time beside it moves less with the load of a shared
//! machine. `SABLIER_BENCH_SCALING_N` lists the sizes (default `1000,10000,100000`).
//! Writes `benches/results/scaling.csv` (one row per size and phase) and `scaling.png`.

mod common;

use std::path::Path;
use std::time::Instant;

use common::{Table, cell, text};
use sablier::plot::{LogCurve, log_log_plot};

/// Simulated seconds of rest after the settling phase.
const REST_TIME: f64 = 0.1;

/// Wall seconds, CPU seconds and steps since the start of a run.
#[derive(Clone, Copy)]
struct Mark {
    wall: f64,
    cpu: f64,
    steps: u64,
}

/// One bed's run.
struct Bed {
    grains: usize,
    settle_time: f64,
    /// At the end of settling, and at the end of the run (when reached).
    settled: Option<Mark>,
    rested: Option<Mark>,
    retried_steps: u64,
    rejected_share: f64,
    max_overlap_over_tolerance: f64,
    /// Kinetic energy over its peak at the end of settling and at the end of the run.
    energy_ratios: [f64; 2],
    status: String,
}

const HEADER: [&str; 13] = [
    "grains",
    "phase",
    "simulated_s",
    "wall_s",
    "wall_per_simulated_s",
    "cpu_s",
    "cpu_per_simulated_s",
    "steps",
    "kinetic_energy_over_peak",
    "retried_steps_whole_run",
    "rejected_share_whole_run",
    "max_overlap_over_tolerance",
    "status",
];

const PHASES: [&str; 2] = ["settling", "rest"];

fn main() {
    let sizes: Vec<usize> = std::env::var("SABLIER_BENCH_SCALING_N")
        .unwrap_or_else(|_| "1000,10000,100000".into())
        .split(',')
        .map(|n| {
            n.trim()
                .parse()
                .expect("SABLIER_BENCH_SCALING_N: grain counts")
        })
        .collect();
    let beds: Vec<Bed> = sizes.iter().map(|&n| run_bed(n)).collect();
    let table = table(&beds);
    table.print();
    let results = common::results_dir();
    let csv = table.write_csv(&results.join("scaling.csv"));
    for (which, phase) in PHASES.iter().enumerate() {
        for (cpu, clock) in [(false, "wall"), (true, "CPU")] {
            match fitted_exponent(&phase_points(&beds, which, cpu)) {
                Some(e) => println!("{phase}: {clock} time per simulated second ∝ N^{e:.2}"),
                None => println!("{phase}: fewer than two sizes got through, no exponent"),
            }
        }
    }
    let png = results.join("scaling.png");
    plot(&beds, &png).expect("scaling.png is written");
    println!("wrote {} and {}", csv.display(), png.display());
}

/// The `--set` overrides that scale the 1000-grain bed to `grains`.
fn overrides(grains: usize, settle_time: f64) -> Vec<String> {
    let s = (grains as f64 / 1000.0).sqrt();
    let (w, h) = (0.15 * s, 0.8 * s);
    vec![
        format!("generate[0].count={grains}"),
        format!("generate[0].max=[{w}, {h}]"),
        format!("walls[0].to=[{w}, 0.0]"),
        format!("walls[1].to=[0.0, {h}]"),
        format!("walls[2].from=[{w}, 0.0]"),
        format!("walls[2].to=[{w}, {h}]"),
        format!("case.domain.min=[{}, {}]", -0.05 * s, -0.05 * s),
        format!("case.domain.max=[{}, {}]", 0.35 * s, 0.9 * s),
        format!("case.end_time={}", settle_time + REST_TIME),
        format!("case.output_every={}", settle_time / 4.0),
    ]
}

fn run_bed(grains: usize) -> Bed {
    let settle_time = 0.2 * (grains as f64 / 1000.0).powf(0.25);
    let case = common::case("stress/settling_bed.toml");
    let out = common::scratch(&format!("scaling_{grains}"));
    let (_, mut sim) = sablier::load_case(&case, &overrides(grains, settle_time))
        .unwrap_or_else(|e| panic!("{}: {e}", case.display()));
    let (start, cpu_start) = (Instant::now(), common::cpu_seconds());
    let (mut settled, mut rested) = (None, None);
    let mut progress = |p: sablier::framework::run::Progress| {
        let mark = Some(Mark {
            wall: common::seconds_since(start),
            cpu: common::cpu_seconds() - cpu_start,
            steps: p.steps,
        });
        if settled.is_none() && p.time >= settle_time * (1.0 - 1e-9) {
            settled = mark;
        } else if p.time >= p.end_time * (1.0 - 1e-9) {
            rested = mark;
        }
    };
    let summary = sablier::framework::run::run(&mut sim, &out, &case, &mut progress)
        .unwrap_or_else(|e| panic!("{}: {e}", case.display()));
    let series = common::Series::read(&out.join("series.csv"));
    let solver = &summary.solver;
    let updates = solver.contact_updates + solver.rejected_updates;
    let tolerance = solver.tolerance.expect("NSCD has a tolerance");
    println!(
        "{grains} grains: {} after {:.1} s",
        summary.status,
        common::seconds_since(start)
    );
    Bed {
        grains,
        settle_time,
        settled,
        rested,
        retried_steps: solver.retried_steps,
        rejected_share: solver.rejected_updates as f64 / updates.max(1) as f64,
        max_overlap_over_tolerance: max_overlap(&series) / tolerance,
        energy_ratios: energy_ratios(&series, [settle_time, settle_time + REST_TIME]),
        status: summary.error.clone().unwrap_or(summary.status.clone()),
    }
}

/// The largest overlap at any output of a run's `series`.
fn max_overlap(series: &common::Series) -> f64 {
    series
        .numbers("max_penetration")
        .into_iter()
        .fold(0.0, f64::max)
}

/// The kinetic energy over its peak at the outputs at `times` (NaN where the run stopped
/// before).
fn energy_ratios(series: &common::Series, times: [f64; 2]) -> [f64; 2] {
    let (t, energy) = (series.numbers("t"), series.numbers("kinetic_energy"));
    let peak = energy.iter().copied().fold(0.0, f64::max);
    times.map(|time| {
        t.iter()
            .position(|&ti| (ti - time).abs() < 1e-9 * time.max(1.0))
            .map_or(f64::NAN, |k| energy[k] / peak)
    })
}

/// Simulated seconds and the cost over phase 0 (settling) or 1 (rest), if reached.
fn phase(bed: &Bed, which: usize) -> Option<(f64, Mark)> {
    let zero = Mark {
        wall: 0.0,
        cpu: 0.0,
        steps: 0,
    };
    let (from, to) = match which {
        0 => (zero, bed.settled?),
        _ => (bed.settled?, bed.rested?),
    };
    let simulated = if which == 0 {
        bed.settle_time
    } else {
        REST_TIME
    };
    let cost = Mark {
        wall: to.wall - from.wall,
        cpu: to.cpu - from.cpu,
        steps: to.steps - from.steps,
    };
    Some((simulated, cost))
}

/// (N, seconds per simulated second) of the beds that got through phase `which`, in wall
/// or in CPU time.
fn phase_points(beds: &[Bed], which: usize, cpu: bool) -> Vec<(f64, f64)> {
    beds.iter()
        .filter_map(|b| {
            let (simulated, cost) = phase(b, which)?;
            let seconds = if cpu { cost.cpu } else { cost.wall };
            Some((b.grains as f64, seconds / simulated))
        })
        .collect()
}

/// Least-squares slope of ln y against ln x (None for fewer than two points).
fn fitted_exponent(points: &[(f64, f64)]) -> Option<f64> {
    if points.len() < 2 {
        return None;
    }
    let logs: Vec<(f64, f64)> = points.iter().map(|&(x, y)| (x.ln(), y.ln())).collect();
    let n = logs.len() as f64;
    let (mx, my) = logs
        .iter()
        .fold((0.0, 0.0), |(a, b), &(x, y)| (a + x / n, b + y / n));
    let sxy: f64 = logs.iter().map(|&(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = logs.iter().map(|&(x, _)| (x - mx).powi(2)).sum();
    Some(sxy / sxx)
}

fn table(beds: &[Bed]) -> Table {
    let mut table = Table::new(&HEADER);
    for bed in beds {
        for (which, name) in PHASES.iter().enumerate() {
            let mut row = vec![text(bed.grains), name.to_string()];
            row.extend(match phase(bed, which) {
                Some((sim, cost)) => vec![
                    cell(sim, 3),
                    cell(cost.wall, 4),
                    cell(cost.wall / sim, 4),
                    cell(cost.cpu, 4),
                    cell(cost.cpu / sim, 4),
                    text(cost.steps),
                ],
                None => vec![String::new(); 6],
            });
            row.extend([
                cell(bed.energy_ratios[which], 3),
                text(bed.retried_steps),
                cell(bed.rejected_share, 3),
                cell(bed.max_overlap_over_tolerance, 4),
                bed.status.clone(),
            ]);
            table.push(row);
        }
    }
    table
}

fn plot(beds: &[Bed], path: &Path) -> sablier::plot::PlotResult {
    let curve = |which: usize, cpu: bool| {
        let points = phase_points(beds, which, cpu);
        let exponent = fitted_exponent(&points).map_or(String::new(), |e| format!(", N^{e:.2}"));
        let clock = if cpu { "CPU" } else { "wall" };
        LogCurve {
            label: format!("{}, {clock}{exponent}", PHASES[which]),
            points,
        }
    };
    let curves = [
        curve(0, false),
        curve(1, false),
        curve(0, true),
        curve(1, true),
    ];
    let caption = "Settling beds at defaults: cost against size";
    log_log_plot(path, caption, "grains N", "s per simulated s", &curves)
}
