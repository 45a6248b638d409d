//! Newton's stop on the contraction estimate (`newton_error_estimate`) against waiting
//! for a correction below the tolerance: the same fields to far below the tolerance,
//! in fewer iterations, on a lid-driven cavity at Re = 100; and the first correction
//! of each step solved loosely (`first_krylov_tolerance`).

use super::common;

use crate::plugin::FemFluid;

/// A 24 × 24 cavity, converged steps (at most 10 Newton iterations, tolerance 1e-8).
fn cavity(error_estimate: bool) -> FemFluid {
    common::cavity_24(&[
        ("newton_iterations", 10.into()),
        ("newton_error_estimate", error_estimate.into()),
    ])
}

/// Largest velocity difference relative to the largest velocity, and the same for p.
fn difference(a: &FemFluid, b: &FemFluid) -> f64 {
    let (fa, fb) = (&a.solver.fields, &b.solver.fields);
    let largest = |v: &mut dyn Iterator<Item = f64>| v.fold(0.0, f64::max);
    let du = largest(
        &mut fa
            .velocity
            .iter()
            .zip(&fb.velocity)
            .map(|(x, y)| (x - y).abs().max()),
    );
    let u = largest(&mut fb.velocity.iter().map(|x| x.abs().max()));
    let dp = largest(
        &mut fa
            .pressure
            .iter()
            .zip(&fb.pressure)
            .map(|(x, y)| (x - y).abs()),
    );
    let p = largest(&mut fb.pressure.iter().map(|x| x.abs()));
    (du / u).max(dp / p)
}

/// 15 steps of dt = 0.1 from rest. Stopping one iteration early on a loose estimate
/// (a correction of 1e-5 taken for converged) leaves differences near 1e-5; the
/// estimate's own bound is 1e-8, and quadratic convergence leaves far less.
#[test]
fn the_estimate_stops_earlier_at_the_same_fields() {
    let (mut estimate, mut waiting) = (cavity(true), cavity(false));
    let (mut fewer, mut more) = (0, 0);
    for step in 0..15 {
        fewer += estimate.solver.step(0.1).expect("a step").iterations;
        more += waiting.solver.step(0.1).expect("a step").iterations;
        let d = difference(&estimate, &waiting);
        assert!(d < 1e-10, "step {step}: fields differ by {d:.3e}");
    }
    assert!(
        fewer < more,
        "{fewer} iterations with the estimate, {more} without"
    );
}

/// The first correction of each step solved to 1e-6 against 1e-10 (the default), each
/// against a reference converged to 1e-12: the next iterations, solved to 1e-10, remove
/// the first one's error, and τ, held from the first iterate, moves by a millionth of
/// the first correction, so the fields stay within 1e-9 of the reference (measured:
/// 1.7e-10), in fewer GMRES iterations. At 1e-3 for the first solve they move by up to
/// 2.5e-7 through τ; every solve at 1e-3 leaves 1.7e-7, which this comparison catches.
#[test]
fn a_loose_first_correction_leaves_the_same_fields() {
    let with = |keys: &[(&str, toml::Value)]| {
        let mut all = vec![("newton_iterations", 30.into())];
        all.extend(keys.iter().cloned());
        common::cavity_24(&all)
    };
    let mut reference = with(&[
        ("newton_tolerance", 1e-12.into()),
        ("newton_error_estimate", false.into()),
        ("first_krylov_tolerance", 1e-10.into()),
    ]);
    let mut tight = with(&[]);
    let mut loose_first = with(&[("first_krylov_tolerance", 1e-6.into())]);
    let mut loose_all = with(&[("krylov_tolerance", 1e-3.into())]);
    let (mut fewer, mut more, mut worst_all) = (0, 0, 0.0f64);
    for step in 0..15 {
        reference.solver.step(0.1).expect("a step");
        more += tight.solver.step(0.1).expect("a step").krylov_iterations;
        fewer += loose_first
            .solver
            .step(0.1)
            .expect("a step")
            .krylov_iterations;
        loose_all.solver.step(0.1).expect("a step");
        let d = difference(&loose_first, &reference);
        assert!(d < 1e-9, "step {step}: fields off by {d:.3e}");
        worst_all = worst_all.max(difference(&loose_all, &reference));
    }
    eprintln!("GMRES {fewer} against {more}; every solve at 1e-3: off by {worst_all:.2e}");
    assert!(fewer < more, "{fewer} GMRES iterations against {more}");
    assert!(worst_all > 1e-8, "a loose last solve went unnoticed");
}
