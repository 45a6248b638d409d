//! The reused-LU path (GMRES preconditioned by an earlier Jacobian's LU) against the
//! direct path (a fresh f64 LU per Newton iteration): the same fields after a run with
//! a sudden change of dt and of the lid speed, a stale LU refreshed, the same bits
//! twice, and the linear-solve keys validated.

use super::common;

use crate::boundary::VelocityCondition;
use crate::plugin::FemFluid;
use sablier_framework::Vec2;

/// A 24 × 24 cavity at Re = 100 with one Newton step per time step, so that every
/// linear solve's error stays in the fields, and the given `[fluid]` keys.
fn cavity(keys: &[(&str, toml::Value)]) -> FemFluid {
    let mut keys = keys.to_vec();
    keys.insert(0, ("newton_iterations", 1.into()));
    common::cavity_24(&keys)
}

fn direct() -> FemFluid {
    cavity(&[
        ("jacobian_reuse", false.into()),
        ("lu_precision", "double".into()),
    ])
}

/// What a run of steps did, per step: factorisations and GMRES iterations.
#[derive(Debug, Default, PartialEq)]
struct Log {
    factorisations: Vec<usize>,
    krylov_iterations: Vec<usize>,
}

/// 12 steps of dt = 0.1, then 3 of dt = 0.002 (the mass term ρ/dt 50 times larger),
/// then 3 with the lid at twice the speed (that changes the residual of the lid rows,
/// not J: GMRES absorbs it without a new LU).
fn run(fluid: &mut FemFluid) -> Log {
    let mut log = Log::default();
    let mut step = |fluid: &mut FemFluid, dt: f64| {
        let report = fluid.solver.step(dt).expect("a step");
        log.factorisations.push(report.factorisations);
        log.krylov_iterations.push(report.krylov_iterations);
    };
    for _ in 0..12 {
        step(fluid, 0.1);
    }
    for _ in 0..3 {
        step(fluid, 0.002);
    }
    for condition in &mut fluid.solver.conditions.velocity {
        if let VelocityCondition::Fixed(value) = condition {
            *value *= 2.0;
        }
    }
    for _ in 0..3 {
        step(fluid, 0.002);
    }
    log
}

/// Largest velocity difference relative to the largest velocity, and the same for p.
fn difference(a: &FemFluid, b: &FemFluid) -> f64 {
    let (fa, fb) = (&a.solver.fields, &b.solver.fields);
    let du = fa
        .velocity
        .iter()
        .zip(&fb.velocity)
        .map(|(x, y)| (x - y).abs().max());
    let dp = fa
        .pressure
        .iter()
        .zip(&fb.pressure)
        .map(|(x, y)| (x - y).abs());
    let u = fb
        .velocity
        .iter()
        .map(|v| v.abs().max())
        .fold(0.0, f64::max);
    let p = fb.pressure.iter().map(|v| v.abs()).fold(0.0, f64::max);
    (du.fold(0.0, f64::max) / u).max(dp.fold(0.0, f64::max) / p)
}

#[test]
fn reuse_gives_the_direct_solution_and_refreshes_a_stale_lu() {
    let mut reference = direct();
    let reference_log = run(&mut reference);
    assert!(reference_log.factorisations.iter().all(|&f| f == 1));
    assert!(reference_log.krylov_iterations.iter().all(|&k| k == 0));

    for precision in ["single", "double"] {
        let mut reused = cavity(&[("lu_precision", precision.into())]);
        let log = run(&mut reused);
        let gap = difference(&reused, &reference);
        eprintln!("{precision}: {log:?}, gap {gap:.2e}");
        // Each of 18 solves leaves ‖J δ + r‖ ≤ 1e-10 ‖r‖; the direct solve's own
        // round-off is about 1e-13.
        assert!(
            gap < 1e-9,
            "{precision}: reuse differs from direct by {gap:.2e}"
        );
        // The LU was reused on most steps of dt = 0.1 ...
        let reused_steps = log.factorisations[1..12]
            .iter()
            .filter(|&&f| f == 0)
            .count();
        assert!(reused_steps >= 8, "{precision}: {log:?}");
        // ... and refreshed when dt dropped 50-fold: GMRES on the stale LU ran to its
        // cap of 10 first.
        assert!(log.factorisations[12] >= 1, "{precision}: {log:?}");
        assert!(log.krylov_iterations[12] >= 10, "{precision}: {log:?}");
        // Same case, same thread count: the same bits.
        let mut again = cavity(&[("lu_precision", precision.into())]);
        assert_eq!(run(&mut again), log);
        assert!(
            again.solver.fields.velocity == reused.solver.fields.velocity
                && again.solver.fields.pressure == reused.solver.fields.pressure,
            "{precision}: not the same bits"
        );
    }

    // The comparison would catch a Krylov solve stopped early: at 1e-4 the fields
    // drift from the direct ones by more than the bound above.
    let mut loose = cavity(&[("krylov_tolerance", 1e-4.into())]);
    run(&mut loose);
    let gap = difference(&loose, &reference);
    eprintln!("krylov_tolerance 1e-4: gap {gap:.2e}");
    assert!(
        gap > 1e-9,
        "a loose Krylov tolerance went unnoticed: {gap:.2e}"
    );
}

/// Each column ordering's direct solves give the same fields to round-off; a wrong
/// permutation or a lost node block would not.
#[test]
fn every_column_ordering_gives_the_same_direct_solution() {
    let mut reference = direct();
    run(&mut reference);
    for ordering in ["colamd", "nested-dissection"] {
        let mut other = cavity(&[
            ("jacobian_reuse", false.into()),
            ("lu_precision", "double".into()),
            ("lu_ordering", ordering.into()),
        ]);
        run(&mut other);
        let gap = difference(&other, &reference);
        eprintln!("{ordering}: gap {gap:.2e}");
        assert!(
            gap < 1e-11,
            "{ordering} differs from node-colamd by {gap:.2e}"
        );
    }
}

/// With one Newton step per time step the first correction is the last:
/// `first_krylov_tolerance` is not used, and the bits are those of the default.
#[test]
fn one_newton_step_solves_to_the_krylov_tolerance() {
    let mut reference = cavity(&[]);
    let log = run(&mut reference);
    let mut loose_first = cavity(&[("first_krylov_tolerance", 1e-2.into())]);
    assert_eq!(run(&mut loose_first), log);
    assert!(loose_first.solver.fields.velocity == reference.solver.fields.velocity);
}

#[test]
fn bad_linear_solve_keys_are_refused_by_name() {
    let cases: [(&str, toml::Value); 8] = [
        ("krylov_tolerance", 0.0.into()),
        ("first_krylov_tolerance", 1.0.into()),
        ("krylov_tolerance", 1.0.into()),
        ("krylov_tolerance", f64::NAN.into()),
        ("max_krylov_iterations", 0.into()),
        ("max_krylov_iterations", 1001.into()),
        ("lu_precision", "half".into()),
        ("lu_ordering", "metis".into()),
    ];
    for (key, value) in cases {
        let table = common::fluid_table("cavity.toml", |fluid| {
            fluid.insert(key.into(), value.clone());
        });
        let error = FemFluid::from_params(&table, Vec2::zeros(), &common::case_path(""))
            .err()
            .unwrap_or_else(|| panic!("{key} = {value} accepted"));
        assert_eq!(
            error.key.as_deref(),
            Some(format!("fluid.{key}").as_str()),
            "{error:?}"
        );
    }
}

/// With a cap of one GMRES iteration, f32 factors never reach 1e-10 (one iteration on
/// a fresh f32 LU leaves about the f32 round-off times the condition number): every
/// solve then falls back on f64 factors, and the fields still are the direct ones.
#[test]
fn single_precision_falls_back_on_double_factors() {
    let mut reference = direct();
    let mut fallback = cavity(&[("max_krylov_iterations", 1.into())]);
    for _ in 0..4 {
        reference.solver.step(0.1).expect("a step");
        let report = fallback.solver.step(0.1).expect("a step");
        // The stale f64 LU (one GMRES iteration), or nothing before the first step,
        // then a fresh f32 LU (one iteration), then a fresh f64 LU.
        assert!(report.factorisations == 2, "{report:?}");
        assert!(report.krylov_iterations <= 2, "{report:?}");
    }
    let gap = difference(&fallback, &reference);
    assert!(gap < 1e-12, "fallback differs from direct by {gap:.2e}");
}
