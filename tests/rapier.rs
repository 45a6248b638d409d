//! The rapier baseline on the scenes with an oracle: the inclined plane (docs/physics.md),
//! the rotating drum's wall friction, the weight of a settled pile, and its parameters.
//! Bounds are rapier's measured errors (docs/physics.md) with a margin below
//! what a wrong friction, wall or solver coupling would give.

mod common;

use std::process::Command;

use common::{Series, case, run};

const G: f64 = 9.81;
const RAPIER: &str = "contact.solver=\"rapier\"";

fn plane_mass() -> f64 {
    2500.0 * std::f64::consts::PI * 0.01f64.powi(2)
}

/// Rows after t = 0 of `name`.
fn after_start(series: &Series, name: &str) -> Vec<f64> {
    series.numbers(name).split_off(1)
}

fn mean(values: &[f64]) -> f64 {
    values.iter().sum::<f64>() / values.len() as f64
}

fn largest_abs(values: &[f64]) -> f64 {
    values.iter().map(|v| v.abs()).fold(0.0, f64::max)
}

/// Rolls at (5/7) g sin θ. Measured over 5 s: |error_v| ≤ 2.9e-3 (rapier carries the
/// contact point on the turning grain through its substeps, so it lifts off by
/// r (1 − cos ω dt)), mean friction force +0.7 %. Without friction the grain would run
/// 40 % ahead.
#[test]
fn rapier_rolls_at_five_sevenths_g_sin_theta() {
    let (summary, series, _) = run(
        &case("inclined_plane.toml"),
        &[RAPIER, "case.end_time=5.0"],
        "rapier_rolling",
    );
    assert_eq!(summary.grains_lost, 0);
    let error = largest_abs(&after_start(&series, "error_v"));
    assert!(error < 5e-3, "rolling speed off by {error:e}");
    let (m, theta) = (plane_mass(), 25f64.to_radians());
    // The normal force averages to m g cos θ; friction carries m g sin θ a / (1 + a).
    // The mean of the interval forces over T = 5 s is m g cos θ − m v_n(T) / T, and the
    // grain hops on its contact point: the interval forces jump by up to ±8 % over
    // 0.2 s, so v_n(T) may reach 0.016 g cos θ s, 0.3 % of the mean (measured: +0.00 %,
    // and −0.13 % after dt's bound changed slightly). A wall force summed wrongly over
    // rapier's substeps is off by tens of percent.
    let normal = -mean(&after_start(&series, "wall.plane.fy")) / (m * G * theta.cos());
    assert!(
        (normal - 1.0).abs() < 4e-3,
        "normal force / m g cos θ = {normal}"
    );
    let friction = mean(&after_start(&series, "wall.plane.fx")) / (m * G * theta.sin() * 0.4 / 1.4);
    assert!(
        (friction - 1.0).abs() < 0.02,
        "friction / theory = {friction}"
    );
}

/// Slides at g (sin θ − μ cos θ) with μ = 0.1 for the grain–plane pair and spins up at
/// μ g cos θ / (a r). Measured: |error_v| ≤ 1.1e-3, spin-up within 0.5 %, mean friction
/// force within 0.1 % of μ m g cos θ. With μ = 0.5 (a wrong pair) it would roll, 10 %
/// slower; without friction it would run 27 % ahead and not spin.
#[test]
fn rapier_slides_with_the_pair_friction() {
    let (_, series, _) = run(
        &case("inclined_plane_sliding.toml"),
        &[RAPIER],
        "rapier_sliding",
    );
    let error = largest_abs(&after_start(&series, "error_v"));
    assert!(error < 2e-3, "sliding speed off by {error:e}");
    let (theta, mu, a) = (25f64.to_radians(), 0.1, 0.4);
    for t in [1.0, 5.0] {
        let spin = mu * G * theta.cos() / a * t;
        let omega_r = series.at("omega_r", t);
        assert!(
            (omega_r / spin - 1.0).abs() < 1e-2,
            "t = {t}: ω r = {omega_r}, theory {spin}"
        );
    }
    let m = plane_mass();
    let friction = mean(&after_start(&series, "wall.plane.fx")) / (mu * m * G * theta.cos());
    assert!((friction - 1.0).abs() < 1e-2, "friction / μ N = {friction}");
}

/// The seed's drum with 4 mm grains at Fr = 0.01: the turning wall's friction lifts the
/// bed to a rolling angle (rapier: 23–34° from t = 0.5 s; NSCD: 28.6°, BENCHMARKS.md
/// regime map). A drum without wall friction leaves it flat (|angle| < 1° measured).
#[test]
fn rapier_drum_wall_drags_the_bed() {
    let angle = |mu_wall: &str, label: &str| {
        let (summary, series, _) = run(
            &case("rotating_drum.toml"),
            &[
                RAPIER,
                "scenario.froude=0.01",
                "scenario.grain_radius=0.004",
                "scenario.grain_radius_std=0.0002",
                &format!("scenario.mu_wall={mu_wall}"),
                "case.end_time=2.0",
                "case.output_every=0.25",
            ],
            label,
        );
        assert_eq!(summary.grains_lost, 0, "no grain leaves the drum");
        series.numbers("angle_of_repose").split_off(2)
    };
    let dragged = angle("1.0", "rapier_drum");
    assert!(
        dragged.iter().all(|a| (20.0..40.0).contains(a)),
        "angles with wall friction {dragged:?}"
    );
    let flat = angle("0.0", "rapier_drum_frictionless");
    assert!(
        flat.iter().all(|a| a.abs() < 3.0),
        "angles without wall friction {flat:?}"
    );
}

/// 300 grains settle in a box: none lost, overlaps below 2 % of the smallest radius
/// (measured 1.4e-5 m at the impact, t = 0.05 s, about 4e-6 m at rest), the walls carry
/// the weight (measured within 1.8 % from t = 1 s) with no net sideways force, and from
/// t = 1 s the pile's rms speed stays below 2 cm/s: rapier's soft contacts keep it
/// jittering at up to 9 mm/s (NSCD's pile rests below 1e-4 m/s); a pile still falling or
/// bouncing (peak 0.89 J, an rms speed of 35 cm/s) fails.
#[test]
fn rapier_box_pile_settles_on_its_walls() {
    let (summary, series, _) = run(&case("box_pile.toml"), &[RAPIER], "rapier_box_pile");
    assert_eq!(summary.grains_lost, 0);
    let (_, scene) = sablier::load_case(&case("box_pile.toml"), &[]).unwrap();
    let mass: f64 = scene.state.grains.mass.iter().sum();
    let min_radius = scene.state.grains.min_radius().unwrap();
    let overlap = largest_abs(&series.numbers("max_penetration"));
    assert!(overlap < 2e-2 * min_radius, "overlap {overlap:e} m");
    let times = series.numbers("t");
    let energy = series.numbers("kinetic_energy");
    let bound = 0.5 * mass * 0.02f64.powi(2);
    for (t, e) in times.iter().zip(&energy) {
        if *t >= 1.0 {
            assert!(
                *e < bound,
                "t = {t}: kinetic energy {e:e} J above {bound:e} J"
            );
        }
    }
    let weight = mass * G;
    let rows = times.iter().position(|t| *t >= 1.0).unwrap();
    let sum = |axis: &str| -> Vec<f64> {
        let columns: Vec<Vec<f64>> = ["floor", "left", "right"]
            .iter()
            .map(|w| series.numbers(&format!("wall.{w}.{axis}")))
            .collect();
        (rows..times.len())
            .map(|k| columns.iter().map(|c| c[k]).sum())
            .collect()
    };
    for (fy, fx) in sum("fy").iter().zip(sum("fx")) {
        assert!(
            (-fy - weight).abs() < 0.03 * weight,
            "walls carry {} N of {weight} N",
            -fy
        );
        assert!(fx.abs() < 0.01 * weight, "net sideways force {fx} N");
    }
}

/// Same case, same bits.
#[test]
fn rapier_is_deterministic() {
    let overrides = [RAPIER, "case.end_time=0.3", "case.vtk=false"];
    let (_, _, first) = run(&case("box_pile.toml"), &overrides, "rapier_twice_a");
    let (_, _, second) = run(&case("box_pile.toml"), &overrides, "rapier_twice_b");
    let read = |dir: &std::path::Path| std::fs::read(dir.join("series.csv")).unwrap();
    assert_eq!(read(&first), read(&second));
}

/// Rapier measures no residual and has no tolerance: its reports leave them out rather
/// than writing a placeholder. Every number in `summary.json` is finite, the only null
/// is the absent error, and no cell of `series.csv` is NaN.
#[test]
fn rapier_reports_hold_no_placeholder_numbers() {
    let overrides = [RAPIER, "case.end_time=0.2", "case.vtk=false"];
    let (summary, _, out) = run(&case("box_pile.toml"), &overrides, "rapier_finite");
    assert!(summary.solver.max_residual.is_none() && summary.solver.tolerance.is_none());
    let text = std::fs::read_to_string(out.join("summary.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    check_finite(&json, "summary");
    assert!(json["solver"].get("tolerance").is_none(), "{text}");
    let series = std::fs::read_to_string(out.join("series.csv")).unwrap();
    for (row, line) in series.lines().enumerate().skip(1) {
        for cell in line.split(',') {
            let lower = cell.to_ascii_lowercase();
            assert!(
                !lower.contains("nan") && !lower.contains("inf"),
                "row {row}: {line}"
            );
        }
    }
}

fn check_finite(value: &serde_json::Value, path: &str) {
    match value {
        serde_json::Value::Null => assert!(path.ends_with(".error"), "{path} is null"),
        serde_json::Value::Number(n) => {
            let x = n.as_f64().unwrap();
            assert!(x.is_finite(), "{path} = {x}");
        }
        serde_json::Value::Array(items) => {
            for (k, item) in items.iter().enumerate() {
                check_finite(item, &format!("{path}[{k}]"));
            }
        }
        serde_json::Value::Object(fields) => {
            for (key, field) in fields {
                check_finite(field, &format!("{path}.{key}"));
            }
        }
        _ => {}
    }
}

fn check(overrides: &[&str]) -> (Option<i32>, String) {
    let mut command = Command::new(env!("CARGO_BIN_EXE_sablier"));
    command.arg("check").arg(case("inclined_plane.toml"));
    for o in overrides {
        command.arg("--set").arg(o);
    }
    let output = command.output().expect("sablier runs");
    (
        output.status.code(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

#[test]
fn rapier_parameters_are_checked() {
    let (code, stderr) = check(&[RAPIER]);
    assert_eq!(code, Some(0), "{stderr}");
    for (set, key) in [
        ("contact.rapier.substep=4", "contact.rapier.substep"),
        ("contact.rapier.substeps=0", "contact.rapier.substeps"),
        (
            "contact.rapier.natural_frequency=-1",
            "contact.rapier.natural_frequency",
        ),
        ("contact.rapier.length_unit=0", "contact.rapier.length_unit"),
        (
            "contact.rapier.normalized_max_corrective_velocity=nan",
            "contact.rapier.normalized_max_corrective_velocity",
        ),
    ] {
        // Checked whether rapier is the chosen solver or not.
        for solver in [RAPIER, "contact.solver=\"nscd\""] {
            let (code, stderr) = check(&[solver, set]);
            assert_eq!(code, Some(2), "{set}: {stderr}");
            assert!(stderr.contains(key), "{set}: {stderr}");
        }
    }
}
