//! A settled pile stays at rest: kinetic energy decays and stays at the level the
//! contact tolerance allows, and no overlap exceeds the tolerance.

mod common;

use common::{case, run};

#[test]
fn resting_pile_stays_at_rest() {
    let (summary, series, _) = run(&case("box_pile.toml"), &[], "resting_pile");
    assert_eq!(summary.grains_lost, 0);
    let tolerance: f64 = 1e-7; // contact.tolerance of box_pile.toml
    let dt = 1e-3; // case.dt_max
    let times = series.numbers("t");
    let energy = series.numbers("kinetic_energy");
    let penetration = series.numbers("max_penetration");
    // Total mass: 300 grains of ρ = 2500, r ≈ 2.5 mm (per unit depth).
    let mass = 300.0 * 2500.0 * std::f64::consts::PI * 2.5e-3f64.powi(2);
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
    // The floor carries the weight less what the side walls carry by friction.
    let weight = mass * 9.81;
    let floor = -series.numbers("wall.floor.fy").last().copied().unwrap();
    assert!(
        floor > 0.9 * weight && floor < 1.05 * weight,
        "floor carries {floor} N of {weight} N"
    );
}
