//! Run time against error: every contact model, at every setting of its sweep, on
//! scenes with an oracle. One run per (scene, setting), one after the other so that
//! wall times do not share the cores.
//!
//! Scenes and their error:
//! - inclined plane, rolling (θ = 25°, μ = 0.5) and sliding (μ = 0.1): the largest
//!   relative error of `v_slope` against v = g sin θ t / (1 + a), resp.
//!   g (sin θ − μ cos θ) t (docs/physics.md), over all output rows;
//! - stacks of N = 10, 30, 100 disks (`cases/stress/stack_N.toml`): the floor force
//!   `wall.floor.fy` averaged over t ∈ (0.1 s, 1 s] against the weight N m g, relative
//!   (the contact below disk k carries k m g; only the floor's is written);
//! - the seed's drum with 4 ± 0.2 mm grains (216 grains) at Fr = 0.1: the mean
//!   `angle_of_repose` over the second half of `SABLIER_PARETO_DRUM_END` simulated
//!   seconds (default 1.5) against a reference NSCD run at tolerance 1e-5 r,
//!   dt_max = 5e-4 s and 20000 sweeps at most, in degrees;
//! - the settled polydisperse pile (`cases/box_pile.toml`, 300 grains): the largest
//!   overlap for t ≥ 1 s relative to the smallest radius, and the largest grain speed at
//!   t = 2 s (m/s), two panels.
//!
//! Settings: NSCD tolerance 1e-2 … 1e-5 of the scene's smallest radius, relaxation 0.5,
//! warm start off, dt_max 2e-3 and 5e-4 s, each changed alone from tolerance 1e-4 r,
//! relaxation 1, warm start, dt_max 1e-3 s; rapier (when registered) substeps 1 and 16,
//! 4 iterations, contact natural frequency 300 and 30000 Hz, dt_max 2e-3 and 5e-4 s,
//! each changed alone from its defaults at dt_max 1e-3 s. `SABLIER_PARETO_SCENES` (comma-separated
//! scene names) runs a subset. Writes `benches/results/pareto.csv` and `pareto.png`.

mod common;
#[path = "pareto/plot.rs"]
mod plot;

use std::path::{Path, PathBuf};
use std::time::Instant;

use common::{Series, Table, cell, mean, text};

/// One point of a model's sweep: what it changes from the case.
#[derive(Clone)]
struct Setting {
    model: &'static str,
    label: String,
    /// NSCD tolerance as a fraction of the scene's smallest radius.
    tolerance_fraction: Option<f64>,
    overrides: Vec<String>,
}

impl Setting {
    fn rapier(label: &str, extra: &[&str]) -> Setting {
        let mut overrides = vec!["contact.solver=rapier".to_string()];
        overrides.extend(extra.iter().map(|s| s.to_string()));
        Setting {
            model: "rapier",
            label: label.into(),
            tolerance_fraction: None,
            overrides,
        }
    }

    fn nscd(label: &str, fraction: f64, extra: &[&str]) -> Setting {
        let mut overrides = vec!["contact.solver=nscd".to_string()];
        overrides.extend(extra.iter().map(|s| s.to_string()));
        Setting {
            model: "nscd",
            label: label.into(),
            tolerance_fraction: Some(fraction),
            overrides,
        }
    }

    /// The overrides for a scene whose smallest radius is `r_min`.
    fn overrides_for(&self, r_min: f64) -> Vec<String> {
        let mut all = self.overrides.clone();
        if let Some(fraction) = self.tolerance_fraction {
            all.push(format!("contact.nscd.tolerance={:e}", fraction * r_min));
        }
        all
    }
}

/// Gauss–Seidel's settings: the polish that `stack_100.toml` turns on is off here.
const NSCD_BASE: [&str; 4] = [
    "contact.nscd.relaxation=1",
    "contact.nscd.warm_start=true",
    "contact.nscd.polish=off",
    "case.dt_max=1e-3",
];

/// The sweep of every registered contact model.
fn settings() -> Vec<Setting> {
    let mut all = nscd_settings();
    if sablier::builtin_registry().contact.contains_key("rapier") {
        all.extend(rapier_settings());
    }
    all
}

/// rapier from its defaults (4 substeps, 1 iteration, contact natural frequency 3000 Hz)
/// and dt_max 1 ms, one thing changed at a time.
fn rapier_settings() -> Vec<Setting> {
    let base = "case.dt_max=1e-3";
    [
        ("defaults", vec![base]),
        ("substeps 1", vec![base, "contact.rapier.substeps=1"]),
        ("substeps 16", vec![base, "contact.rapier.substeps=16"]),
        ("iterations 4", vec![base, "contact.rapier.iterations=4"]),
        (
            "soft 300 Hz",
            vec![base, "contact.rapier.natural_frequency=300"],
        ),
        (
            "stiff 3e4 Hz",
            vec![base, "contact.rapier.natural_frequency=30000"],
        ),
        ("dt 2e-3", vec!["case.dt_max=2e-3"]),
        ("dt 5e-4", vec!["case.dt_max=5e-4"]),
    ]
    .iter()
    .map(|(label, extra)| Setting::rapier(label, extra))
    .collect()
}

/// NSCD from tolerance 1e-4 r, relaxation 1, warm start, dt_max 1 ms.
fn nscd_settings() -> Vec<Setting> {
    let base = |label: &str, fraction: f64, change: &[&str]| {
        let mut extra: Vec<&str> = NSCD_BASE
            .iter()
            .copied()
            .filter(|b| {
                !change
                    .iter()
                    .any(|c| c.split('=').next() == b.split('=').next())
            })
            .collect();
        extra.extend_from_slice(change);
        Setting::nscd(label, fraction, &extra)
    };
    vec![
        base("tol 1e-2 r", 1e-2, &[]),
        base("tol 1e-3 r", 1e-3, &[]),
        base("tol 1e-4 r", 1e-4, &[]),
        base("tol 1e-5 r", 1e-5, &[]),
        base("relax 0.5", 1e-4, &["contact.nscd.relaxation=0.5"]),
        base("no warm start", 1e-4, &["contact.nscd.warm_start=false"]),
        base("dt 2e-3", 1e-4, &["case.dt_max=2e-3"]),
        base("dt 5e-4", 1e-4, &["case.dt_max=5e-4"]),
    ]
}

/// A scene: its case, the overrides every run of it takes, and how its error is read.
struct Scene {
    name: &'static str,
    case: PathBuf,
    overrides: Vec<String>,
    measure: fn(&Scene, &Series) -> Vec<(&'static str, f64)>,
    /// The drum's reference angle, filled in before the sweep.
    reference: f64,
}

fn scenes(drum_end: f64) -> Vec<Scene> {
    let scene = |name, case: PathBuf, overrides: &[String], measure| Scene {
        name,
        case,
        overrides: overrides.to_vec(),
        measure,
        reference: f64::NAN,
    };
    let stress = |file: &str| common::case(&format!("stress/{file}"));
    let drum = [
        "scenario.grain_radius=0.004",
        "scenario.grain_radius_std=0.0002",
        "scenario.froude=0.1",
    ]
    .map(String::from);
    let mut drum = drum.to_vec();
    drum.push(format!("case.end_time={drum_end}"));
    vec![
        scene(
            "plane rolling",
            common::case("inclined_plane.toml"),
            &[],
            plane_error,
        ),
        scene(
            "plane sliding",
            common::case("inclined_plane_sliding.toml"),
            &[],
            plane_error,
        ),
        scene("stack 10", stress("stack_10.toml"), &[], stack_error),
        scene("stack 30", stress("stack_30.toml"), &[], stack_error),
        scene("stack 100", stress("stack_100.toml"), &[], stack_error),
        scene(
            "drum",
            common::case("rotating_drum.toml"),
            &drum,
            drum_error,
        ),
        scene("pile", common::case("box_pile.toml"), &[], pile_error),
    ]
}

/// One run's outcome.
struct Point {
    scene: &'static str,
    setting: Setting,
    tolerance: f64,
    status: String,
    wall_time: f64,
    steps: u64,
    /// (error name, value): one per panel.
    errors: Vec<(&'static str, f64)>,
    max_penetration: f64,
    grains_lost: usize,
}

fn main() {
    let drum_end: f64 = common::env_number("SABLIER_PARETO_DRUM_END", 1.5);
    let only = std::env::var("SABLIER_PARETO_SCENES").unwrap_or_default();
    let mut scenes = scenes(drum_end);
    scenes.retain(|s| only.is_empty() || only.split(',').any(|o| o.trim() == s.name));
    let start = Instant::now();
    let mut points = Vec::new();
    for scene in &mut scenes {
        if scene.name == "drum" {
            scene.reference = drum_reference(scene);
        }
        for setting in settings() {
            points.push(run_point(scene, &setting).0);
        }
    }
    let table = table(&points);
    table.print();
    println!("total {:.0} s wall", common::seconds_since(start));
    let results = common::results_dir();
    let csv = table.write_csv(&results.join("pareto.csv"));
    let png = results.join("pareto.png");
    plot::plot(&points, &png).expect("pareto.png is written");
    println!("wrote {} and {}", csv.display(), png.display());
}

fn smallest_radius(case: &Path, overrides: &[String]) -> f64 {
    let (_, sim) = sablier::load_case(case, overrides).unwrap_or_else(|e| panic!("{e}"));
    sim.state.grains.min_radius().expect("grains")
}

fn run_point(scene: &Scene, setting: &Setting) -> (Point, Series) {
    let r_min = smallest_radius(&scene.case, &scene.overrides);
    let mut overrides = scene.overrides.clone();
    overrides.extend(setting.overrides_for(r_min));
    overrides.push("case.vtk=false".into());
    overrides.extend(common::extra_overrides());
    let label = format!("pareto/{}/{}", scene.name, setting.label).replace(' ', "_");
    let out = common::scratch(&label);
    let start = Instant::now();
    let result = common::try_run_case(&scene.case, &overrides, &out);
    let wall_time = common::seconds_since(start);
    let series = Series::read(&out.join("series.csv"));
    let (status, steps, grains_lost, tolerance) = match &result {
        Ok(s) => (
            "completed".to_string(),
            s.steps,
            s.grains_lost,
            s.solver.tolerance.unwrap_or(f64::NAN),
        ),
        Err(e) => {
            println!("{} / {}: failed: {e}", scene.name, setting.label);
            ("failed".to_string(), 0, 0, f64::NAN)
        }
    };
    let errors = match result {
        Ok(_) => (scene.measure)(scene, &series),
        Err(_) => Vec::new(),
    };
    let max_penetration = series
        .numbers("max_penetration")
        .into_iter()
        .fold(0.0, f64::max);
    println!(
        "{} / {} / {}: {wall_time:.2} s, {errors:?}",
        scene.name, setting.model, setting.label
    );
    let point = Point {
        scene: scene.name,
        setting: setting.clone(),
        tolerance,
        status,
        wall_time,
        steps,
        errors,
        max_penetration,
        grains_lost,
    };
    (point, series)
}

/// The reference angle of repose: NSCD at tolerance 1e-5 r and dt_max = 5e-4 s, with an
/// iteration cap of 20000 sweeps (with the default 2000 it stops unconverged at 1.23 s).
fn drum_reference(scene: &Scene) -> f64 {
    let reference = Setting::nscd(
        "reference",
        1e-5,
        &[
            "contact.nscd.warm_start=true",
            "case.dt_max=5e-4",
            "contact.nscd.max_iterations=20000",
        ],
    );
    let (point, series) = run_point(scene, &reference);
    assert_eq!(
        point.status, "completed",
        "the drum reference run completes"
    );
    let angle = mean_angle(&series);
    println!(
        "drum reference: {angle:.3} degrees in {:.0} s",
        point.wall_time
    );
    angle
}

fn mean_angle(series: &Series) -> f64 {
    let times = series.numbers("t");
    let end = times.last().copied().unwrap_or(0.0);
    mean(&series.since(0.5 * end).numbers("angle_of_repose"))
}

fn drum_error(scene: &Scene, series: &Series) -> Vec<(&'static str, f64)> {
    vec![(
        "angle of repose error (deg)",
        (mean_angle(series) - scene.reference).abs(),
    )]
}

/// Largest relative error of `v_slope` against the rolling or sliding solution. θ is
/// read from the tilted gravity, g = |g| (sin θ, −cos θ), μ from the grain–plane pair.
fn plane_error(scene: &Scene, series: &Series) -> Vec<(&'static str, f64)> {
    let (_, sim) = sablier::load_case(&scene.case, &scene.overrides).expect("the case loads");
    let state = &sim.state;
    let g = state.gravity.norm();
    let theta = state.gravity.x.atan2(-state.gravity.y);
    let mu = state
        .materials
        .friction(state.grains.material[0], state.walls[0].material);
    let a = state.inertia.coefficient();
    let acceleration = if theta.tan() <= mu * (1.0 + 1.0 / a) {
        g * theta.sin() / (1.0 + a)
    } else {
        g * (theta.sin() - mu * theta.cos())
    };
    let error = series
        .numbers("t")
        .iter()
        .zip(series.numbers("v_slope"))
        .filter(|(t, _)| **t > 0.0)
        .map(|(t, v)| (v - acceleration * t).abs() / (acceleration * t))
        .fold(0.0, f64::max);
    vec![("relative error of v", error)]
}

/// The floor force averaged over t ∈ (0.1 s, end] against the weight N m g.
fn stack_error(scene: &Scene, series: &Series) -> Vec<(&'static str, f64)> {
    let (_, sim) = sablier::load_case(&scene.case, &scene.overrides).expect("the case loads");
    let weight: f64 = sim.state.grains.mass.iter().sum::<f64>() * sim.state.gravity.norm();
    let late = series.since(0.1 + 1e-9);
    let floor = -mean(&late.numbers("wall.floor.fy"));
    vec![(
        "relative floor force error",
        (floor - weight).abs() / weight,
    )]
}

/// Largest overlap once settled (t ≥ 1 s) relative to the smallest radius, and the
/// largest grain speed at the end.
fn pile_error(scene: &Scene, series: &Series) -> Vec<(&'static str, f64)> {
    let r_min = smallest_radius(&scene.case, &scene.overrides);
    let settled = series.since(1.0);
    let overlap = settled
        .numbers("max_penetration")
        .into_iter()
        .fold(0.0, f64::max);
    let speed = settled
        .numbers("max_speed")
        .last()
        .copied()
        .unwrap_or(f64::NAN);
    vec![
        ("overlap / r_min", overlap / r_min),
        ("residual speed (m/s)", speed),
    ]
}

const HEADER: [&str; 13] = [
    "scene",
    "model",
    "setting",
    "tolerance_m",
    "overrides",
    "status",
    "wall_time_s",
    "steps",
    "error_kind",
    "error",
    "max_penetration_m",
    "grains_lost",
    "error_2",
];

fn table(points: &[Point]) -> Table {
    let mut table = Table::new(&HEADER);
    for p in points {
        let error = |k: usize| p.errors.get(k).copied();
        let kinds: Vec<&str> = p.errors.iter().map(|(k, _)| *k).collect();
        table.push(vec![
            p.scene.into(),
            p.setting.model.into(),
            p.setting.label.clone(),
            cell(p.tolerance, 4),
            format!("\"{}\"", p.setting.overrides.join(";")),
            p.status.clone(),
            cell(p.wall_time, 4),
            text(p.steps),
            format!("\"{}\"", kinds.join(";")),
            error(0).map_or("NaN".into(), |(_, e)| cell(e, 4)),
            cell(p.max_penetration, 4),
            text(p.grains_lost),
            error(1).map_or(String::new(), |(_, e)| cell(e, 4)),
        ]);
    }
    table
}
