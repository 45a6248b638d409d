//! Regime map of the seed's drum (cases/rotating_drum.toml, R = 11 cm) with 4 ± 0.2 mm
//! grains: the Froude number swept log-spaced from 1e-4 to 3 (`SABLIER_BENCH_POINTS`
//! values, default 12), each point run for max(2.5 s, 1.5 turns) capped at 12 s
//! (`SABLIER_BENCH_MAX_END`), two points at a time (`SABLIER_BENCH_THREADS`). Extra
//! overrides in `SABLIER_BENCH_SET`, separated by ';'.
//!
//! From the last third of each run's `series.csv`: the most frequent regime and the mean
//! free-flight and co-rotating fractions and angle of repose. Writes
//! `benches/results/regime_map.csv` and `regime_map.png`.

mod common;
#[path = "regime_map/plot.rs"]
mod plot;

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use common::{Series, Table, cell, mean, text};

const DRUM_RADIUS: f64 = 0.11;
const GRAVITY: f64 = 9.81;
const FROUDE_MIN: f64 = 1e-4;
const FROUDE_MAX: f64 = 3.0;
/// The seed's transitions (MigFlow paper): cataracting from Fr ≈ 0.6, centrifuging
/// from Fr ≈ 1.41.
const SEED_CATARACTING: f64 = 0.6;
const SEED_CENTRIFUGING: f64 = 1.41;
/// Regime names by `regime_code`.
const REGIMES: [&str; 6] = [
    "undetermined",
    "slumping",
    "rolling",
    "cascading",
    "cataracting",
    "centrifuging",
];

/// One point of the sweep and what it measured.
#[derive(Clone, Default)]
struct Point {
    froude: f64,
    end_time: f64,
    /// "completed", or "failed" when the run stopped with an error.
    status: String,
    regime: String,
    /// Fraction of the last third's rows that show `regime`.
    regime_share: f64,
    free_flight: f64,
    co_rotating: f64,
    angle_of_repose: f64,
    wall_time: f64,
    steps: u64,
    grains: usize,
    grains_lost: usize,
}

impl Point {
    fn new(froude: f64, max_end: f64) -> Point {
        let omega = (froude * GRAVITY / DRUM_RADIUS).sqrt();
        let turn = std::f64::consts::TAU / omega;
        Point {
            froude,
            end_time: (1.5 * turn).max(2.5).min(max_end),
            ..Point::default()
        }
    }

    fn regime_code(&self) -> usize {
        REGIMES.iter().position(|&r| r == self.regime).unwrap_or(0)
    }
}

fn main() {
    let count: usize = common::env_number("SABLIER_BENCH_POINTS", 12);
    let max_end: f64 = common::env_number("SABLIER_BENCH_MAX_END", 12.0);
    let threads: usize = common::env_number("SABLIER_BENCH_THREADS", 2);
    let points: Vec<Point> = common::log_spaced(FROUDE_MIN, FROUDE_MAX, count)
        .into_iter()
        .map(|fr| Point::new(fr, max_end))
        .collect();
    println!("regime map: {count} Froude numbers on {threads} threads");
    let start = Instant::now();
    let mut measured = run_all(points, threads);
    measured.sort_by(|a, b| a.froude.total_cmp(&b.froude));
    let table = table(&measured);
    table.print();
    println!("total {:.0} s wall", common::seconds_since(start));
    let results = common::results_dir();
    let csv = table.write_csv(&results.join("regime_map.csv"));
    let png = results.join("regime_map.png");
    plot::plot(&measured, &png).expect("regime_map.png is written");
    println!("wrote {} and {}", csv.display(), png.display());
}

/// Runs every point on `threads` workers, longest simulated time first.
fn run_all(mut points: Vec<Point>, threads: usize) -> Vec<Point> {
    points.sort_by(|a, b| b.end_time.total_cmp(&a.end_time));
    let next = AtomicUsize::new(0);
    let done = Mutex::new(Vec::with_capacity(points.len()));
    std::thread::scope(|scope| {
        for _ in 0..threads.max(1) {
            scope.spawn(|| {
                while let Some(point) = points.get(next.fetch_add(1, Ordering::Relaxed)) {
                    let measured = run_point(point.clone());
                    done.lock().expect("no worker panicked").push(measured);
                }
            });
        }
    });
    done.into_inner().expect("no worker panicked")
}

fn run_point(mut point: Point) -> Point {
    let mut overrides: Vec<String> = [
        format!("scenario.froude={}", point.froude),
        format!("case.end_time={}", point.end_time),
        "scenario.grain_radius=0.004".into(),
        "scenario.grain_radius_std=0.0002".into(),
        "contact.nscd.warm_start=true".into(),
        // The solver's default, 1e-4 of the smallest radius (3.5 mm), not the case's
        // 1.3e-5 m: at low Fr its velocity resolution tol/dt is close to ω R.
        "contact.nscd.tolerance=3.5e-7".into(),
        "case.vtk=false".into(),
    ]
    .into();
    overrides.extend(common::extra_overrides());
    let out = common::scratch(&format!("regime_map/fr-{:.6}", point.froude));
    let start = Instant::now();
    let result = common::try_run_case(&common::case("rotating_drum.toml"), &overrides, &out);
    point.wall_time = common::seconds_since(start);
    match result {
        Ok(summary) => {
            point.status = "completed".into();
            point.steps = summary.steps;
            point.grains = summary.grains;
            point.grains_lost = summary.grains_lost;
            measure_last_third(&mut point, &out.join("series.csv"));
        }
        Err(error) => {
            point.status = "failed".into();
            point.regime = "failed".into();
            (point.free_flight, point.co_rotating, point.angle_of_repose) =
                (f64::NAN, f64::NAN, f64::NAN);
            println!("Fr = {:.3e} failed: {error}", point.froude);
            return point;
        }
    }
    println!(
        "Fr = {:.3e}: {} ({:.0} % of rows), {:.1} s simulated in {:.0} s",
        point.froude,
        point.regime,
        100.0 * point.regime_share,
        point.end_time,
        point.wall_time
    );
    point
}

/// Regime and means over the rows of the last third of the run.
fn measure_last_third(point: &mut Point, series: &Path) {
    let last_third = Series::read(series).since(point.end_time * 2.0 / 3.0);
    (point.regime, point.regime_share) = most_frequent(&last_third.texts("regime"));
    point.free_flight = mean(&last_third.numbers("free_flight"));
    point.co_rotating = mean(&last_third.numbers("co_rotating"));
    point.angle_of_repose = mean(&last_third.numbers("angle_of_repose"));
}

/// The most frequent text and its share; ties go to the higher regime code.
fn most_frequent(regimes: &[String]) -> (String, f64) {
    let mut counts: BTreeMap<usize, (usize, &str)> = BTreeMap::new();
    for r in regimes {
        let code = REGIMES.iter().position(|n| n == r).unwrap_or(0);
        counts.entry(code).or_insert((0, r.as_str())).0 += 1;
    }
    let best = counts.values().max_by_key(|(n, _)| *n);
    match best {
        Some((n, name)) => (name.to_string(), *n as f64 / regimes.len() as f64),
        None => ("none".into(), 0.0),
    }
}

const HEADER: [&str; 14] = [
    "froude",
    "omega_rad_s",
    "simulated_time_s",
    "status",
    "regime_code",
    "regime",
    "regime_share",
    "free_flight",
    "co_rotating",
    "angle_of_repose_deg",
    "wall_time_s",
    "steps",
    "grains",
    "grains_lost",
];

fn table(points: &[Point]) -> Table {
    let mut table = Table::new(&HEADER);
    for p in points {
        table.push(vec![
            cell(p.froude, 4),
            cell((p.froude * GRAVITY / DRUM_RADIUS).sqrt(), 4),
            cell(p.end_time, 4),
            p.status.clone(),
            text(p.regime_code()),
            p.regime.clone(),
            cell(p.regime_share, 3),
            cell(p.free_flight, 3),
            cell(p.co_rotating, 3),
            cell(p.angle_of_repose, 3),
            cell(p.wall_time, 3),
            text(p.steps),
            text(p.grains),
            text(p.grains_lost),
        ]);
    }
    table
}
