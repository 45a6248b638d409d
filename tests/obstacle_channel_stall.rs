//! The dry obstacle channel at v_e = 0.1 m/s, seed 0 (`cases/obstacle_channel_dry.toml`),
//! the case whose contact solve stalled at t = 0.81 s (docs/validation.md): a grain held
//! at `hold_below` froze its overlaps with a mobile neighbour wedged against another held
//! grain, and a contact law that removes every overlap within the step could not satisfy
//! both (residual 4.5e-6 m against the tolerance 3e-6 m at every retried dt). Overlaps
//! within the slop now stay in place (`plugins/nscd/src/contacts.rs`), and the run goes
//! on with no overlap above the tolerance.

mod common;

use common::{case, run};

#[test]
fn the_fast_dry_channel_runs_past_its_old_stall() {
    let (summary, series, _) = run(
        &case("obstacle_channel_dry.toml"),
        &[
            "scenario.speed=0.1",
            "case.end_time=1.2",
            "case.output_every=0.1",
            "case.vtk=false",
        ],
        "obstacle_channel_stall",
    );
    assert_eq!(summary.status, "completed", "{:?}", summary.error);
    assert!((summary.simulated_time - 1.2).abs() < 1e-9);
    assert_eq!(summary.grains_lost, 0);
    let tolerance = summary.solver.tolerance.expect("NSCD has a tolerance");
    for (t, p) in series
        .numbers("t")
        .iter()
        .zip(series.numbers("max_penetration"))
    {
        assert!(
            p <= tolerance,
            "t = {t}: overlap {p:e} m above {tolerance:e} m"
        );
    }
    // Every output row counts the 470 grains, in the channel or waiting for room.
    for (inside, parked) in series
        .numbers("channel.in_channel")
        .iter()
        .zip(series.numbers("channel.parked"))
    {
        assert_eq!(inside + parked, 470.0);
    }
}
