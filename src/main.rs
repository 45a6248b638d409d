//! `sablier`: run, check and list the plugins of immersed granular flow cases.

mod compare;
mod progress;
mod signals;
mod stats;
mod sweep;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use sablier::{builtin_registry, load_case};
use sablier_framework::RunError;
use sablier_framework::output::{FolderMode, OutputFolder};
use sablier_framework::run::RunControl;

/// Exit code of bad input: the case cannot run as written.
const EXIT_INPUT: u8 = 2;
/// Exit code of a run that stopped midway.
const EXIT_RUN: u8 = 1;

#[derive(Parser)]
#[command(
    name = "sablier",
    version,
    about = "Immersed granular flows: NSCD grains, volume-averaged Navier–Stokes, plugins chosen in TOML"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a case and write summary.json, series.csv and ParaView files.
    Run {
        case: PathBuf,
        /// Output folder. Default: out/<case file name>.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override a case value, e.g. --set contact.nscd.tolerance=1e-6 (repeatable).
        #[arg(long = "set", value_name = "KEY.PATH=VALUE")]
        overrides: Vec<String>,
        /// Print nothing but errors.
        #[arg(long, short)]
        quiet: bool,
        /// Write into a non-empty folder that Sablier did not write (its files stay).
        #[arg(long)]
        force: bool,
        /// Continue the run in OUT_DIR from its checkpoint, appending to its outputs.
        #[arg(long, value_name = "OUT_DIR", conflicts_with_all = ["out", "force"])]
        resume: Option<PathBuf>,
    },
    /// Check a case without running it.
    Check {
        case: PathBuf,
        #[arg(long = "set", value_name = "KEY.PATH=VALUE")]
        overrides: Vec<String>,
    },
    /// Run a case once per contact model and print the models side by side (also
    /// written as DIR/compare.csv).
    Compare {
        case: PathBuf,
        /// Contact models, comma-separated, e.g. --contact nscd,rapier.
        #[arg(long, value_delimiter = ',', required = true)]
        contact: Vec<String>,
        /// Output folder: one sub-folder per model. Default: out/<case file name>-compare.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override a case value for every model (repeatable).
        #[arg(long = "set", value_name = "KEY.PATH=VALUE")]
        overrides: Vec<String>,
    },
    /// Run a case over the grid of every combination of --param lists and tabulate the
    /// steady-state means of --observe columns (DIR/sweep.csv and PNG plots).
    Sweep(sweep::Args),
    /// Steady-state mean, standard error and autocorrelation time of series.csv columns
    /// (printed and written as OUT_DIR/stats.csv).
    Stats {
        out_dir: PathBuf,
        /// A column of series.csv (repeatable).
        #[arg(long = "column", value_name = "NAME", required = true)]
        columns: Vec<String>,
    },
    /// List the registered plugins.
    Plugins,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Run {
            case,
            out,
            overrides,
            quiet,
            force,
            resume,
        } => {
            let (_, mut sim) = match load_case(&case, &overrides) {
                Ok(loaded) => loaded,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(EXIT_INPUT);
                }
            };
            let mode = match (&resume, force) {
                (Some(_), _) => FolderMode::Resume,
                (None, true) => FolderMode::Force,
                (None, false) => FolderMode::Fresh,
            };
            let out = resume
                .clone()
                .or(out)
                .unwrap_or_else(|| PathBuf::from("out").join(case.file_stem().unwrap_or_default()));
            let folder = match OutputFolder::prepare(&out, mode) {
                Ok(folder) => folder,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(EXIT_INPUT);
                }
            };
            let mut display = progress::Display::new(quiet, sim.settings.end_time);
            signals::install();
            let control = RunControl {
                resume: resume.is_some(),
                interrupt: Some(&signals::INTERRUPT),
            };
            let result =
                sablier_framework::run::run_in(&mut sim, folder, &case, &control, &mut |p| {
                    display.update(p)
                });
            display.finish();
            match result {
                Err(RunError::Input(e)) => {
                    eprintln!("error: {e}");
                    ExitCode::from(EXIT_INPUT)
                }
                Ok(summary) if summary.status == "interrupted" => {
                    eprintln!(
                        "interrupted at t = {} s: checkpoint and summary written to {}; continue with --resume {}",
                        summary.simulated_time,
                        out.display(),
                        out.display()
                    );
                    ExitCode::from(signals::exit_code())
                }
                Ok(summary) => {
                    if !quiet {
                        println!(
                            "{}: {} steps to t = {} s in {:.2} s; {} grains, {} lost; output in {}",
                            summary.case,
                            summary.steps,
                            summary.simulated_time,
                            summary.wall_time,
                            summary.grains,
                            summary.grains_lost,
                            out.display()
                        );
                    }
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!(
                        "error: run stopped: {e}\n(last state and summary written to {})",
                        out.display()
                    );
                    ExitCode::from(EXIT_RUN)
                }
            }
        }
        Command::Check { case, overrides } => match load_case(&case, &overrides) {
            Ok((_, sim)) => {
                println!(
                    "{}: ok — {} grains, {} walls; contact `{}`, fluid `{}`, scenario `{}`",
                    case.display(),
                    sim.state.grains.len(),
                    sim.state.walls.len(),
                    sim.plugins.contact,
                    sim.plugins.fluid,
                    sim.plugins.scenario
                );
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(EXIT_INPUT)
            }
        },
        Command::Compare {
            case,
            contact,
            out,
            overrides,
        } => {
            let out = out.unwrap_or_else(|| compare::default_out(&case));
            let rows = match compare::compare(&case, &contact, &overrides, &out) {
                Ok(rows) => rows,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(EXIT_INPUT);
                }
            };
            print!("{}", compare::table(&rows));
            let csv = out.join("compare.csv");
            if let Err(e) = compare::write_csv(&rows, &csv) {
                eprintln!("error: cannot write {}: {e}", csv.display());
                return ExitCode::from(EXIT_RUN);
            }
            println!("table written to {}", csv.display());
            match rows.iter().all(|r| r.status == "completed") {
                true => ExitCode::SUCCESS,
                false => ExitCode::from(EXIT_RUN),
            }
        }
        Command::Sweep(args) => sweep::command(args),
        Command::Stats { out_dir, columns } => stats::command(&out_dir, &columns),
        Command::Plugins => {
            let registry = builtin_registry();
            let families: [(&str, Vec<(&str, &str)>); 4] = [
                (
                    "contact.solver",
                    registry
                        .contact
                        .iter()
                        .map(|(n, e)| (*n, e.description))
                        .collect(),
                ),
                ("fluid.solver", {
                    let mut v = vec![(
                        sablier_framework::registry::NO_FLUID,
                        "no fluid: a dry scene builds no mesh and no porosity",
                    )];
                    v.extend(registry.fluid.iter().map(|(n, e)| (*n, e.description)));
                    v
                }),
                (
                    "drag.law",
                    registry
                        .drag
                        .iter()
                        .map(|(n, e)| (*n, e.description))
                        .collect(),
                ),
                (
                    "scenario.kind",
                    registry
                        .scenario
                        .iter()
                        .map(|(n, e)| (*n, e.description))
                        .collect(),
                ),
            ];
            for (family, entries) in families {
                println!("{family}:");
                if entries.is_empty() {
                    println!("  (none registered)");
                }
                for (name, description) in entries {
                    println!("  {name:<16} {description}");
                }
            }
            ExitCode::SUCCESS
        }
    }
}
