//! `fem.png`: mean time per step against nodes, one curve per setting, with MigFlow's
//! reference points and the 15 ms aim.

use std::path::Path;

use plotters::prelude::*;

use super::common::{self, PlotResult};
use super::{AIM_MS, MIGFLOW_NODES, MIGFLOW_PARDISO_MS, MIGFLOW_SCIPY_MS, Measured, SETTINGS};

pub fn plot(measured: &[Measured], path: &Path) -> PlotResult {
    common::register_font();
    let root = BitMapBackend::new(path, (1000, 700)).into_drawing_area();
    root.fill(&WHITE)?;
    let nodes_max = measured.iter().map(|m| m.nodes as f64).fold(1e4, f64::max) * 1.5;
    let ms_max = measured
        .iter()
        .map(|m| m.step_mean * 1e3)
        .fold(MIGFLOW_SCIPY_MS, f64::max)
        * 2.0;
    let ms_min = measured
        .iter()
        .map(|m| m.assembly * 1e3)
        .fold(AIM_MS, f64::min)
        * 0.5;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "FEM cavity (Re 100): mean time per step, one Newton step each",
            ("sans-serif", 24),
        )
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d((500.0..nodes_max).log_scale(), (ms_min..ms_max).log_scale())?;
    chart
        .configure_mesh()
        .label_style(("sans-serif", 16))
        .x_label_formatter(&|x| round_label(*x))
        .y_label_formatter(&|y| round_label(*y))
        .x_desc("nodes (unknowns = 3 × nodes)")
        .y_desc("ms")
        .draw()?;
    let one_newton = |name: &str| -> Vec<&Measured> {
        measured
            .iter()
            .filter(|m| m.newton == 1 && m.setting == name)
            .collect()
    };
    let colours = [MAGENTA, RED, BLUE, BLACK];
    for (setting, colour) in SETTINGS.iter().zip(colours) {
        let points: Vec<(f64, f64)> = one_newton(setting.name)
            .iter()
            .map(|m| (m.nodes as f64, m.step_mean * 1e3))
            .collect();
        let style = colour.stroke_width(2);
        chart
            .draw_series(LineSeries::new(points.clone(), style))?
            .label(format!("full step, {}", setting.name))
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], style));
        chart.draw_series(
            points
                .into_iter()
                .map(|p| Circle::new(p, 3, colour.filled())),
        )?;
    }
    let assembly: Vec<(f64, f64)> = one_newton("reuse-f32")
        .iter()
        .map(|m| (m.nodes as f64, m.assembly * 1e3))
        .collect();
    let green = GREEN.stroke_width(1);
    chart
        .draw_series(LineSeries::new(assembly, green))?
        .label("assembly")
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], green));
    draw_references(&mut chart, nodes_max)?;
    common::draw_legend(&mut chart, SeriesLabelPosition::LowerRight)?;
    root.present()?;
    Ok(())
}

/// 1, 2 and 5 times a power of ten; other key points of a log axis stay unlabelled.
fn round_label(value: f64) -> String {
    let decade = 10f64.powf(value.log10().floor());
    let mantissa = value / decade;
    match [1.0, 2.0, 5.0].iter().any(|m| (mantissa - m).abs() < 1e-6) {
        true => format!("{value}"),
        false => String::new(),
    }
}

type LogChart<'a> = ChartContext<
    'a,
    BitMapBackend<'a>,
    Cartesian2d<
        plotters::coord::combinators::LogCoord<f64>,
        plotters::coord::combinators::LogCoord<f64>,
    >,
>;

/// MigFlow's two points at its mesh size, and the aim as a horizontal line.
fn draw_references(chart: &mut LogChart<'_>, nodes_max: f64) -> PlotResult {
    let purple = RGBColor(120, 0, 160);
    for (ms, name) in [
        (MIGFLOW_PARDISO_MS, "MigFlow 1.4, PARDISO (146 ms)"),
        (MIGFLOW_SCIPY_MS, "MigFlow 1.4, scipy (1453 ms)"),
    ] {
        chart
            .draw_series([TriangleMarker::new((MIGFLOW_NODES, ms), 8, purple.filled())])?
            .label(name)
            .legend(move |(x, y)| TriangleMarker::new((x + 10, y), 6, purple.filled()));
    }
    chart
        .draw_series(DashedLineSeries::new(
            [(500.0, AIM_MS), (nodes_max, AIM_MS)],
            6,
            4,
            BLACK.stroke_width(1),
        ))?
        .label("aim at 2300 nodes: 15 ms")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLACK));
    Ok(())
}
