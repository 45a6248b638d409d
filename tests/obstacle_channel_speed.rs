//! Dry granular drag against speed (issue 14, "Dry drag against speed"): in the shipped
//! dry channel (`cases/obstacle_channel_dry.toml`, 470 grains, w/D = 3) the steady mean
//! drag on the disk over a 4× range of stream speeds, 0.025 to 0.1 m/s, where the stream
//! stays dense, grows with an exponent below 0.5. Albert et al. (1999, PRL 82, 205) found
//! the drag on a rod dragged slowly through a dense granular bed independent of speed
//! (exponent 0); a drag that went as the grains' momentum flux, ρ φ v² D, would give 2,
//! and one viscous in the grains 1.

mod common;

use sablier::framework::statistics::steady_state;

const SPEEDS: [f64; 3] = [0.025, 0.05, 0.1];

/// A steady mean and its standard error.
struct Steady {
    mean: f64,
    std_error: f64,
}

fn steady(series: &common::Series, column: &str) -> Steady {
    let s = steady_state(&series.numbers(column)).unwrap_or_else(|e| panic!("{column}: {e}"));
    assert!(!s.cut_at_limit, "{column}: the transient may not be over");
    Steady {
        mean: s.mean,
        std_error: s.std_error,
    }
}

/// Runs one speed; returns its steady drag and upstream solid fraction.
fn run_at(speed: f64) -> (Steady, Steady) {
    let case = common::case("obstacle_channel_dry.toml");
    let speed_key = format!("scenario.speed={speed}");
    let sets = [
        "case.end_time=6",
        "case.output_every=0.02",
        "case.vtk=false",
        speed_key.as_str(),
    ];
    let (summary, series, _) = common::run(&case, &sets, &format!("channel_speed_{speed}"));
    assert_eq!(summary.grains_lost, 0, "v_e = {speed}");
    (
        steady(&series, "channel.drag"),
        steady(&series, "channel.solid_fraction_upstream"),
    )
}

/// Weighted least-squares slope of ln y against ln x, with σ(ln y) = σ_y / y; returns
/// the slope and its standard error.
fn log_slope(x: &[f64], y: &[Steady]) -> (f64, f64) {
    let (mut sw, mut swx, mut swy, mut swxx, mut swxy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (x, y) in x.iter().zip(y) {
        let (lx, ly) = (x.ln(), y.mean.ln());
        let w = (y.mean / y.std_error).powi(2);
        (sw, swx, swy) = (sw + w, swx + w * lx, swy + w * ly);
        (swxx, swxy) = (swxx + w * lx * lx, swxy + w * lx * ly);
    }
    let det = sw * swxx - swx * swx;
    ((sw * swxy - swx * swy) / det, (sw / det).sqrt())
}

#[test]
fn dry_drag_barely_grows_with_the_stream_speed() {
    let runs: Vec<(Steady, Steady)> = std::thread::scope(|scope| {
        let handles: Vec<_> = SPEEDS
            .iter()
            .map(|&v| scope.spawn(move || run_at(v)))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let mut drags = Vec::new();
    for (speed, (drag, fraction)) in SPEEDS.iter().zip(runs) {
        eprintln!(
            "v_e = {speed}: drag {:.2} ± {:.2} N/m, upstream solid fraction {:.3}",
            drag.mean, drag.std_error, fraction.mean
        );
        // Dense: a settled disk packing is 0.82–0.84; a thinning stream (too few grains
        // to reach the buffer) falls to 0.4 and its drag with it.
        assert!(fraction.mean > 0.75, "v_e = {speed}: not dense");
        assert!(drag.std_error > 0.0 && drag.std_error < 0.05 * drag.mean);
        drags.push(drag);
    }
    let (exponent, error) = log_slope(&SPEEDS, &drags);
    eprintln!("drag ∝ v^{exponent:.3} ± {error:.3}");
    assert!(exponent < 0.5, "exponent {exponent} ± {error}");
    // Not a vacuous fit: the data resolve the exponent well within the bound's margin.
    assert!(error < 0.1, "exponent {exponent} ± {error}");
}

#[test]
fn the_log_slope_recovers_a_power_law() {
    let y: Vec<Steady> = SPEEDS
        .iter()
        .map(|v| Steady {
            mean: 3.0 * v.powf(0.7),
            std_error: 0.01,
        })
        .collect();
    let (slope, error) = log_slope(&SPEEDS, &y);
    assert!((slope - 0.7).abs() < 1e-12, "{slope}");
    assert!(error > 0.0);
}
