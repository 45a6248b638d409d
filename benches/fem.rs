//! The FEM fluid: time per Newton step on lid-driven cavities (Re = 100, dt = 0.1, one
//! Newton step per time step) from about 1e3 to 2e5 nodes, each size with the sparse LU
//! on faer's global parallelism (rayon) and on one thread, side by side.
//!
//! Per size and LU setting: `SABLIER_BENCH_RUNS` repeats (default 3) on a fresh solver,
//! each a warm-up step then `SABLIER_BENCH_STEPS` steps (default 5); the median over the
//! steps, then over the repeats. Sizes above `SABLIER_BENCH_FEM_MAX_NODES` (default
//! 35000) are skipped; above 35000 nodes one repeat of two steps.
//!
//! Writes `benches/results/fem.csv` and `fem.png` (ms per phase against nodes, with
//! MigFlow 1.4's 146 ms per step at about 2300 nodes and the 15 ms aim).
//! `SABLIER_BENCH_FEM_REPLOT=1` redraws `fem.png` from `fem.csv` without measuring.

mod common;

use std::path::Path;
use std::time::Instant;

use common::{PlotResult, Table, cell, median, text};
use plotters::prelude::*;
use sablier::framework::Vec2;
use sablier_fem::plugin::FemFluid;
use sablier_fem::solver::LuThreads;

/// MigFlow 1.4, falling-cloud case, about 2300 nodes (6816 unknowns), MKL PARDISO.
const MIGFLOW_NODES: f64 = 2300.0;
const MIGFLOW_PARDISO_MS: f64 = 146.0;
/// The same with MigFlow's default scipy solver.
const MIGFLOW_SCIPY_MS: f64 = 1453.0;
/// The aim: a full step at that size under 15 ms.
const AIM_MS: f64 = 15.0;

/// Cells per side of the unit-square cavity: (n + 1)² nodes, 1e3 to 2e5, with
/// 2304 nodes as MigFlow's size and 4225 as `cases/cavity.toml`.
const CELLS: [usize; 8] = [31, 47, 54, 64, 99, 172, 315, 446];
const LARGE_NODES: usize = 35_000;

/// Medians of one size and LU setting (s, except `ns_per_element`).
struct Measured {
    nodes: usize,
    triangles: usize,
    threads: LuThreads,
    repeats: usize,
    steps: usize,
    assembly: f64,
    factorisation: f64,
    solve: f64,
    step: f64,
}

impl Measured {
    fn ns_per_element(&self) -> f64 {
        self.assembly / self.triangles as f64 * 1e9
    }
}

fn main() {
    let repeats: usize = common::env_number("SABLIER_BENCH_RUNS", 3);
    let steps: usize = common::env_number("SABLIER_BENCH_STEPS", 5);
    let max_nodes: usize = common::env_number("SABLIER_BENCH_FEM_MAX_NODES", LARGE_NODES);
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!(
        "fem cavity: {repeats} repeat(s) of 1 + {steps} steps, up to {max_nodes} nodes, {cores} cores"
    );
    let results = common::results_dir();
    if std::env::var_os("SABLIER_BENCH_FEM_REPLOT").is_some() {
        let measured = read_csv(&results.join("fem.csv"));
        plot(&measured, &results.join("fem.png")).expect("fem.png is written");
        println!("replotted fem.png from fem.csv");
        return;
    }
    let mut measured = Vec::new();
    for n in CELLS.into_iter().filter(|n| (n + 1) * (n + 1) <= max_nodes) {
        let (repeats, steps) = match (n + 1) * (n + 1) > LARGE_NODES {
            true => (1, 2),
            false => (repeats, steps),
        };
        for threads in [LuThreads::Global, LuThreads::Sequential] {
            let m = measure(n, threads, repeats, steps);
            println!(
                "{:>6} nodes {threads:?}: assembly {:.3} ms ({:.0} ns/element), LU {:.3} ms, solve {:.3} ms, step {:.3} ms",
                m.nodes,
                m.assembly * 1e3,
                m.ns_per_element(),
                m.factorisation * 1e3,
                m.solve * 1e3,
                m.step * 1e3
            );
            measured.push(m);
        }
    }
    let table = table(&measured);
    table.print();
    let csv = table.write_csv(&results.join("fem.csv"));
    let png = results.join("fem.png");
    plot(&measured, &png).expect("fem.png is written");
    println!("wrote {} and {}", csv.display(), png.display());
}

/// The `[fluid]` table of a cavity with `n` × `n` cells, one Newton step per time step.
fn cavity(n: usize) -> FemFluid {
    let text = format!(
        "density = 1.0\nviscosity = 0.01\nnewton_iterations = 1\n\
         [mesh]\nkind = \"rectangle\"\nmin = [0.0, 0.0]\nmax = [1.0, 1.0]\ncells = [{n}, {n}]\n\
         [boundaries]\ntop = {{ kind = \"velocity\", value = [1.0, 0.0] }}\n\
         bottom = {{ kind = \"wall\" }}\nleft = {{ kind = \"wall\" }}\nright = {{ kind = \"wall\" }}\n"
    );
    let table = text.parse().expect("valid TOML");
    FemFluid::from_params(&table, Vec2::zeros(), Path::new(".")).expect("valid fluid")
}

fn measure(n: usize, threads: LuThreads, repeats: usize, steps: usize) -> Measured {
    let mut per_repeat: Vec<[f64; 4]> = Vec::new();
    let (mut nodes, mut triangles) = (0, 0);
    for _ in 0..repeats {
        let mut fluid = cavity(n);
        (nodes, triangles) = (
            fluid.solver.mesh.nodes().len(),
            fluid.solver.triangles.len(),
        );
        fluid.solver.lu_threads = threads;
        fluid.solver.step(0.1).expect("the warm-up step");
        let mut times: Vec<[f64; 4]> = Vec::new();
        for _ in 0..steps {
            let start = Instant::now();
            let r = fluid.solver.step(0.1).expect("a step");
            let step = common::seconds_since(start);
            times.push([r.assembly_time, r.factorisation_time, r.solve_time, step]);
        }
        per_repeat.push(std::array::from_fn(|k| {
            median(&times.iter().map(|t| t[k]).collect::<Vec<_>>())
        }));
    }
    let med = |k: usize| median(&per_repeat.iter().map(|t| t[k]).collect::<Vec<_>>());
    Measured {
        nodes,
        triangles,
        threads,
        repeats,
        steps,
        assembly: med(0),
        factorisation: med(1),
        solve: med(2),
        step: med(3),
    }
}

const HEADER: [&str; 14] = [
    "nodes",
    "triangles",
    "unknowns",
    "lu_threads",
    "repeats",
    "steps",
    "assembly_ms",
    "assembly_ns_per_element",
    "factorisation_ms",
    "solve_ms",
    "step_ms",
    "migflow_pardiso_ms",
    "migflow_scipy_ms",
    "aim_ms",
];

fn table(measured: &[Measured]) -> Table {
    let mut table = Table::new(&HEADER);
    for m in measured {
        table.push(vec![
            text(m.nodes),
            text(m.triangles),
            text(3 * m.nodes),
            format!("{:?}", m.threads).to_lowercase(),
            text(m.repeats),
            text(m.steps),
            cell(m.assembly * 1e3, 4),
            cell(m.ns_per_element(), 4),
            cell(m.factorisation * 1e3, 4),
            cell(m.solve * 1e3, 4),
            cell(m.step * 1e3, 4),
            text(MIGFLOW_PARDISO_MS),
            text(MIGFLOW_SCIPY_MS),
            text(AIM_MS),
        ]);
    }
    table
}

/// The rows of a `fem.csv` written by this benchmark.
fn read_csv(path: &Path) -> Vec<Measured> {
    let series = common::Series::read(path);
    let number = |name: &str| series.numbers(name);
    let ms = |name: &str| number(name).iter().map(|v| v * 1e-3).collect::<Vec<_>>();
    let (nodes, triangles) = (number("nodes"), number("triangles"));
    let (repeats, steps) = (number("repeats"), number("steps"));
    let (assembly, factorisation) = (ms("assembly_ms"), ms("factorisation_ms"));
    let (solve, step) = (ms("solve_ms"), ms("step_ms"));
    let threads = series.texts("lu_threads");
    (0..series.rows.len())
        .map(|k| Measured {
            nodes: nodes[k] as usize,
            triangles: triangles[k] as usize,
            threads: match threads[k].as_str() {
                "global" => LuThreads::Global,
                _ => LuThreads::Sequential,
            },
            repeats: repeats[k] as usize,
            steps: steps[k] as usize,
            assembly: assembly[k],
            factorisation: factorisation[k],
            solve: solve[k],
            step: step[k],
        })
        .collect()
}

type Phase = (&'static str, fn(&Measured) -> f64, RGBColor);

fn plot(measured: &[Measured], path: &Path) -> PlotResult {
    common::register_font();
    let root = BitMapBackend::new(path, (1000, 700)).into_drawing_area();
    root.fill(&WHITE)?;
    let nodes_max = measured.iter().map(|m| m.nodes as f64).fold(1e4, f64::max) * 1.5;
    let ms_max = measured
        .iter()
        .map(|m| m.step * 1e3)
        .fold(MIGFLOW_SCIPY_MS, f64::max)
        * 2.0;
    let ms_min = measured
        .iter()
        .map(|m| m.solve.min(m.assembly) * 1e3)
        .fold(AIM_MS, f64::min)
        * 0.5;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "FEM cavity (Re 100): time per Newton step",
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
    let phases: [Phase; 4] = [
        ("assembly", |m| m.assembly, BLUE),
        ("numeric LU", |m| m.factorisation, RED),
        ("solve", |m| m.solve, GREEN),
        ("full step", |m| m.step, BLACK),
    ];
    for threads in [LuThreads::Global, LuThreads::Sequential] {
        let rows: Vec<&Measured> = measured.iter().filter(|m| m.threads == threads).collect();
        let dashed = threads == LuThreads::Sequential;
        for (name, value, colour) in phases {
            if dashed && (name == "assembly") {
                continue;
            }
            let points: Vec<(f64, f64)> = rows
                .iter()
                .map(|m| (m.nodes as f64, value(m) * 1e3))
                .collect();
            let label = match threads {
                LuThreads::Global => format!("{name} (LU on rayon)"),
                LuThreads::Sequential => format!("{name} (LU on 1 thread)"),
            };
            let style = colour.stroke_width(if dashed { 1 } else { 2 });
            chart
                .draw_series(LineSeries::new(points.clone(), style))?
                .label(label)
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], style));
            let marker = move |p: (f64, f64)| match dashed {
                true => Cross::new(p, 4, colour).into_dyn(),
                false => Circle::new(p, 3, colour.filled()).into_dyn(),
            };
            chart.draw_series(points.into_iter().map(marker))?;
        }
    }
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
    let magenta = RGBColor(200, 0, 200);
    for (ms, name) in [
        (MIGFLOW_PARDISO_MS, "MigFlow 1.4, PARDISO (146 ms)"),
        (MIGFLOW_SCIPY_MS, "MigFlow 1.4, scipy (1453 ms)"),
    ] {
        chart
            .draw_series([TriangleMarker::new(
                (MIGFLOW_NODES, ms),
                8,
                magenta.filled(),
            )])?
            .label(name)
            .legend(move |(x, y)| TriangleMarker::new((x + 10, y), 6, magenta.filled()));
    }
    chart.draw_series(DashedLineSeries::new(
        [(500.0, MIGFLOW_PARDISO_MS), (nodes_max, MIGFLOW_PARDISO_MS)],
        6,
        4,
        magenta.stroke_width(1),
    ))?;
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
