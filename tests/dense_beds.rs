//! NSCD at its defaults on dense beds and columns (issue "NSCD on deep, dense beds"):
//! resting columns are solved exactly, and a settling bed throws little work away.
//! The cases' `[contact.nscd]` tables hold only the tolerance.

mod common;

use common::{case, run_keeping_state};

/// A column of `n` disks on a floor at the defaults: at rest within 1 s (kinetic energy
/// below 1e-15 n m g r) and the floor carrying the weight to 1e-9 at every output
/// after. Gauss–Seidel alone stops anywhere within its tolerance, and warm-started from
/// there the column breathes: the column of 30 kept 1.7e-4 J and a floor force 2.6 %
/// off. The active-set polish of quiet steps finishes it exactly.
fn column_rests_exactly(n: usize) {
    let file = format!("stress/stack_{n}.toml");
    let label = format!("dense_column_{n}");
    let (summary, series, _, sim) = run_keeping_state(&case(&file), &["case.end_time=2"], &label);
    assert_eq!(summary.status, "completed", "{:?}", summary.error);
    assert_eq!(summary.grains_lost, 0);
    let grains = &sim.state.grains;
    let mass: f64 = grains.mass.iter().sum();
    let g = sim.state.gravity.norm();
    let (weight, radius) = (mass * g, grains.radius[0]);
    let times = series.numbers("t");
    let floor = series.numbers("wall.floor.fy");
    let kinetic = series.numbers("kinetic_energy");
    let overlap = series.numbers("max_penetration");
    let tolerance = summary.solver.tolerance.expect("NSCD has a tolerance");
    for k in 0..times.len() {
        assert!(overlap[k] <= tolerance, "t = {}", times[k]);
        if times[k] < 1.0 - 1e-9 {
            continue;
        }
        assert!(
            kinetic[k] < 1e-15 * weight * radius,
            "column of {n}, t = {}: kinetic energy {:e} J",
            times[k],
            kinetic[k]
        );
        assert!(
            (floor[k] + weight).abs() <= 1e-9 * weight,
            "column of {n}, t = {}: floor force {} N against the weight {weight} N",
            times[k],
            -floor[k]
        );
    }
}

#[test]
fn a_column_of_ten_rests_exactly_at_the_defaults() {
    column_rests_exactly(10);
}

#[test]
fn a_column_of_thirty_rests_exactly_at_the_defaults() {
    column_rests_exactly(30);
}

/// A bed of 1000 grains settling from a loose lattice: rejected attempts carry at most
/// 10 % of the contact updates. With a cap of 2000 sweeps, rather than equivalent sweeps,
/// 34 steps were retried and 54 % of the updates thrown away: their last sweeps solved
/// a few dozen contacts each, converging slowly, and would have finished.
#[test]
fn a_settling_bed_throws_little_work_away() {
    let (summary, series, _, _) =
        run_keeping_state(&case("stress/settling_bed.toml"), &[], "dense_settling_bed");
    assert_eq!(summary.status, "completed", "{:?}", summary.error);
    assert_eq!(summary.grains_lost, 0);
    let solver = &summary.solver;
    let all = solver.contact_updates + solver.rejected_updates;
    assert!(
        solver.rejected_updates as f64 <= 0.1 * all as f64,
        "{} of {all} updates in rejected attempts ({} retried steps)",
        solver.rejected_updates,
        solver.retried_steps
    );
    for (t, p) in series
        .numbers("t")
        .iter()
        .zip(series.numbers("max_penetration"))
    {
        let tolerance = solver.tolerance.expect("NSCD has a tolerance");
        assert!(p <= tolerance, "t = {t}: overlap {p:e} m");
    }
}

/// `summary.json`'s contact counters account for every solve: one per accepted step and
/// one per retried attempt, each solve that spent its cap retried or polished, and no more accepted polishes or Newton solves than were tried. The column of
/// 10 at rest is finished by the active-set polish (`column_rests_exactly`).
#[test]
fn the_contact_counters_account_for_every_solve() {
    let (summary, _, _, _) =
        run_keeping_state(&case("stress/stack_10.toml"), &[], "dense_counters");
    let solver = &summary.solver;
    let count = |name: &str| solver.contact_counters[name];
    assert_eq!(count("solves"), summary.steps + solver.retried_steps);
    let spent = count("spent_update_budget") + count("spent_sweep_cap");
    assert!(spent <= solver.retried_steps + count("polished_at_cap"));
    assert!(count("polished_at_cap") <= count("polished"));
    assert!(0 < count("polished") && count("polished") <= count("polishes"));
    assert!(count("newton_solved") <= count("newton_solves"));
}
