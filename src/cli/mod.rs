//! The `sablier` command line: run, check, compare, sweep and list the plugins of
//! immersed granular flow cases, over whatever registry the binary was built with.

mod compare;
mod plugins;
mod progress;
mod run_case;
mod signals;
mod stats;
mod sweep;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use sablier_framework::Registry;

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
    Run(run_case::RunArgs),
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

/// Parses the command line and runs it with the plugins of `registry`.
pub fn main(registry: &Registry) -> ExitCode {
    let command = Cli::parse().command;
    if matches!(command, Command::Stats { .. } | Command::Plugins) {
        signals::default_sigpipe();
    }
    match command {
        Command::Run(args) => run_case::run(registry, args),
        Command::Check { case, overrides } => run_case::check(registry, &case, &overrides),
        Command::Compare {
            case,
            contact,
            out,
            overrides,
        } => compare::command(registry, &case, &contact, out, &overrides),
        Command::Sweep(args) => sweep::command(registry, args),
        Command::Stats { out_dir, columns } => stats::command(&out_dir, &columns),
        Command::Plugins => plugins::command(registry),
    }
}
