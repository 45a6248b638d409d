//! The rotating drum's regime with growing Froude number (seed section 3, docs/physics.md):
//! rolling or cascading at Fr ≈ 0.01, cataracting in 0.6–1.0, centrifuging above
//! Fr_c = (1 − f)^(−1/2) ≈ 1.41 at fill 0.5. The seed's drum (R = 11 cm, μ = 1, fill 0.5)
//! with grains of 4 ± 0.2 mm instead of 1.5 mm, so that CI runs it in seconds.

mod common;

use common::{case, run};

/// Regimes and overlaps of the rows at t ≥ `settled`, after running to `end` at
/// `froude`, and the contact tolerance.
fn settled_rows(froude: f64, end: f64, settled: f64) -> (Vec<String>, Vec<f64>, f64) {
    let (summary, series, _) = run(
        &case("rotating_drum.toml"),
        &[
            &format!("scenario.froude={froude}"),
            "scenario.grain_radius=0.004",
            "scenario.grain_radius_std=0.0002",
            &format!("case.end_time={end}"),
            &format!(
                "case.output_every={}",
                if froude < 1e-3 { 1.0 } else { 0.25 }
            ),
            "contact.nscd.warm_start=true",
            // The solver's default, 1e-4 of the smallest radius (3.5 mm), not the case's.
            "contact.nscd.tolerance=3.5e-7",
        ],
        &format!("drum_fr_{froude}"),
    );
    assert_eq!(summary.grains_lost, 0, "no grain leaves the drum");
    // Rows are in time order: keep those from the first at or after `settled`.
    let first = series
        .numbers("t")
        .iter()
        .position(|t| *t >= settled - 1e-9)
        .expect("rows after settling");
    let regimes = series.texts("regime").split_off(first);
    let overlaps = series.numbers("max_penetration").split_off(first);
    (
        regimes,
        overlaps,
        summary.solver.tolerance.expect("NSCD has a tolerance"),
    )
}

fn regimes(froude: f64, end: f64, settled: f64) -> Vec<String> {
    settled_rows(froude, end, settled).0
}

/// Slumping: the bed rides with the drum, then avalanches, and between avalanches it
/// rests in the drum's frame. Output rows of 1 s span an avalanche cycle.
#[test]
fn slowest_drum_slumps() {
    let observed = regimes(1e-4, 4.0, 1.0);
    assert!(
        observed.iter().all(|r| r == "slumping"),
        "Fr = 1e-4: {observed:?}"
    );
}

#[test]
fn slow_drum_rolls() {
    let observed = regimes(0.01, 2.0, 1.0);
    assert!(
        observed.iter().all(|r| r == "rolling" || r == "cascading"),
        "Fr = 0.01: {observed:?}"
    );
}

#[test]
fn drum_at_fr_0_8_cataracts() {
    let observed = regimes(0.8, 2.0, 1.0);
    assert!(
        observed.iter().all(|r| r == "cataracting"),
        "Fr = 0.8: {observed:?}"
    );
}

/// The centrifuged ring turns with the wall without sinking into it: the concave
/// wall's drift v_t² dt² / (2R) per step (1e-5 m here, 30 times the tolerance) is
/// part of the contact's gap.
#[test]
fn drum_at_fr_2_centrifuges() {
    let (observed, overlaps, tolerance) = settled_rows(2.0, 2.5, 2.0);
    assert!(
        observed.iter().all(|r| r == "centrifuging"),
        "Fr = 2: {observed:?}"
    );
    assert!(
        overlaps.iter().all(|p| *p <= tolerance),
        "overlaps {overlaps:?} above {tolerance:e} m"
    );
}
