//! `sablier sweep`: a case run over the grid of every combination of `--param` lists,
//! on this machine (`--out DIR`, `--jobs N` at a time) or planned as a SLURM job array
//! (`--plan DIR`) and collected afterwards (`--collect DIR`). Either way `DIR/sweep.csv`
//! holds one row per point: its values, its status and error, and the steady-state
//! statistics of each `--observe` column; `DIR/COLUMN-vs-KEY.png` plots them.

mod grid;
mod local;
mod plan;
mod table;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use sablier_framework::output::{FolderMode, OutputFolder};

use crate::cli::{EXIT_INPUT, EXIT_RUN};
use grid::{MANIFEST, Manifest};
use sablier_framework::Registry;

#[derive(clap::Args)]
pub struct Args {
    /// The case file (not with --collect).
    #[arg(required_unless_present = "collect")]
    case: Option<PathBuf>,
    /// A swept value list, e.g. --param 'friction."glass/glass"=[0, 0.2, 0.5]' (repeatable).
    #[arg(
        long = "param",
        value_name = "KEY.PATH=[V1, V2, ...]",
        required_unless_present = "collect"
    )]
    params: Vec<String>,
    /// Override a case value for every point (repeatable).
    #[arg(long = "set", value_name = "KEY.PATH=VALUE")]
    overrides: Vec<String>,
    /// A series.csv column whose steady-state mean and standard error go in the table (repeatable).
    #[arg(long = "observe", value_name = "COLUMN")]
    observe: Vec<String>,
    /// Output folder. Default: out/<case file name>-sweep.
    #[arg(long, conflicts_with_all = ["plan", "collect"])]
    out: Option<PathBuf>,
    /// Write the points' case files and a SLURM job-array script into DIR; run nothing.
    #[arg(long, value_name = "DIR", conflicts_with = "collect")]
    plan: Option<PathBuf>,
    /// Build the table and plots of DIR from what its points wrote.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["case", "params", "overrides", "observe", "jobs", "force"])]
    collect: Option<PathBuf>,
    /// Points run at a time. Default: the cores.
    #[arg(long)]
    jobs: Option<usize>,
    /// Write into a non-empty folder that Sablier did not write.
    #[arg(long)]
    force: bool,
}

fn input_error(message: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {message}");
    ExitCode::from(EXIT_INPUT)
}

/// The `sweep` subcommand.
pub fn command(registry: &Registry, args: Args) -> ExitCode {
    if let Some(dir) = &args.collect {
        return collect(dir);
    }
    let case = args.case.clone().expect("clap requires it");
    let manifest = match build_manifest(registry, &case, &args) {
        Ok(manifest) => manifest,
        Err(e) => return input_error(e),
    };
    let mode = if args.force {
        FolderMode::Force
    } else {
        FolderMode::Fresh
    };
    let target = args.plan.clone().or(args.out.clone());
    let dir = target.unwrap_or_else(|| {
        let stem = case.file_stem().unwrap_or_default().to_string_lossy();
        PathBuf::from("out").join(format!("{stem}-sweep"))
    });
    let mut folder = match OutputFolder::prepare(&dir, mode) {
        Ok(folder) => folder,
        Err(e) => return input_error(e),
    };
    if args.plan.is_some() {
        if let Err(e) = plan::write(&mut folder, &manifest) {
            return input_error(e);
        }
        println!(
            "planned {} points in {}: submit with `sbatch {}`, then `sablier sweep --collect {}`",
            manifest
                .points
                .iter()
                .filter(|p| p.refused.is_none())
                .count(),
            dir.display(),
            dir.join(plan::SCRIPT).display(),
            dir.display()
        );
        return ExitCode::SUCCESS;
    }
    if let Err(e) = write(&mut folder, MANIFEST, &manifest.to_json()) {
        return input_error(e);
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let launch = local::run(&dir, &manifest, args.jobs.unwrap_or(cores));
    finish(&mut folder, &manifest, &launch)
}

/// Parses the lists and loads every point.
fn build_manifest(registry: &Registry, case: &Path, args: &Args) -> Result<Manifest, String> {
    let params = args
        .params
        .iter()
        .map(|p| grid::parse_param(p))
        .collect::<Result<Vec<_>, _>>()?;
    let manifest = grid::plan(
        registry,
        case,
        &args.overrides,
        params,
        args.observe.clone(),
    )?;
    if let Some(refused) = manifest
        .points
        .iter()
        .map(|p| p.refused.as_ref())
        .collect::<Option<Vec<_>>>()
    {
        // Every point is refused: the sweep itself is bad input.
        return Err(format!("no point can run; the first: {}", refused[0]));
    }
    if let Some(0) = args.jobs {
        return Err("--jobs must be at least 1".into());
    }
    Ok(manifest)
}

/// `--collect DIR`.
fn collect(dir: &Path) -> ExitCode {
    let manifest = match Manifest::read(dir) {
        Ok(manifest) => manifest,
        Err(e) => return input_error(e),
    };
    let mut folder = match OutputFolder::prepare(dir, FolderMode::Resume) {
        Ok(folder) => folder,
        Err(e) => return input_error(e),
    };
    finish(&mut folder, &manifest, &BTreeMap::new())
}

fn write(folder: &mut OutputFolder, name: &str, text: &str) -> Result<(), String> {
    let path = folder.file(name).map_err(|e| e.to_string())?;
    std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))
}

/// Writes `sweep.csv` and the plots; exit 0 when every point completed, else 1.
fn finish(
    folder: &mut OutputFolder,
    manifest: &Manifest,
    launch: &BTreeMap<usize, String>,
) -> ExitCode {
    let dir = folder.path.clone();
    let rows: Vec<table::Row> = manifest
        .points
        .iter()
        .map(|point| {
            let mut row = table::row(&dir, manifest, point);
            if let (Some(error), "not run") = (launch.get(&point.index), row.status) {
                (row.status, row.error) = ("failed", error.clone());
            }
            row
        })
        .collect();
    if let Err(e) = write(folder, "sweep.csv", &table::csv(manifest, &rows)) {
        eprintln!("error: {e}");
        return ExitCode::from(EXIT_RUN);
    }
    let plots = match table::plots(folder, manifest, &rows) {
        Ok(plots) => plots,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(EXIT_RUN);
        }
    };
    let count = |s: &str| rows.iter().filter(|r| r.status == s).count();
    println!(
        "{}: {} points, {} completed, {} failed, {} not run; {} plots",
        dir.join("sweep.csv").display(),
        rows.len(),
        count("completed"),
        count("failed"),
        count("not run"),
        plots.len()
    );
    for (point, row) in manifest
        .points
        .iter()
        .zip(&rows)
        .filter(|(_, r)| r.status == "failed")
    {
        eprintln!("{} failed: {}", point.folder(), row.error);
    }
    match count("completed") == rows.len() {
        true => ExitCode::SUCCESS,
        false => ExitCode::from(EXIT_RUN),
    }
}
