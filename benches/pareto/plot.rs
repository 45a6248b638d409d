//! `pareto.png`: one log-log panel per (scene, error), error against wall time, one
//! colour per contact model, each point labelled with its setting.

use std::path::Path;

use crate::Point;
use crate::common::{self, PlotResult};
use plotters::prelude::*;

/// Errors below this (exact to round-off, or zero) are drawn on it.
const ERROR_FLOOR: f64 = 1e-16;
const COLUMNS: usize = 4;

fn model_colour(model: &str) -> RGBColor {
    match model {
        "nscd" => BLUE,
        "rapier" => RGBColor(220, 110, 0),
        _ => BLACK,
    }
}

/// (scene, error index, error name) in the order the points came.
fn panels(points: &[Point]) -> Vec<(&'static str, usize, &'static str)> {
    let mut panels = Vec::new();
    for p in points {
        for (k, (name, _)) in p.errors.iter().enumerate() {
            if !panels.iter().any(|&(s, i, _)| s == p.scene && i == k) {
                panels.push((p.scene, k, *name));
            }
        }
    }
    panels
}

pub fn plot(points: &[Point], path: &Path) -> PlotResult {
    common::register_font();
    let panels = panels(points);
    let rows = panels.len().div_ceil(COLUMNS).max(1);
    let root = BitMapBackend::new(path, (1600, 80 + 450 * rows as u32)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(
        "Run time against error: one point per setting (blue NSCD, orange rapier)",
        ("sans-serif", 26),
    )?;
    let areas = root.split_evenly((rows, COLUMNS));
    for (area, panel) in areas.iter().zip(&panels) {
        plot_panel(points, *panel, area)?;
    }
    root.present()?;
    Ok(())
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;

/// Decades that enclose `values`, at least one wide.
fn log_range(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (low, high) = values.fold((f64::INFINITY, 0.0f64), |(l, h), v| (l.min(v), h.max(v)));
    if !low.is_finite() {
        return 1e-3..1.0;
    }
    let low = 10f64.powf(low.log10().floor());
    let high = 10f64.powf(high.log10().ceil()).max(10.0 * low);
    low..high
}

fn plot_panel(points: &[Point], panel: (&str, usize, &str), area: &Area) -> PlotResult {
    let (scene, index, name) = panel;
    let several = points
        .iter()
        .any(|p| p.scene == scene && p.errors.len() > 1);
    let caption = match several {
        true => format!("{scene}: {name}"),
        false => scene.to_string(),
    };
    let measured: Vec<(&Point, f64, f64)> = points
        .iter()
        .filter(|p| p.scene == scene && p.status == "completed")
        .filter_map(|p| {
            let error = p.errors.get(index)?.1;
            Some((p, p.wall_time, error.max(ERROR_FLOOR)))
        })
        .collect();
    let failed: Vec<&Point> = points
        .iter()
        .filter(|p| p.scene == scene && p.status != "completed")
        .collect();
    let x_range = log_range(
        measured
            .iter()
            .map(|m| m.1)
            .chain(failed.iter().map(|p| p.wall_time)),
    );
    let y_range = log_range(measured.iter().map(|m| m.2));
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x_range.log_scale(), y_range.clone().log_scale())?;
    chart
        .configure_mesh()
        .x_desc("wall time (s)")
        .y_desc(name)
        .x_label_formatter(&|x| format!("{x:.0e}"))
        .y_label_formatter(&|y| format!("{y:.0e}"))
        .label_style(("sans-serif", 14))
        .draw()?;
    for &(p, x, y) in &measured {
        let colour = model_colour(p.setting.model);
        let font = ("sans-serif", 12).into_font().color(&colour);
        chart.draw_series([EmptyElement::at((x, y))
            + Circle::new((0, 0), 5, colour.filled())
            + Text::new(p.setting.label.clone(), (7, -6), font)])?;
    }
    // Failed runs (stopped unconverged) at their wall time along the top, staggered.
    for (k, p) in failed.iter().enumerate() {
        let colour = model_colour(p.setting.model);
        let y = y_range.end / 1.5 / 2f64.powi(k as i32 % 3);
        let font = ("sans-serif", 12).into_font().color(&colour);
        chart.draw_series([EmptyElement::at((p.wall_time, y))
            + Cross::new((0, 0), 6, RED.stroke_width(2))
            + Text::new(format!("{} failed", p.setting.label), (7, -6), font)])?;
    }
    Ok(())
}
