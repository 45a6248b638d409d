//! PNG plots shared by the binary (`sablier sweep`) and the benchmarks: the embedded
//! font, the legend box, a plot of means with error bars against one parameter, bar
//! charts, and log–log curves.

use std::path::Path;
use std::sync::Once;

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::FontStyle;

/// Result of a plotting call, with plotters' error boxed.
pub type PlotResult = Result<(), Box<dyn std::error::Error>>;

/// Registers DejaVu Sans (embedded by the `dejavu` crate) as plotters' sans-serif font,
/// so PNG text depends on no system font.
pub fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let fonts = [
            (FontStyle::Normal, dejavu::sans::regular()),
            (FontStyle::Bold, dejavu::sans::bold()),
            (FontStyle::Italic, dejavu::sans::oblique()),
            (FontStyle::Oblique, dejavu::sans::oblique()),
        ];
        for (style, bytes) in fonts {
            plotters::style::register_font("sans-serif", style, bytes)
                .unwrap_or_else(|_| panic!("DejaVu Sans loads"));
        }
    });
}

/// Draws each of `levels` (value, colour, legend label) as a horizontal line across
/// x ∈ [0, `x_end`] of a chart on f64 axes: a peer's time or an aim beside the bars.
pub fn draw_levels<'a, DB>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    levels: &[(f64, RGBColor, &str)],
    x_end: f64,
) -> PlotResult
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
{
    for &(level, colour, name) in levels {
        chart
            .draw_series(LineSeries::new(
                [(0.0, level), (x_end, level)],
                colour.stroke_width(2),
            ))?
            .label(name)
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], colour));
    }
    Ok(())
}

/// Draws the series labels of `chart` in a framed box at `position`.
pub fn draw_legend<'a, DB, CT>(
    chart: &mut plotters::chart::ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
) -> PlotResult
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    CT: plotters::coord::CoordTranslate,
{
    chart
        .configure_series_labels()
        .position(position)
        .label_font(("sans-serif", 16))
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

/// One curve of an error-bar plot: its label and its points (x, mean, standard error).
pub struct ErrorBars {
    pub label: String,
    pub points: Vec<(f64, f64, f64)>,
}

/// A chart builder on `root` with `caption` and the margins of the line plots.
fn framed<'a, DB: DrawingBackend>(
    root: &'a DrawingArea<DB, plotters::coord::Shift>,
    caption: &str,
) -> ChartBuilder<'a, 'static, DB> {
    let mut builder = ChartBuilder::on(root);
    builder
        .caption(caption, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(80);
    builder
}

/// Plots each curve's means against x with ± one standard error as bars, into `path`.
pub fn error_bar_plot(
    path: &Path,
    caption: &str,
    x_label: &str,
    y_label: &str,
    curves: &[ErrorBars],
) -> PlotResult {
    register_font();
    let all = curves.iter().flat_map(|c| c.points.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, m, e) in all {
        (x0, x1) = (x0.min(x), x1.max(x));
        (y0, y1) = (y0.min(m - e), y1.max(m + e));
    }
    if x0 > x1 {
        return Err("nothing to plot".into());
    }
    // Room above for the legend box.
    let pad = |lo: f64, hi: f64, top: f64| {
        let d = if hi > lo { hi - lo } else { lo.abs().max(1.0) };
        lo - 0.08 * d..hi + top * d
    };
    let root = BitMapBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart =
        framed(&root, caption).build_cartesian_2d(pad(x0, x1, 0.08), pad(y0, y1, 0.3))?;
    chart
        .configure_mesh()
        .label_style(("sans-serif", 16))
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .x_desc(x_label)
        .y_desc(y_label)
        .draw()?;
    for (k, curve) in curves.iter().enumerate() {
        let colour = Palette99::pick(k).to_rgba();
        let line = curve.points.iter().map(|&(x, m, _)| (x, m));
        chart
            .draw_series(LineSeries::new(line, colour.stroke_width(2)))?
            .label(curve.label.clone())
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], colour));
        chart.draw_series(
            curve
                .points
                .iter()
                .map(|&(x, m, e)| ErrorBar::new_vertical(x, m - e, m, m + e, colour.filled(), 10)),
        )?;
    }
    if curves.len() > 1 || !curves[0].label.is_empty() {
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    }
    root.present()?;
    Ok(())
}

/// A logarithmic axis's label: only at 1, 2 and 5 times a power of ten, so that the
/// labels of a decade do not run into one another.
fn one_two_five(value: f64) -> String {
    let mantissa = value / 10f64.powf(value.log10().floor());
    match [1.0, 2.0, 5.0].iter().any(|m| (mantissa - m).abs() < 1e-6) {
        true => tick(value),
        false => String::new(),
    }
}

/// An axis label: plain for moderate magnitudes, else in scientific notation.
fn tick(value: f64) -> String {
    match value.abs() {
        0.0 => "0".into(),
        a if (1e-2..1e4).contains(&a) => format!("{value:.3}")
            .trim_end_matches('0')
            .trim_end_matches('.')
            .to_owned(),
        _ => format!("{value:.2e}"),
    }
}

/// One bar of a bar chart: its label under the axis, its height, whether it is
/// Sablier's (blue) or a peer code's (red), and the note written above it.
pub struct Bar {
    pub label: String,
    pub height: f64,
    pub ours: bool,
    pub note: String,
}

/// `bars` side by side into the PNG at `path` (800 × 550), the y axis from 0 to 30 %
/// above the tallest.
pub fn bar_chart(path: &Path, caption: &str, y_desc: &str, bars: &[Bar]) -> PlotResult {
    register_font();
    let root = BitMapBackend::new(path, (800, 550)).into_drawing_area();
    root.fill(&WHITE)?;
    let top = bars.iter().map(|b| b.height).fold(1.0, f64::max) * 1.3;
    let mut chart = ChartBuilder::on(&root)
        .caption(caption, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..bars.len() as f64, 0.0..top)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(bars.len() * 2 + 1)
        .x_label_formatter(&|x| {
            // A label at each bar's centre, k + 0.5, and none between.
            let k = (x - 0.5).round();
            match (x - 0.5 - k).abs() < 0.01 && k >= 0.0 {
                true => bars
                    .get(k as usize)
                    .map(|b| b.label.clone())
                    .unwrap_or_default(),
                false => String::new(),
            }
        })
        .label_style(("sans-serif", 15))
        .y_desc(y_desc)
        .draw()?;
    chart.draw_series(bars.iter().enumerate().map(|(k, b)| {
        let colour = if b.ours { BLUE } else { RED };
        Rectangle::new(
            [(k as f64 + 0.2, 0.0), (k as f64 + 0.8, b.height)],
            colour.mix(0.7).filled(),
        )
    }))?;
    chart.draw_series(bars.iter().enumerate().map(|(k, b)| {
        Text::new(
            b.note.clone(),
            (k as f64 + 0.25, b.height + 0.035 * top),
            ("sans-serif", 16),
        )
    }))?;
    root.present()?;
    Ok(())
}

/// One curve of a log–log plot: its label and its points (x, y), both positive.
pub struct LogCurve {
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

/// Plots each curve as a line with markers on logarithmic x and y axes, into `path`
/// (900 × 600): a cost against a size, where a power law is a straight line.
pub fn log_log_plot(
    path: &Path,
    caption: &str,
    x_label: &str,
    y_label: &str,
    curves: &[LogCurve],
) -> PlotResult {
    register_font();
    let all = curves.iter().flat_map(|c| c.points.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in all.filter(|(x, y)| *x > 0.0 && *y > 0.0) {
        (x0, x1) = (x0.min(x), x1.max(x));
        (y0, y1) = (y0.min(y), y1.max(y));
    }
    if x0 > x1 {
        return Err("nothing to plot".into());
    }
    let root = BitMapBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = framed(&root, caption).build_cartesian_2d(
        (x0 / 1.5..x1 * 1.5).log_scale(),
        (y0 / 2.0..y1 * 4.0).log_scale(),
    )?;
    chart
        .configure_mesh()
        .label_style(("sans-serif", 16))
        .x_label_formatter(&|v| one_two_five(*v))
        .y_label_formatter(&|v| one_two_five(*v))
        .x_desc(x_label)
        .y_desc(y_label)
        .draw()?;
    for (k, curve) in curves.iter().enumerate() {
        let colour = Palette99::pick(k).to_rgba();
        let points = curve.points.iter().copied();
        chart
            .draw_series(LineSeries::new(points.clone(), colour.stroke_width(2)))?
            .label(curve.label.clone())
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], colour));
        chart.draw_series(points.map(|p| Circle::new(p, 4, colour.filled())))?;
    }
    draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
    root.present()?;
    Ok(())
}
