//! `sablier run` and `sablier check`: one case, run into its output folder or only
//! checked.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use crate::load_case_with;
use sablier_framework::output::{FolderMode, OutputFolder};
use sablier_framework::run::RunControl;
use sablier_framework::{Registry, RunError};

use crate::cli::{EXIT_INPUT, EXIT_RUN, progress, signals};

/// What `sablier run` was given.
#[derive(clap::Args)]
pub struct RunArgs {
    pub case: PathBuf,
    /// Output folder. Default: out/<case file name>.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override a case value, e.g. --set contact.nscd.tolerance=1e-6 (repeatable).
    #[arg(long = "set", value_name = "KEY.PATH=VALUE")]
    pub overrides: Vec<String>,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
    /// Write into a non-empty folder that Sablier did not write (its files stay).
    #[arg(long)]
    pub force: bool,
    /// Continue the run in OUT_DIR from its checkpoint, appending to its outputs.
    #[arg(long, value_name = "OUT_DIR", conflicts_with_all = ["out", "force"])]
    pub resume: Option<PathBuf>,
}

/// The `run` subcommand.
pub fn run(registry: &Registry, args: RunArgs) -> ExitCode {
    let RunArgs {
        case,
        out,
        overrides,
        quiet,
        force,
        resume,
    } = args;
    let (_, mut sim) = match load_case_with(registry, &case, &overrides) {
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
    let result = sablier_framework::run::run_in(&mut sim, folder, &case, &control, &mut |p| {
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

/// The `check` subcommand.
pub fn check(registry: &Registry, case: &Path, overrides: &[String]) -> ExitCode {
    match load_case_with(registry, case, overrides) {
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
    }
}
