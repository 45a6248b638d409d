//! The rotating drum's regime with growing Froude number (seed section 3, ORACLES.md §2):
//! rolling or cascading at Fr ≈ 0.01, cataracting in 0.6–1.0, centrifuging above
//! Fr_c = (1 − f)^(−1/2) ≈ 1.41 at fill 0.5. The seed's drum (R = 11 cm, μ = 1, fill 0.5)
//! with grains of 4 ± 0.2 mm instead of 1.5 mm, so that CI runs it in seconds.

mod common;

use common::{case, run};

/// Regimes of the rows at t ≥ `settled`, after running to `end` at `froude`.
fn regimes(froude: f64, end: f64, settled: f64) -> Vec<String> {
    let (summary, series, _) = run(
        &case("rotating_drum.toml"),
        &[
            &format!("scenario.froude={froude}"),
            "scenario.grain_radius=0.004",
            "scenario.grain_radius_std=0.0002",
            &format!("case.end_time={end}"),
            "case.output_every=0.25",
            "contact.warm_start=true",
        ],
        &format!("drum_fr_{froude}"),
    );
    assert_eq!(summary.grains_lost, 0, "no grain leaves the drum");
    let times = series.numbers("t");
    series
        .texts("regime")
        .into_iter()
        .zip(times)
        .filter(|(_, t)| *t >= settled - 1e-9)
        .map(|(r, _)| r)
        .collect()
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

#[test]
fn drum_at_fr_2_centrifuges() {
    let observed = regimes(2.0, 2.5, 2.0);
    assert!(
        observed.iter().all(|r| r == "centrifuging"),
        "Fr = 2: {observed:?}"
    );
}
