//! Stability stress tests (issue 3): the scenes of `cases/stress/`, reduced for CI through
//! `--set` (the full sizes run in `benches/pareto.rs`). Each run must reach its end time
//! (the framework stops a run whose solve does not converge after its retries, or whose
//! overlap passes half the smallest radius) with no NaN, no grain lost or outside its box,
//! no overlap above the contact tolerance and no energy gained without a source.
//!
//! The bounds come from what the NSCD solve guarantees. With `convergence = "verified"`
//! no contact's local solve at the final velocities would correct more than the tolerance
//! δ (a length), so no overlap exceeds δ and each contact's relative velocity is right to
//! δ/dt. Along a chain of `layers` grains those errors add: a grain at the top may move at
//! `layers` δ/dt, and the chain's height may be off by `layers` δ. Hence, for a scene of
//! mass M under gravity g:
//! - kinetic energy at rest ≤ ½ M (layers δ / dt)²;
//! - total energy E = kinetic + M g·y never rises above an earlier value by more than
//!   M g layers δ + ½ M (layers δ / dt_min)² (the pile lifted by its overlaps, plus the
//!   kinetic energy the tolerance allows). Contacts are perfectly inelastic and the
//!   semi-implicit Euler step loses ½ m g² dt² per free-flight step, so nothing else may
//!   raise E.
//!
//! What each guards against: a solve that stops unconverged (`max_iterations = 1`, or the
//! default cap of 2000 sweeps on the 1:1000 mass ratio) makes the run stop with
//! NotConverged, which fails `run`; a solver that accepted such a solve would leave
//! overlaps far above δ (grains sink into each other and through walls, MigFlow's failure
//! in the dropped block) and inject energy when it pushes them apart. A step that did not
//! adapt would move grains 0.5 s × v through the floor with dt_max = 1 s.

mod common;

use common::{Series, case, run_keeping_state};
use sablier::framework::Simulation;
use sablier::framework::output::Summary;

/// A contact model, the overrides that select it, the overlap δ it promises, and the
/// checks it is known to fail. Rapier joins this list once merged.
struct Model {
    name: &'static str,
    overrides: &'static [&'static str],
    /// δ (m) from a finished run; NSCD: its contact tolerance.
    allowance: fn(&Summary, &Simulation) -> f64,
    /// (scene, text of the failed check): the test asserts that the model fails that
    /// way, so that a fix shows up as a failing test to update.
    known_limits: &'static [(&'static str, &'static str)],
}

const MODELS: &[Model] = &[
    Model {
        name: "nscd",
        overrides: &["contact.solver=nscd"],
        allowance: |summary, _| summary.solver.tolerance.expect("NSCD has a tolerance"),
        known_limits: &[],
    },
    // rapier has no convergence tolerance: its soft contacts overlap by 0.5–1.3 % of a
    // radius on the plane and the pile at its defaults (docs/physics.md, rapier),
    // so δ is taken as 1 % of the smallest radius.
    Model {
        name: "rapier",
        overrides: &["contact.solver=rapier"],
        allowance: |_, sim| 0.01 * sim.state.grains.min_radius().expect("grains"),
        // Known limits of the baseline at its defaults, each the first check it fails
        // (docs/physics.md): overlaps of 1.1 % (shot) and 1.8 % (dt_max = 1 s) of
        // r_min; a grain of the 1:1000 bed pushed 0.14 mm into the floor and one of the
        // resting pile 0.03 mm into a wall; the stack of 100 gains 7.8 J and throws 5
        // grains out of the domain within 1 s. (The dropped block of 500 passes.)
        known_limits: &[
            ("mass_ratio", "left its box"),
            ("shot_into_pile", "overlap"),
            ("stack_100", "grains lost"),
            ("large_dt", "overlap"),
            ("resting_pile", "left its box"),
        ],
    },
];

/// Runs `checks` for `model` on `scene`; where the model has a known limit there, asserts
/// that the checks fail with its text instead.
fn guarded(model: &Model, scene: &str, checks: impl FnOnce() + std::panic::UnwindSafe) {
    let limit = model.known_limits.iter().find(|(s, _)| *s == scene);
    let Some((_, text)) = limit else {
        return checks();
    };
    let failure = std::panic::catch_unwind(checks).expect_err("the known limit is gone");
    let message = failure
        .downcast_ref::<String>()
        .cloned()
        .or_else(|| failure.downcast_ref::<&str>().map(|m| m.to_string()))
        .unwrap_or_default();
    assert!(
        message.contains(text),
        "{} {scene}: expected a failure containing {text:?}, got {message:?}",
        model.name
    );
}

/// What a scene must satisfy beyond the common checks.
struct Expect {
    /// Grains in the deepest contact chain (upper estimate).
    layers: f64,
    /// From this time on the scene is at rest.
    rest_from: Option<f64>,
    /// The box the grains must stay in, walls included: [x_min, y_min, x_max, y_max].
    bounds: [f64; 4],
}

/// A finished run and what the checks need of it.
struct Outcome {
    summary: Summary,
    series: Series,
    sim: Simulation,
    /// The overlap the model promises (m).
    delta: f64,
}

fn run_scene(file: &str, model: &Model, overrides: &[&str]) -> Outcome {
    let label = format!("stress_{}_{}", model.name, file.trim_end_matches(".toml"));
    run_scene_as(&label, file, model, overrides)
}

/// `run_scene` into the output folder `label`, for a second run of one scene.
fn run_scene_as(label: &str, file: &str, model: &Model, overrides: &[&str]) -> Outcome {
    let mut all: Vec<&str> = model.overrides.to_vec();
    all.extend_from_slice(overrides);
    let path = case(&format!("stress/{file}"));
    let (summary, series, _, sim) = run_keeping_state(&path, &all, label);
    let delta = (model.allowance)(&summary, &sim);
    Outcome {
        summary,
        series,
        sim,
        delta,
    }
}

fn total_mass(sim: &Simulation) -> f64 {
    let grains = &sim.state.grains;
    (0..grains.len())
        .filter(|&i| !grains.fixed[i])
        .map(|i| grains.mass[i])
        .sum()
}

/// The checks every stress scene must pass.
fn check_common(name: &str, run: &Outcome, expect: &Expect) {
    let (summary, series, sim) = (&run.summary, &run.series, &run.sim);
    assert_eq!(summary.status, "completed", "{name}: {:?}", summary.error);
    let end_time = sim.settings.end_time;
    assert!(
        (summary.simulated_time - end_time).abs() < 1e-9 * end_time,
        "{name}: stopped at {} s of {end_time} s",
        summary.simulated_time
    );
    for (k, column) in series.header.iter().enumerate() {
        for row in &series.rows {
            // A solver that measures no residual (rapier) leaves that cell empty.
            if column == "residual" && summary.solver.tolerance.is_none() && row[k].is_empty() {
                continue;
            }
            let value: f64 = row[k].parse().unwrap_or(f64::NAN);
            assert!(value.is_finite(), "{name}: {column} = {}", row[k]);
        }
    }
    assert_eq!(summary.grains_lost, 0, "{name}: grains lost");
    assert!(series.numbers("grains_lost").iter().all(|&n| n == 0.0));
    let tolerance = run.delta;
    assert!(tolerance > 0.0, "{name}: the model promises an overlap");
    let grains = &sim.state.grains;
    let [x_min, y_min, x_max, y_max] = expect.bounds;
    for i in 0..grains.len() {
        let (p, r) = (grains.position[i], grains.radius[i]);
        let inside = p.x - r >= x_min - tolerance
            && p.x + r <= x_max + tolerance
            && p.y - r >= y_min - tolerance
            && p.y + r <= y_max + tolerance;
        assert!(inside, "{name}: grain {i} at {p:?} (r = {r}) left its box");
    }
    for (t, p) in series
        .numbers("t")
        .iter()
        .zip(series.numbers("max_penetration"))
    {
        assert!(
            p <= tolerance * (1.0 + 1e-6),
            "{name}: t = {t}: overlap {p:e} m above the tolerance {tolerance:e} m"
        );
    }
    check_energy(name, run, expect, tolerance);
}

/// Total energy never rises above an earlier value by more than the tolerance allows,
/// and at rest the kinetic energy stays below ½ M (layers δ / dt)².
fn check_energy(name: &str, run: &Outcome, expect: &Expect, tolerance: f64) {
    let series = &run.series;
    let mass = total_mass(&run.sim);
    let g = run.sim.state.gravity.norm();
    let times = series.numbers("t");
    let kinetic = series.numbers("kinetic_energy");
    let potential = series.numbers("potential_energy");
    let dt = series.numbers("dt");
    let dt_min = dt.iter().skip(1).copied().fold(f64::INFINITY, f64::min);
    let chain = expect.layers * tolerance;
    let slack = mass * g * chain + 0.5 * mass * (chain / dt_min).powi(2);
    let mut lowest = f64::INFINITY;
    for k in 0..times.len() {
        let energy = kinetic[k] + potential[k];
        lowest = lowest.min(energy);
        assert!(
            energy - lowest <= slack,
            "{name}: t = {}: energy {energy:e} J rose {:e} J above an earlier {lowest:e} J (bound {slack:e} J)",
            times[k],
            energy - lowest
        );
        if expect.rest_from.is_some_and(|t| times[k] >= t) {
            let bound = 0.5 * mass * (chain / dt[k]).powi(2);
            assert!(
                kinetic[k] <= bound,
                "{name}: t = {}: kinetic energy {:e} J above {bound:e} J at rest",
                times[k],
                kinetic[k]
            );
        }
    }
}

/// Net force of the grains on all walls, averaged over the rows whose output interval
/// lies after `from`. (A row holds the mean force since the previous row: the row at
/// t = from + round-off covers the interval before `from`, when the bed may still move.)
fn mean_wall_force(run: &Outcome, from: f64) -> [f64; 2] {
    let times = run.series.numbers("t");
    let after = |k: usize| k > 0 && times[k - 1] >= from - 1e-9;
    let mut sum = [0.0, 0.0];
    for wall in &run.sim.state.walls {
        for (axis, total) in ["fx", "fy"].iter().zip(sum.iter_mut()) {
            let forces = run.series.numbers(&format!("wall.{}.{axis}", wall.name));
            *total += (0..forces.len())
                .filter(|&k| after(k))
                .map(|k| forces[k])
                .sum::<f64>();
        }
    }
    let rows = (0..times.len()).filter(|&k| after(k)).count();
    [sum[0] / rows as f64, sum[1] / rows as f64]
}

/// At rest the walls carry the weight: over a window T the momentum changes by at most
/// 2 √(2 M K) with K the kinetic-energy bound at rest, so |F − M g| ≤ 2 √(2 M K) / T.
fn check_weight_carried(name: &str, run: &Outcome, from: f64, layers: f64) {
    let mass = total_mass(&run.sim);
    let weight = mass * run.sim.state.gravity.norm();
    let tolerance = run.delta;
    let window = run.sim.settings.end_time - from;
    let times = run.series.numbers("t");
    let dt_min = (run.series.numbers("dt").iter().zip(&times))
        .filter(|(_, t)| **t > from)
        .map(|(dt, _)| *dt)
        .fold(f64::INFINITY, f64::min);
    let kinetic = 0.5 * mass * (layers * tolerance / dt_min).powi(2);
    let bound = 2.0 * (2.0 * mass * kinetic).sqrt() / window;
    let [fx, fy] = mean_wall_force(run, from);
    assert!(
        (-fy - weight).abs() <= bound,
        "{name}: walls carry {} N of the weight {weight} N (bound {bound:e} N)",
        -fy
    );
    assert!(fx.abs() <= bound, "{name}: net sideways force {fx} N");
}

#[test]
fn dropped_block_stays_in_its_box() {
    for model in MODELS {
        guarded(model, "drop_block", || {
            // 500 grains: 10 rows of 50 (the benchmark drops all 40 rows).
            let run = run_scene("drop_block.toml", model, &["generate[0].count=500"]);
            let expect = Expect {
                layers: 10.0,
                rest_from: Some(0.8),
                bounds: [0.0, 0.0, 0.4, 1.0],
            };
            check_common(&format!("{} drop block", model.name), &run, &expect);
            // The block fell the full half metre before it hit the floor.
            let peak = run
                .series
                .numbers("max_speed")
                .into_iter()
                .fold(0.0, f64::max);
            assert!(
                peak > 0.9 * (2.0 * 9.81 * 0.5f64).sqrt(),
                "peak speed {peak}"
            );
        });
    }
}

#[test]
fn mass_ratio_of_a_thousand_holds() {
    for model in MODELS {
        guarded(model, "mass_ratio", || {
            let run = run_scene("mass_ratio.toml", model, &["case.end_time=0.5"]);
            let expect = Expect {
                layers: 4.0,
                rest_from: Some(0.3),
                bounds: [0.0, 0.0, 0.1101, 0.15],
            };
            let name = format!("{} mass ratio", model.name);
            check_common(&name, &run, &expect);
            check_weight_carried(&name, &run, 0.3, expect.layers);
            // The heavy grains rest on the three light rows (top near 4.5 r): none sank.
            let grains = &run.sim.state.grains;
            let light = grains.mass.iter().copied().fold(f64::INFINITY, f64::min);
            for i in 0..grains.len() {
                if grains.mass[i] > 100.0 * light && grains.position[i].x < 0.1 {
                    assert!(
                        grains.position[i].y > 4.0 * grains.radius[i],
                        "{name}: heavy grain {i} at {:?} sank through the light bed",
                        grains.position[i]
                    );
                }
            }
        });
    }
}

#[test]
fn shot_at_fifty_metres_per_second_into_a_pile() {
    for model in MODELS {
        guarded(model, "shot_into_pile", || {
            let run = run_scene("shot_into_pile.toml", model, &["case.end_time=0.2"]);
            let expect = Expect {
                layers: 10.0,
                rest_from: None,
                bounds: [0.0, 0.0, 0.3, 0.3],
            };
            let name = format!("{} shot", model.name);
            check_common(&name, &run, &expect);
            // The shot hit the pile: inelastic contacts took most of its 245 J.
            let kinetic = run.series.numbers("kinetic_energy");
            assert!(
                kinetic[0] > 240.0 && kinetic[4] < 0.1 * kinetic[0],
                "{kinetic:?}"
            );
        });
    }
}

#[test]
fn stack_of_a_hundred_carries_its_weight() {
    for model in MODELS {
        guarded(model, "stack_100", || {
            // Gauss–Seidel alone (the case turns the polish on; the next test runs it).
            let run = run_scene("stack_100.toml", model, &["contact.nscd.polish=off"]);
            let expect = Expect {
                layers: 100.0,
                rest_from: Some(0.0),
                bounds: [-0.00505, 0.0, 0.00505, 2.0],
            };
            let name = format!("{} stack of 100", model.name);
            check_common(&name, &run, &expect);
            // Oracle: the walls carry N m g, all of it on the floor: the column stands
            // straight, clear of the side walls.
            check_weight_carried(&name, &run, 0.1, expect.layers);
            for wall in ["left", "right"] {
                for axis in ["fx", "fy"] {
                    let forces = run.series.numbers(&format!("wall.{wall}.{axis}"));
                    assert!(
                        forces.iter().all(|f| *f == 0.0),
                        "{name}: {wall} {forces:?}"
                    );
                }
            }
        });
    }
}

/// The same stack with NSCD's active-set polish after every converged solve: the
/// floor carries N m g to round-off at every output and the column is at rest, where
/// Gauss–Seidel alone lets it breathe within its tolerance (floor force within 4 %,
/// kinetic energy up to 1e-3 J). The polish is exact once Gauss–Seidel has found the
/// active set; symmetric sweeps, which carry the weight down the column as well as the
/// floor's reaction up, find it by t = 0.05 s (forward sweeps only by 0.3 s).
#[test]
fn stack_of_a_hundred_polished_is_exact() {
    let model = &MODELS[0];
    assert_eq!(model.name, "nscd");
    let run = run_scene_as(
        "stress_nscd_polished_stack_100",
        "stack_100.toml",
        model,
        &[
            "contact.nscd.polish=always",
            "contact.nscd.sweeps=symmetric",
        ],
    );
    let expect = Expect {
        layers: 100.0,
        rest_from: Some(0.0),
        bounds: [-0.00505, 0.0, 0.00505, 2.0],
    };
    check_common("polished stack of 100", &run, &expect);
    let weight = total_mass(&run.sim) * 9.81;
    let times = run.series.numbers("t");
    let floor = run.series.numbers("wall.floor.fy");
    let energy = run.series.numbers("kinetic_energy");
    for ((t, fy), ke) in times.iter().zip(&floor).zip(&energy) {
        if *t < 0.1 {
            continue;
        }
        assert!(
            (fy + weight).abs() < 1e-9 * weight,
            "t = {t}: floor force {fy} against {weight}"
        );
        assert!(*ke < 1e-20, "t = {t}: kinetic energy {ke:.3e} J");
    }
}

#[test]
fn step_adapts_when_dt_max_is_one_second() {
    for model in MODELS {
        guarded(model, "large_dt", || {
            let run = run_scene(
                "large_dt.toml",
                model,
                &["generate[0].count=150", "case.end_time=1.0"],
            );
            let expect = Expect {
                layers: 15.0,
                rest_from: Some(1.0),
                bounds: [0.0, 0.0, 0.2, 0.5],
            };
            let name = format!("{} dt_max = 1 s", model.name);
            check_common(&name, &run, &expect);
            // The step stayed below half the alert distance over the fall speed plus what
            // gravity adds up to the next output time (0.5 s).
            let alert = run.sim.state.alert_distance;
            for (t, dt) in run.series.numbers("t").iter().zip(run.series.numbers("dt")) {
                assert!(
                    dt <= 0.5 * alert / (9.81 * 1e-3),
                    "{name}: t = {t}: mean dt {dt} s"
                );
            }
        });
    }
}

#[test]
fn resting_pile_neither_creeps_nor_jitters() {
    for model in MODELS {
        guarded(model, "resting_pile", || {
            // 30 s: 3000 steps of the pile at rest, enough for a creep at the velocity the
            // tolerance allows (δ/dt = 1.9e-5 m/s) to move grains by 0.2 r.
            let run = run_scene(
                "resting_pile.toml",
                model,
                &["case.end_time=30", "case.output_every=5"],
            );
            let expect = Expect {
                layers: 10.0,
                rest_from: Some(5.0),
                bounds: [0.0, 0.0, 0.2, 0.31],
            };
            let name = format!("{} resting pile", model.name);
            check_common(&name, &run, &expect);
            check_weight_carried(&name, &run, 5.0, expect.layers);
            check_no_creep(&name, &run, 5.0, expect.layers);
        });
    }
}

/// A creeping pile spreads and compacts, lowering its centre of mass without bound; at
/// rest the overlaps (≤ δ each) allow it to sit at most `layers` δ lower.
fn check_no_creep(name: &str, run: &Outcome, from: f64, layers: f64) {
    let mass = total_mass(&run.sim);
    let g = run.sim.state.gravity.norm();
    let times = run.series.numbers("t");
    let potential = run.series.numbers("potential_energy");
    let start = times.iter().position(|t| *t >= from).expect("rows at rest");
    let bound = mass * g * layers * run.delta;
    for k in start..times.len() {
        let sink = potential[start] - potential[k];
        assert!(
            sink.abs() <= bound,
            "{name}: t = {}: centre of mass moved by {:e} m (bound {:e} m)",
            times[k],
            sink / (mass * g),
            bound / (mass * g)
        );
    }
}
