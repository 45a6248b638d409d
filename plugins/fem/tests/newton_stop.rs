//! Newton's stop on the contraction estimate (`newton_error_estimate`) against waiting
//! for a correction below the tolerance: the same fields to far below the tolerance,
//! in fewer iterations, on a lid-driven cavity at Re = 100.

mod common;

use sablier_fem::plugin::FemFluid;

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
