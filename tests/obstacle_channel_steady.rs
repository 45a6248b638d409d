//! The shipped dry channel (`cases/obstacle_channel_dry.toml`: 6 × 40 cm, 470 grains,
//! R = 1 cm) over 9 s, about 1.5 passes of every grain through the recycling: the count is
//! conserved, and the flow is statistically steady, the means of three successive
//! windows of its steady part agreeing within 3 combined standard errors
//! (`statistics::successive_windows`), each to within 5 % of its mean.

mod common;

use sablier::framework::statistics::{steady_state, successive_windows};

const GRAINS: f64 = 470.0;

#[test]
fn the_dry_channel_conserves_its_grains_and_reaches_a_steady_state() {
    let case = common::case("obstacle_channel_dry.toml");
    let sets = [
        "case.end_time=9",
        "case.output_every=0.02",
        "case.vtk=false",
    ];
    let (summary, series, _) = common::run(&case, &sets, "channel_steady");
    assert_eq!(summary.grains_lost, 0);
    let (inside, parked) = (
        series.numbers("channel.in_channel"),
        series.numbers("channel.parked"),
    );
    for (k, (a, b)) in inside.iter().zip(&parked).enumerate() {
        assert_eq!(a + b, GRAINS, "row {k}");
    }
    assert!(series.numbers("grains").iter().all(|n| *n == GRAINS));
    let recycled: f64 = series.numbers("channel.recycled").iter().sum();
    assert!(
        recycled >= GRAINS,
        "{recycled} recycled: fewer than one pass"
    );
    for column in [
        "channel.drag",
        "channel.stream_speed",
        "channel.solid_fraction_upstream",
    ] {
        let x = series.numbers(column);
        let s = steady_state(&x).unwrap_or_else(|e| panic!("{column}: {e}"));
        assert!(!s.cut_at_limit, "{column}: the transient may not be over");
        let w = successive_windows(&x, &s, 3).unwrap_or_else(|| panic!("{column}: short"));
        eprintln!(
            "{column}: {:?} ± {:?}, max z {:.2}",
            w.means, w.std_errors, w.max_z
        );
        assert_eq!(w.means.len(), 3, "{column}");
        assert!(w.agree(), "{column}: {w:?}");
        // Precise enough to mean something: each window's error under 5 % of its mean.
        for (m, e) in w.means.iter().zip(&w.std_errors) {
            assert!(*e > 0.0 && *e < 0.05 * m.abs(), "{column}: {m} ± {e}");
        }
    }
    // The check has teeth on this run's noise: the drag with its last third raised by
    // 15 % fails it, and the filling transient MSER-5 cut from the solid fraction lies
    // far outside the steady mean's error. (Kept from t = 0 the transient passes the
    // three-window check, z = 1.7: it inflates its own window's batch error.)
    let mut drag = series.numbers("channel.drag");
    let s = steady_state(&drag).unwrap();
    let third = s.start + 2 * s.len / 3;
    drag[third..].iter_mut().for_each(|d| *d *= 1.15);
    let w = successive_windows(&drag, &s, 3).unwrap();
    assert!(!w.agree(), "a 15 % step passes: {w:?}");
    let fraction = series.numbers("channel.solid_fraction_upstream");
    let s = steady_state(&fraction).unwrap();
    assert!(s.start > 0, "MSER-5 cuts the filling transient");
    let transient = fraction[..s.start].iter().sum::<f64>() / s.start as f64;
    eprintln!(
        "transient {transient:.4} before t = {}, steady {:.4} ± {:.4}",
        s.start as f64 * 0.02,
        s.mean,
        s.std_error
    );
    assert!(
        s.mean - transient > 3.0 * s.std_error,
        "{transient} against {s:?}"
    );
}
