//! `regime_map.png`: the regime and the fractions that classify it against Fr.

use std::path::Path;

use crate::common::{self, PlotResult};
use crate::{FROUDE_MAX, FROUDE_MIN, Point, REGIMES, SEED_CATARACTING, SEED_CENTRIFUGING};
use plotters::prelude::*;

/// Two panels against Fr (log): the regime, then the co-rotating and free-flight
/// fractions with the thresholds that classify them.
pub fn plot(points: &[Point], path: &Path) -> PlotResult {
    common::register_font();
    let root = BitMapBackend::new(path, (1000, 900)).into_drawing_area();
    root.fill(&WHITE)?;
    let (upper, lower) = root.split_vertically(560);
    plot_regimes(points, &upper)?;
    plot_fractions(points, &lower)?;
    root.present()?;
    Ok(())
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;

fn plot_regimes(points: &[Point], area: &Area) -> PlotResult {
    let mut chart = ChartBuilder::on(area)
        .caption(
            "Rotating drum R = 11 cm, r = 4 mm: regime against Froude number",
            ("sans-serif", 24),
        )
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(120)
        .build_cartesian_2d(froude_axis().log_scale(), 0.5..5.5)?;
    chart
        .configure_mesh()
        .y_labels(11)
        .y_label_formatter(&regime_label)
        .x_label_formatter(&|fr| format!("{fr:.0e}"))
        .label_style(("sans-serif", 16))
        .x_desc("Fr = ω²R/g")
        .draw()?;
    let completed = points.iter().filter(|p| p.status == "completed");
    let measured: Vec<(f64, f64)> = completed
        .map(|p| (p.froude, p.regime_code() as f64))
        .collect();
    chart.draw_series(LineSeries::new(measured.clone(), BLUE.stroke_width(2)))?;
    chart
        .draw_series(measured.iter().map(|&p| Circle::new(p, 6, BLUE.filled())))?
        .label("Sablier (most frequent regime, last third)")
        .legend(|(x, y)| Circle::new((x + 10, y), 6, BLUE.filled()));
    let failed = points.iter().filter(|p| p.status != "completed");
    chart
        .draw_series(failed.map(|p| Cross::new((p.froude, 0.75), 8, RED.stroke_width(3))))?
        .label("run failed (solver error)")
        .legend(|(x, y)| Cross::new((x + 10, y), 6, RED.stroke_width(3)));
    for (fr, colour, name) in [
        (SEED_CATARACTING, RED, "seed: cataracting from Fr ≈ 0.6"),
        (
            SEED_CENTRIFUGING,
            MAGENTA,
            "seed: centrifuging from Fr ≈ 1.41",
        ),
    ] {
        chart
            .draw_series(LineSeries::new(
                [(fr, 0.5), (fr, 5.5)],
                colour.stroke_width(2),
            ))?
            .label(name)
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], colour));
    }
    common::draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
    Ok(())
}

fn plot_fractions(points: &[Point], area: &Area) -> PlotResult {
    let mut chart = ChartBuilder::on(area)
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(120)
        .build_cartesian_2d(froude_axis().log_scale(), 0.0..1.0)?;
    chart
        .configure_mesh()
        .x_label_formatter(&|fr| format!("{fr:.0e}"))
        .label_style(("sans-serif", 16))
        .y_desc("fraction of grains")
        .draw()?;
    let series = [
        (BLUE, "co-rotating (centrifuging ≥ 0.8)", 0.8, 0),
        (RED, "free flight (cataracting ≥ 0.01)", 0.01, 1),
    ];
    for (colour, name, threshold, which) in series {
        let completed = points.iter().filter(|p| p.status == "completed");
        let values = completed.map(|p| {
            let v = [p.co_rotating, p.free_flight][which];
            (p.froude, v)
        });
        chart
            .draw_series(LineSeries::new(values, colour.stroke_width(2)).point_size(4))?
            .label(name)
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], colour));
        let line = [
            (froude_axis().start, threshold),
            (froude_axis().end, threshold),
        ];
        chart.draw_series(LineSeries::new(line, colour.mix(0.4)))?;
    }
    common::draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
    Ok(())
}

fn froude_axis() -> std::ops::Range<f64> {
    FROUDE_MIN * 0.5..FROUDE_MAX * 2.0
}

/// Regime names at whole codes, nothing between.
fn regime_label(code: &f64) -> String {
    let k = code.round();
    if (code - k).abs() > 1e-6 {
        return String::new();
    }
    REGIMES.get(k as usize).copied().unwrap_or("").to_string()
}
