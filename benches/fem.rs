//! The FEM fluid: time per step on lid-driven cavities (Re = 100, dt = 0.1) from about
//! 1e3 to 3e4 nodes (2e5 with `SABLIER_BENCH_FEM_MAX_NODES`), for each way of solving
//! the Newton corrections side by side, and the LU's column orderings on the same
//! Jacobians.
//!
//! Settings: a fresh f64 LU per Newton iteration on faer's global parallelism (rayon)
//! and on one thread (the direct path), and GMRES preconditioned by a reused LU with
//! f64 and with f32 factors (`jacobian_reuse`, `lu_precision`). Per size and setting:
//! `SABLIER_BENCH_RUNS` repeats (default 3) on a fresh solver, each a warm-up step then
//! `SABLIER_BENCH_STEPS` steps (default 20; above 12 000 nodes one repeat of 8, above
//! 35 000 one of 3), the settings taking turns within a repeat; per repeat the mean
//! and the median over the steps (the mean carries the occasional refactorisation of
//! the reuse path), then the median over the repeats. Steps are one Newton step each
//! (`newton_iterations = 1`) and, up to 4 225 nodes, converged (at most 10, tolerance
//! 1e-8).
//!
//! Writes `benches/results/fem.csv`, `fem_ordering.csv` and `fem.png` (mean ms per step
//! against nodes, with MigFlow 1.4's 146 ms per step at about 2300 nodes and the 15 ms
//! aim). `SABLIER_BENCH_FEM_REPLOT=1` redraws `fem.png` from `fem.csv`.

mod common;
#[path = "fem/plot.rs"]
mod plot;

use std::path::Path;
use std::time::Instant;

use common::{Table, cell, median, text};
use plot::plot;
use sablier::framework::Vec2;
use sablier_fem::{ColumnOrdering, FactorPrecision, FemFluid, LinearSettings, LuThreads};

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
const MEDIUM_NODES: usize = 12_000;
const LARGE_NODES: usize = 35_000;
const CONVERGED_MAX_NODES: usize = 4_225;
const ORDERING_MAX_NODES: usize = 10_000;

/// One way of solving the Newton corrections.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Setting {
    name: &'static str,
    reuse: bool,
    precision: FactorPrecision,
    threads: LuThreads,
}

const SETTINGS: [Setting; 4] = [
    Setting {
        name: "direct-rayon",
        reuse: false,
        precision: FactorPrecision::Double,
        threads: LuThreads::Global,
    },
    Setting {
        name: "direct",
        reuse: false,
        precision: FactorPrecision::Double,
        threads: LuThreads::Sequential,
    },
    Setting {
        name: "reuse-f64",
        reuse: true,
        precision: FactorPrecision::Double,
        threads: LuThreads::Sequential,
    },
    Setting {
        name: "reuse-f32",
        reuse: true,
        precision: FactorPrecision::Single,
        threads: LuThreads::Sequential,
    },
];

/// Medians over the repeats of one size, Newton mode and setting (times in s).
#[derive(Clone, Debug)]
struct Measured {
    nodes: usize,
    triangles: usize,
    newton: usize,
    setting: String,
    repeats: usize,
    steps: usize,
    /// Per step, means: Newton iterations, GMRES iterations, numeric LUs.
    newton_iterations: f64,
    krylov_iterations: f64,
    factorisations: f64,
    assembly: f64,
    factorisation: f64,
    solve: f64,
    step_median: f64,
    step_mean: f64,
}

fn main() {
    let repeats: usize = common::env_number("SABLIER_BENCH_RUNS", 3);
    let steps: usize = common::env_number("SABLIER_BENCH_STEPS", 20);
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
    let mut orderings = Table::new(&ORDERING_HEADER);
    for n in CELLS.into_iter().filter(|n| (n + 1) * (n + 1) <= max_nodes) {
        let nodes = (n + 1) * (n + 1);
        let (repeats, steps) = match nodes {
            _ if nodes > LARGE_NODES => (1, 3),
            _ if nodes > MEDIUM_NODES => (1, 8),
            _ => (repeats, steps),
        };
        let newtons: &[usize] = match nodes <= CONVERGED_MAX_NODES {
            true => &[1, 10],
            false => &[1],
        };
        for &newton in newtons {
            for m in measure(n, newton, repeats, steps) {
                println!(
                    "{:>6} nodes, newton {:>2}, {:>12}: step {:.2} ms mean ({:.2} median), {:.2} Newton, {:.2} GMRES, {:.2} LU per step; assembly {:.2} ms, LU {:.2} ms, solve {:.2} ms",
                    m.nodes,
                    m.newton,
                    m.setting,
                    m.step_mean * 1e3,
                    m.step_median * 1e3,
                    m.newton_iterations,
                    m.krylov_iterations,
                    m.factorisations,
                    m.assembly * 1e3,
                    m.factorisation * 1e3,
                    m.solve * 1e3,
                );
                measured.push(m);
            }
        }
        if nodes <= ORDERING_MAX_NODES {
            compare_orderings(n, &mut orderings);
        }
    }
    let table = table(&measured);
    table.print();
    orderings.print();
    let csv = table.write_csv(&results.join("fem.csv"));
    orderings.write_csv(&results.join("fem_ordering.csv"));
    let png = results.join("fem.png");
    plot(&measured, &png).expect("fem.png is written");
    println!(
        "wrote {}, fem_ordering.csv and {}",
        csv.display(),
        png.display()
    );
}

/// The `[fluid]` table of a cavity with `n` × `n` cells.
fn cavity(n: usize, newton: usize) -> FemFluid {
    let text = format!(
        "density = 1.0\nviscosity = 0.01\nnewton_iterations = {newton}\n\
         [mesh]\nkind = \"rectangle\"\nmin = [0.0, 0.0]\nmax = [1.0, 1.0]\ncells = [{n}, {n}]\n\
         [boundaries]\ntop = {{ kind = \"velocity\", value = [1.0, 0.0] }}\n\
         bottom = {{ kind = \"wall\" }}\nleft = {{ kind = \"wall\" }}\nright = {{ kind = \"wall\" }}\n"
    );
    let table = text.parse().expect("valid TOML");
    FemFluid::from_params(&table, Vec2::zeros(), Path::new(".")).expect("valid fluid")
}

/// Per step: [Newton, GMRES, LUs, assembly, factorisation, solve, step].
type StepRow = [f64; 7];

/// Every setting at one size and Newton mode, the settings taking turns per repeat.
fn measure(n: usize, newton: usize, repeats: usize, steps: usize) -> Vec<Measured> {
    let mut per_repeat: Vec<Vec<[f64; 8]>> = vec![Vec::new(); SETTINGS.len()];
    let (mut nodes, mut triangles) = (0, 0);
    for _ in 0..repeats {
        for (k, setting) in SETTINGS.iter().enumerate() {
            let mut fluid = cavity(n, newton);
            (nodes, triangles) = (
                fluid.solver.mesh.nodes().len(),
                fluid.solver.mesh.triangles().len(),
            );
            fluid.solver.lu_threads = setting.threads;
            fluid.solver.set_linear_settings(LinearSettings {
                jacobian_reuse: setting.reuse,
                factor_precision: setting.precision,
                ..LinearSettings::default()
            });
            fluid.solver.step(0.1).expect("the warm-up step");
            let rows: Vec<StepRow> = (0..steps)
                .map(|_| {
                    let start = Instant::now();
                    let r = fluid.solver.step(0.1).expect("a step");
                    let step = common::seconds_since(start);
                    [
                        r.iterations as f64,
                        r.krylov_iterations as f64,
                        r.factorisations as f64,
                        r.assembly_time,
                        r.factorisation_time,
                        r.solve_time,
                        step,
                    ]
                })
                .collect();
            let column = |j: usize| rows.iter().map(|r| r[j]).collect::<Vec<_>>();
            // Means per step, but the assembly's median and the step's median last.
            let mut summary = [0.0; 8];
            for (j, value) in summary.iter_mut().enumerate().take(7) {
                *value = common::mean(&column(j));
            }
            summary[3] = median(&column(3));
            summary[7] = median(&column(6));
            per_repeat[k].push(summary);
        }
    }
    SETTINGS
        .iter()
        .zip(&per_repeat)
        .map(|(setting, repeats_of)| {
            let med = |j: usize| median(&repeats_of.iter().map(|r| r[j]).collect::<Vec<_>>());
            Measured {
                nodes,
                triangles,
                newton,
                setting: setting.name.into(),
                repeats: repeats_of.len(),
                steps,
                newton_iterations: med(0),
                krylov_iterations: med(1),
                factorisations: med(2),
                assembly: med(3),
                factorisation: med(4),
                solve: med(5),
                step_mean: med(6),
                step_median: med(7),
            }
        })
        .collect()
}

const ORDERING_HEADER: [&str; 8] = [
    "nodes",
    "unknowns",
    "ordering",
    "lu_precision",
    "symbolic_ms",
    "factorisation_ms",
    "solve_ms",
    "relative_residual",
];

/// The numeric LU and a solve under each column ordering, on the Jacobian of the third
/// step of a cavity (medians of 5 factorisations and 10 solves).
fn compare_orderings(n: usize, table: &mut Table) {
    let mut fluid = cavity(n, 1);
    for _ in 0..3 {
        fluid.solver.step(0.1).expect("a step");
    }
    let variants = [
        (ColumnOrdering::Colamd, FactorPrecision::Double),
        (ColumnOrdering::Amd, FactorPrecision::Double),
        (ColumnOrdering::NestedDissection, FactorPrecision::Double),
        (ColumnOrdering::Colamd, FactorPrecision::Single),
    ];
    for (ordering, precision) in variants {
        let timing = fluid
            .solver
            .time_lu(ordering, precision, (5, 10))
            .expect("an LU of the Jacobian");
        let (unknowns, residual) = (timing.unknowns, timing.relative_residual);
        let (symbolic, factorisation, solve) =
            (timing.symbolic, timing.factorisation, timing.solve);
        println!(
            "{:>6} nodes, {ordering:?} {precision:?}: symbolic {:.2} ms, LU {:.2} ms, solve {:.3} ms, residual {residual:.1e}",
            (n + 1) * (n + 1),
            symbolic * 1e3,
            factorisation * 1e3,
            solve * 1e3
        );
        table.push(vec![
            text((n + 1) * (n + 1)),
            text(unknowns),
            format!("{ordering:?}").to_lowercase(),
            format!("{precision:?}").to_lowercase(),
            cell(symbolic * 1e3, 4),
            cell(factorisation * 1e3, 4),
            cell(solve * 1e3, 4),
            format!("{residual:.2e}"),
        ]);
    }
}

const HEADER: [&str; 20] = [
    "nodes",
    "triangles",
    "unknowns",
    "newton_iterations_max",
    "setting",
    "repeats",
    "steps",
    "newton_per_step",
    "krylov_per_step",
    "factorisations_per_step",
    "assembly_ms",
    "assembly_ns_per_element",
    "factorisation_ms",
    "solve_ms",
    "step_median_ms",
    "step_mean_ms",
    "ratio_to_direct",
    "migflow_pardiso_ms",
    "migflow_scipy_ms",
    "aim_ms",
];

fn table(measured: &[Measured]) -> Table {
    let mut table = Table::new(&HEADER);
    for m in measured {
        let direct = measured
            .iter()
            .find(|d| d.nodes == m.nodes && d.newton == m.newton && d.setting == "direct")
            .map_or(f64::NAN, |d| d.step_mean);
        table.push(vec![
            text(m.nodes),
            text(m.triangles),
            text(3 * m.nodes),
            text(m.newton),
            m.setting.clone(),
            text(m.repeats),
            text(m.steps),
            cell(m.newton_iterations, 3),
            cell(m.krylov_iterations, 3),
            cell(m.factorisations, 3),
            cell(m.assembly * 1e3, 4),
            cell(m.assembly / m.triangles as f64 * 1e9, 4),
            cell(m.factorisation * 1e3, 4),
            cell(m.solve * 1e3, 4),
            cell(m.step_median * 1e3, 4),
            cell(m.step_mean * 1e3, 4),
            cell(m.step_mean / direct, 3),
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
    let setting = series.texts("setting");
    let columns = [
        number("nodes"),
        number("triangles"),
        number("newton_iterations_max"),
        number("repeats"),
        number("steps"),
        number("newton_per_step"),
        number("krylov_per_step"),
        number("factorisations_per_step"),
        ms("assembly_ms"),
        ms("factorisation_ms"),
        ms("solve_ms"),
        ms("step_median_ms"),
        ms("step_mean_ms"),
    ];
    (0..series.rows.len())
        .map(|k| {
            let c = |j: usize| columns[j][k];
            Measured {
                nodes: c(0) as usize,
                triangles: c(1) as usize,
                newton: c(2) as usize,
                setting: setting[k].clone(),
                repeats: c(3) as usize,
                steps: c(4) as usize,
                newton_iterations: c(5),
                krylov_iterations: c(6),
                factorisations: c(7),
                assembly: c(8),
                factorisation: c(9),
                solve: c(10),
                step_median: c(11),
                step_mean: c(12),
            }
        })
        .collect()
}
