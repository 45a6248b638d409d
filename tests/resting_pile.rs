//! A settled pile stays at rest: kinetic energy decays and stays at the level the
//! contact tolerance allows, and no overlap exceeds the tolerance.

mod common;

use common::{case, run};

#[test]
fn resting_pile_stays_at_rest() {
    let (summary, series, _) = run(&case("box_pile.toml"), &[], "resting_pile");
    assert_eq!(summary.grains_lost, 0);
    let tolerance: f64 = 1e-7; // contact.nscd.tolerance of box_pile.toml
    let dt = 1e-3; // case.dt_max
    let times = series.numbers("t");
    let energy = series.numbers("kinetic_energy");
    let penetration = series.numbers("max_penetration");
    let (_, scene) = sablier::load_case(&case("box_pile.toml"), &[]).unwrap();
    let mass: f64 = scene.state.grains.mass.iter().sum();
    // Velocities within ten times the velocity the tolerance leaves, tol / dt.
    let bound = 0.5 * mass * (10.0 * tolerance / dt).powi(2);
    let peak = energy.iter().copied().fold(0.0, f64::max);
    assert!(
        peak > 1e3 * bound,
        "the pile must first fall and settle (peak {peak:e} J)"
    );
    for ((t, e), p) in times.iter().zip(&energy).zip(&penetration) {
        if *t >= 0.5 {
            assert!(
                *e < bound,
                "t = {t}: kinetic energy {e:e} J above {bound:e} J"
            );
        }
        assert!(
            *p <= tolerance,
            "t = {t}: overlap {p:e} m above the tolerance {tolerance:e} m"
        );
    }
    // At rest the walls together carry the weight (momentum balance), averaged over the
    // last output interval.
    let weight = mass * 9.81;
    let last = |name: &str| series.numbers(name).last().copied().unwrap();
    let carried = -(last("wall.floor.fy") + last("wall.left.fy") + last("wall.right.fy"));
    assert!(
        (carried - weight).abs() < 0.01 * weight,
        "walls carry {carried} N of {weight} N"
    );
    let sideways = last("wall.floor.fx") + last("wall.left.fx") + last("wall.right.fx");
    assert!(
        sideways.abs() < 0.01 * weight,
        "net horizontal force {sideways} N"
    );
}
