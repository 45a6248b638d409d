//! The run loop: steps to each output time, writes the outputs, and on failure leaves a
//! readable last frame and a summary that says what went wrong.

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use crate::broadphase::CellGrid;
use crate::checkpoint::{self, OutputMarks};
use crate::fingerprint::{Fingerprint, hash_state};
use crate::output::{
    FolderMode, OutputFolder, PvdCollection, SeriesWriter, SolverStatistics, Summary, fluid_vtu,
    grains_vtu, walls_vtu,
};
use crate::plugin::Observation;
use crate::setup::Simulation;
use crate::step::{StepWorkspace, step};
use crate::{RunError, Vec2};

mod columns;

pub use columns::column_names;
use columns::{FrameRow, SERIES, STEPS, StepRow, WALL};

/// Where the run is, for a progress display.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    pub time: f64,
    pub end_time: f64,
    pub steps: u64,
}

/// Sums over one output interval.
#[derive(Default)]
struct Interval {
    duration: f64,
    steps: u64,
    wall_impulse: Vec<Vec2>,
    contacts: usize,
    iterations: f64,
    /// Largest residual reported in the interval; `None` if no solve measured one.
    residual: Option<f64>,
}

struct Outputs {
    folder: OutputFolder,
    /// Where the outputs were at the last checkpoint (or the resumed one).
    marks: OutputMarks,
    series: SeriesWriter,
    steps: Option<SeriesWriter>,
    grains_pvd: Option<PvdCollection>,
    walls_pvd: Option<PvdCollection>,
    fluid_pvd: Option<PvdCollection>,
    grid: CellGrid,
    pairs: Vec<(u32, u32)>,
    last_row: Vec<(String, Observation)>,
    names: Vec<String>,
    max_penetration: f64,
}

/// Runs `sim` to its end time, writing into `out_dir` (created if needed), which must be
/// empty or Sablier's own ([`OutputFolder`]).
pub fn run(
    sim: &mut Simulation,
    out_dir: &Path,
    case_file: &Path,
    progress: &mut dyn FnMut(Progress),
) -> Result<Summary, RunError> {
    let folder =
        OutputFolder::prepare(out_dir, FolderMode::Fresh).map_err(|e| RunError::Stage {
            stage: "output folder",
            message: e.to_string(),
        })?;
    run_in(sim, folder, case_file, &RunControl::default(), progress)
}

/// How a run starts and when it stops early.
#[derive(Default)]
pub struct RunControl<'a> {
    /// Continue from the output folder's checkpoint (`--resume`).
    pub resume: bool,
    /// Raised by a signal: the run goes on to the next output time, writes a checkpoint
    /// there and stops with `"status": "interrupted"`.
    pub interrupt: Option<&'a AtomicBool>,
}

/// Runs `sim` to its end time, writing into the prepared `folder`. A checkpoint that
/// cannot be resumed is `RunError::Input`, and nothing is written.
pub fn run_in(
    sim: &mut Simulation,
    mut folder: OutputFolder,
    case_file: &Path,
    control: &RunControl<'_>,
    progress: &mut dyn FnMut(Progress),
) -> Result<Summary, RunError> {
    let started = Instant::now();
    let mut ws = StepWorkspace::default();
    let resume = match control.resume {
        true => Some(checkpoint::read(&folder.path, sim, &mut ws).map_err(RunError::Input)?),
        false => None,
    };
    let names = column_names(sim);
    let marks = resume.as_ref().map(|r| r.marks.clone()).unwrap_or_default();
    let series = |folder: &mut OutputFolder, name: &str, columns: &[String], length: u64| {
        let path = folder.file(name)?;
        match resume.is_some() {
            true => SeriesWriter::resume(&path, columns.len(), length),
            false => SeriesWriter::create(&path, columns),
        }
    };
    let pvd = |on: bool, stem: &str, k: usize| {
        on.then(|| PvdCollection::resumed(stem, marks.pvd[k].clone()))
    };
    let vtk = sim.settings.vtk;
    let mut outputs = Outputs {
        series: series(&mut folder, "series.csv", &names, marks.series_length)?,
        steps: match sim.settings.step_log {
            true => Some(series(
                &mut folder,
                "steps.csv",
                &columns::names(&STEPS).collect::<Vec<_>>(),
                marks.steps_length,
            )?),
            false => None,
        },
        grains_pvd: pvd(vtk, "grains", 0),
        walls_pvd: pvd(vtk && !sim.state.walls.is_empty(), "walls", 1),
        fluid_pvd: pvd(
            vtk && sim.fluid.as_ref().is_some_and(|f| f.frame().is_some()),
            "fluid",
            2,
        ),
        marks,
        folder,
        grid: CellGrid::default(),
        pairs: Vec::new(),
        last_row: Vec::new(),
        names,
        max_penetration: 0.0,
    };
    for pvd in [&outputs.grains_pvd, &outputs.walls_pvd, &outputs.fluid_pvd]
        .into_iter()
        .flatten()
    {
        pvd.write_index(&mut outputs.folder)?;
    }
    ws.report
        .reset(sim.state.grains.len(), sim.state.walls.len());
    let mut stats = resume.map(|r| r.stats).unwrap_or_default();
    let mut interval = Interval::default();
    let result = run_loop(
        sim,
        &mut ws,
        &mut outputs,
        &mut interval,
        &mut stats,
        control,
        progress,
    );
    if result.is_err() && !matches!(result, Err(RunError::Input(_))) {
        // The state is the last accepted one: write it so the failure can be inspected.
        let _ = write_frame(sim, &mut ws, &mut outputs, &mut interval);
    }
    stats.retried_steps = ws.retries;
    stats.fluid_steps = ws.fluid.steps;
    stats.fluid_retries = ws.fluid.retries;
    stats.rejected_updates = ws.rejected_updates;
    stats.contact_counters = sim
        .contact
        .counters()
        .into_iter()
        .map(|(name, count)| (name.to_owned(), count))
        .collect();
    if sim.state.steps > 0 {
        stats.mean_contacts /= sim.state.steps as f64;
        stats.mean_iterations /= sim.state.steps as f64;
    }
    let summary = Summary {
        case: sim.settings.name.clone(),
        case_file: case_file.display().to_string(),
        plugins: sim.plugins.clone(),
        status: match result {
            Ok(Ending::Completed) => "completed",
            Ok(Ending::Interrupted) => "interrupted",
            Err(_) => "failed",
        }
        .into(),
        error: result.as_ref().err().map(|e| e.to_string()),
        steps: sim.state.steps,
        simulated_time: sim.state.time,
        wall_time: started.elapsed().as_secs_f64(),
        stage_time: ws.times.clone(),
        grains: sim.state.grains.len(),
        grains_lost: sim.state.grains.lost_count(),
        solver: stats,
        state_hash: format!("{:016x}", state_hash(sim, &ws)),
        case_hash: format!("{:016x}", sim.settings.text_hash),
        final_observables: outputs
            .last_row
            .iter()
            .filter_map(|(name, v)| match v {
                Observation::Number(x) => Some((name.clone(), *x)),
                Observation::Text(_) => None,
            })
            .collect(),
    };
    summary.write(&mut outputs.folder)?;
    result.map(|_| summary)
}

/// How a run loop ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Ending {
    Completed,
    Interrupted,
}

/// The hash of `sim`'s state: the framework's part and the fluid's.
pub fn state_hash(sim: &Simulation, ws: &StepWorkspace) -> u64 {
    let mut hash = Fingerprint::default();
    hash_state(&sim.state, ws, &mut hash);
    if let Some(fluid) = &sim.fluid {
        fluid.fingerprint(&mut hash);
    }
    hash.finish()
}

fn run_loop(
    sim: &mut Simulation,
    ws: &mut StepWorkspace,
    outputs: &mut Outputs,
    interval: &mut Interval,
    stats: &mut SolverStatistics,
    control: &RunControl<'_>,
    progress: &mut dyn FnMut(Progress),
) -> Result<Ending, RunError> {
    let settings = sim.settings.clone();
    let first = match control.resume {
        true => outputs.marks.frame,
        false => {
            write_frame(sim, ws, outputs, interval)?;
            1
        }
    };
    let frames = (settings.end_time / settings.output_every - 1e-9).ceil() as u64;
    for frame in first..=frames {
        let target = (frame as f64 * settings.output_every).min(settings.end_time);
        while sim.state.time < target {
            let remaining = target - sim.state.time;
            let dt = step(sim, ws, remaining).map_err(|e| e.at(sim.state.time, sim.state.steps))?;
            if dt == remaining {
                sim.state.time = target;
            }
            accumulate(interval, stats, ws, dt);
            if let Some(log) = outputs.steps.as_mut() {
                log_step(log, sim, ws, dt)?;
            }
        }
        write_frame(sim, ws, outputs, interval)?;
        check_overlap(sim, outputs)?;
        progress(Progress {
            time: sim.state.time,
            end_time: settings.end_time,
            steps: sim.state.steps,
        });
        let interrupted = control.interrupt.is_some_and(|i| i.load(Ordering::SeqCst));
        // Not at an end time that cut the last output interval short: a longer run would
        // not pass through that state, and its resume would differ from it.
        let regular = target == frame as f64 * settings.output_every;
        let due = regular
            && settings.checkpoint_every.is_some_and(|every| {
                sim.state.time >= outputs.marks.checkpoint_time + every * (1.0 - 1e-9)
            });
        if (interrupted && regular) || due {
            outputs.marks.frame = frame + 1;
            outputs.marks.series_length = outputs.series.length;
            outputs.marks.steps_length = outputs.steps.as_ref().map_or(0, |s| s.length);
            outputs.marks.checkpoint_time = sim.state.time;
            for (k, pvd) in [&outputs.grains_pvd, &outputs.walls_pvd, &outputs.fluid_pvd]
                .into_iter()
                .enumerate()
            {
                outputs.marks.pvd[k] = pvd.as_ref().map(|p| p.frames.clone()).unwrap_or_default();
            }
            checkpoint::write(sim, ws, stats, &outputs.marks, &mut outputs.folder)?;
        }
        if interrupted && frame < frames {
            return Ok(Ending::Interrupted);
        }
    }
    Ok(Ending::Completed)
}

/// Overlap beyond this fraction of the smallest radius means the contact solution is
/// garbage (grains pass through each other): the run stops rather than go on.
const OVERLAP_LIMIT: f64 = 0.5;

fn check_overlap(sim: &Simulation, outputs: &Outputs) -> Result<(), RunError> {
    let limit = OVERLAP_LIMIT * sim.state.grains.min_radius().unwrap_or(f64::INFINITY);
    if outputs.max_penetration > limit {
        return Err(RunError::Stage {
            stage: "overlap check",
            message: format!(
                "grains overlap by {:.3e} m at t = {:.6e} s, more than half the smallest radius",
                outputs.max_penetration, sim.state.time
            ),
        });
    }
    Ok(())
}

fn log_step(
    log: &mut SeriesWriter,
    sim: &Simulation,
    ws: &StepWorkspace,
    dt: f64,
) -> Result<(), RunError> {
    let source = StepRow {
        time: sim.state.time,
        dt,
        ws,
    };
    let row = STEPS.map(|column| (column.value)(&source));
    log.row(&row)
}

fn accumulate(interval: &mut Interval, stats: &mut SolverStatistics, ws: &StepWorkspace, dt: f64) {
    let report = &ws.report;
    interval.duration += dt;
    interval.steps += 1;
    if interval.wall_impulse.len() != report.wall_impulse.len() {
        interval
            .wall_impulse
            .resize(report.wall_impulse.len(), Vec2::zeros());
    }
    for (sum, impulse) in interval.wall_impulse.iter_mut().zip(&report.wall_impulse) {
        *sum += impulse;
    }
    interval.contacts += report.contacts;
    interval.iterations += report.iterations;
    interval.residual = larger(interval.residual, report.residual);
    stats.mean_contacts += report.contacts as f64;
    stats.max_contacts = stats.max_contacts.max(report.contacts);
    stats.mean_iterations += report.iterations;
    stats.max_iterations = stats.max_iterations.max(report.iterations);
    stats.contact_updates += report.updates;
    stats.max_residual = larger(stats.max_residual, report.residual);
    if report.tolerance.is_some() {
        stats.tolerance = report.tolerance;
    }
}

/// The larger of two residuals, either of which may be unmeasured.
fn larger(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(x), Some(y)) => Some(x.max(y)),
        (x, y) => x.or(y),
    }
}

fn write_frame(
    sim: &mut Simulation,
    ws: &mut StepWorkspace,
    outputs: &mut Outputs,
    interval: &mut Interval,
) -> Result<(), RunError> {
    let clock = Instant::now();
    let state = &sim.state;
    outputs.max_penetration =
        crate::observe::max_penetration(state, &mut outputs.grid, &mut outputs.pairs);
    let source = FrameRow {
        state,
        interval,
        max_penetration: outputs.max_penetration,
    };
    let mut values = Vec::with_capacity(outputs.names.len());
    values.extend(SERIES.iter().map(|column| (column.value)(&source)));
    for k in 0..state.walls.len() {
        let force = match interval.wall_impulse.get(k) {
            Some(impulse) if interval.duration > 0.0 => impulse / interval.duration,
            _ => Vec2::zeros(),
        };
        values.extend(
            WALL.iter()
                .map(|(_, axis)| Observation::Number(axis(force))),
        );
    }
    sim.scenario.observe(state, &mut values);
    if let Some(fluid) = sim.fluid.as_mut() {
        fluid.observe(state, &mut values);
    }
    outputs.series.row(&values)?;
    if let Some(pvd) = outputs.grains_pvd.as_mut() {
        pvd.add(
            &mut outputs.folder,
            state.time,
            &grains_vtu(&state.grains, &ws.report.contacts_per_grain),
        )?;
    }
    if let Some(pvd) = outputs.walls_pvd.as_mut() {
        pvd.add(&mut outputs.folder, state.time, &walls_vtu(&state.walls))?;
    }
    if let (Some(pvd), Some(frame)) = (
        outputs.fluid_pvd.as_mut(),
        sim.fluid.as_ref().and_then(|f| f.frame()),
    ) {
        pvd.add(&mut outputs.folder, state.time, &fluid_vtu(&frame))?;
    }
    outputs.last_row = outputs.names.iter().cloned().zip(values).collect();
    *interval = Interval::default();
    ws.times.output += clock.elapsed().as_secs_f64();
    Ok(())
}
