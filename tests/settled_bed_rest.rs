//! The settled bed of `cases/settled_bed.toml` (1 mm grains, solid fraction 0.77, fluid
//! step 1e-2 s) comes to rest, grains and fluid, for ρ_p / ρ_f = 1.1 and 1000 (issue
//! "coupling", Stability), at the defaults. Gauss–Seidel alone (`contact.nscd.newton =
//! false`) stops within its tolerance on every step and leaves the grains jiggling at
//! about tolerance / dt: 1.2e-5 m/s (ratio 1.1) and 4.6e-5 m/s with a kinetic energy
//! that grows (ratio 1000), at 2 s. The active-set polish fails on this hyperstatic
//! frictional bed (its state switches cycle), and the Newton solve of
//! `plugins/nscd/src/newton.rs` finishes those steps.
//!
//! The bed settles within about 1.3 to 1.6 s: a late rearrangement of a few grains
//! comes earlier or later with the trajectory (at ρ_p = 1105 the same code moves until
//! 1.55 s, and a jolt at 1.7e-7 m/s can follow at 1.5 s). The checks start at 1.4 s,
//! or later at the first output from which every grain stays below 1e-7 m/s (the end
//! check's speed), which must come by 2 s; a bed that jiggles at tolerance / dt never
//! gets there. From then on the kinetic energy must fall at every output. The fluid comes to rest more slowly,
//! its largest
//! speed falling by about e every 1.1 s: below 1e-6 m/s from 6.5 s (ratio 1.1) and
//! 8.7 s (ratio 1000). The runs are 8 s and 10 s, and the fluid is checked at their end.
//! (A box with 2 mm of clear water instead of 12 mm decays as slowly at ratio 1.1, so
//! the slow part is not the clear layer's viscous decay.)

mod common;

use common::{case, run};

/// The checks start no earlier than this, s: the bed is still settling before.
const SETTLING: f64 = 1.4;

/// The bed must have settled (every grain below `REST_SPEED` at every later output) by
/// this time, s.
const SETTLED_BY: f64 = 2.0;

/// The grain speed of a bed at rest, m/s.
const REST_SPEED: f64 = 1e-7;

/// The kinetic energy below which it is round-off of the solve at rest: in a 10 s run
/// at ratio 1.1 it fell at every output down to 4e-24 J (4.8 s), then wandered within a
/// factor of 2–3 below 1e-23 J; at ratio 1000 it fell at every output to 3e-28 J.
const FLOOR: f64 = 1e-19;

fn settled_bed_comes_to_rest(density: &str, end: &str, label: &str) {
    let overrides = [end, density];
    let (summary, series, _) = run(&case("settled_bed.toml"), &overrides, label);
    assert_eq!(summary.status, "completed", "{:?}", summary.error);
    assert_eq!(summary.grains_lost, 0);
    let times = series.numbers("t");
    let kinetic = series.numbers("kinetic_energy");
    let speed = series.numbers("max_speed");
    // The first output at SETTLING or later, and after the last one with a grain at
    // REST_SPEED or faster.
    let still_moving = (0..times.len())
        .rev()
        .find(|&k| speed[k] >= REST_SPEED)
        .map_or(0, |k| k + 1);
    let first_checked = times.partition_point(|&t| t < SETTLING - 1e-9);
    let settled = still_moving.max(first_checked);
    assert!(
        settled < times.len() && times[settled] <= SETTLED_BY + 1e-9,
        "{density}: grains still above {REST_SPEED:e} m/s after {SETTLED_BY} s (last at t = {})",
        times[settled.saturating_sub(1)]
    );
    let mut previous = f64::INFINITY;
    for k in settled..times.len() {
        let (t, energy) = (times[k], kinetic[k]);
        assert!(
            energy < previous || energy < FLOOR,
            "{density}, t = {t}: kinetic energy {energy:e} J after {previous:e} J"
        );
        previous = energy;
    }
    let last = speed.last().copied().unwrap_or(f64::NAN);
    assert!(last < 1e-7, "{density}: grains at {last:e} m/s at the end");
    let fluid = series.numbers("fluid.max_speed");
    let last = fluid.last().copied().unwrap_or(f64::NAN);
    assert!(last < 1e-6, "{density}: fluid at {last:e} m/s at the end");
}

#[test]
fn a_light_settled_bed_comes_to_rest() {
    let end = "case.end_time=8";
    settled_bed_comes_to_rest("generate[0].density=1100", end, "settled_bed_rest_1100");
}

/// The same bed 0.5 % heavier: another trajectory, whose late rearrangement ends later.
#[test]
fn a_slightly_heavier_light_bed_comes_to_rest() {
    let end = "case.end_time=8";
    settled_bed_comes_to_rest("generate[0].density=1105", end, "settled_bed_rest_1105");
}

#[test]
fn a_heavy_settled_bed_comes_to_rest() {
    let end = "case.end_time=10";
    settled_bed_comes_to_rest("generate[0].density=1e6", end, "settled_bed_rest_1e6");
}
