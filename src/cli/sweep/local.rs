//! Running a sweep's points on this machine: each point is `sablier run CASE --set ...
//! --out DIR/point-K --quiet` in a child process of this same binary, `jobs` at a time.
//! A point whose `summary.json` says completed with the point's case hash is skipped; one
//! that says interrupted, with the hash and a checkpoint, goes on with `--resume`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use super::grid::{Manifest, Point};
use super::table::{INTERRUPTED, point_state};
use crate::cli::signals::{self, INTERRUPT};

/// Counts for the progress line.
struct Progress {
    started: Instant,
    total: usize,
    done: usize,
    failed: usize,
}

impl Progress {
    /// "point-3 completed in 2.1 s; 4/8 done, 1 failed, elapsed 10.2 s, ETA 12.0 s".
    fn report(&mut self, point: &Point, outcome: &Result<bool, String>, seconds: f64) {
        let ok = outcome.is_ok();
        self.done += 1;
        self.failed += usize::from(!ok);
        let elapsed = self.started.elapsed().as_secs_f64();
        let eta = elapsed / self.done as f64 * (self.total - self.done) as f64;
        eprintln!(
            "sweep: {} {} in {seconds:.1} s; {}/{} done, {} failed, elapsed {elapsed:.1} s, ETA {eta:.1} s",
            point.folder(),
            match outcome {
                Ok(true) => "completed (resumed from its checkpoint)",
                Ok(false) => "completed",
                Err(_) => "failed",
            },
            self.done,
            self.total,
            self.failed
        );
    }
}

/// Runs the points of `manifest` not yet done into `dir`, `jobs` at a time. Returns the
/// error of each point that stopped without writing a summary (its stderr).
pub fn run(dir: &Path, manifest: &Manifest, jobs: usize) -> BTreeMap<usize, String> {
    let pending: Vec<&Point> = manifest
        .points
        .iter()
        .filter(|p| p.refused.is_none() && point_state(dir, p).0 != "completed")
        .collect();
    let refused = manifest
        .points
        .iter()
        .filter(|p| p.refused.is_some())
        .count();
    let done = manifest.points.len() - pending.len() - refused;
    let jobs = jobs.clamp(1, pending.len().max(1));
    eprintln!(
        "sweep: {} points: {done} already done, {refused} refused at load, {} to run, {jobs} at a time",
        manifest.points.len(),
        pending.len()
    );
    let exe = std::env::current_exe().unwrap_or_else(|_| PathBuf::from("sablier"));
    let threads = threads_per_point(jobs);
    let next = AtomicUsize::new(0);
    let progress = Mutex::new(Progress {
        started: Instant::now(),
        total: pending.len(),
        done: 0,
        failed: 0,
    });
    let errors = Mutex::new(BTreeMap::new());
    signals::install();
    std::thread::scope(|scope| {
        for _ in 0..jobs {
            scope.spawn(|| {
                while let Some(point) = pending.get(next.fetch_add(1, Ordering::SeqCst)) {
                    // After SIGINT/SIGTERM the running points checkpoint and stop (the
                    // signal reaches them too); no new one starts, and the table is written.
                    if INTERRUPT.load(Ordering::SeqCst) {
                        break;
                    }
                    let clock = Instant::now();
                    let outcome = run_point(&exe, dir, manifest, point, threads.as_deref());
                    let seconds = clock.elapsed().as_secs_f64();
                    let mut shown = progress.lock().expect("no panic holds it");
                    shown.report(point, &outcome, seconds);
                    drop(shown);
                    if let Err(e) = outcome {
                        errors
                            .lock()
                            .expect("no panic holds it")
                            .insert(point.index, e);
                    }
                }
            });
        }
    });
    errors.into_inner().expect("no panic holds it")
}

/// Rayon threads for each child: the cores shared among the jobs, unless the user set
/// `RAYON_NUM_THREADS` (results do not depend on it: tests/determinism.rs).
fn threads_per_point(jobs: usize) -> Option<String> {
    if std::env::var_os("RAYON_NUM_THREADS").is_some() {
        return None;
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    Some((cores / jobs).max(1).to_string())
}

/// Runs one point: whether it resumed, or the child's error text when it failed.
fn run_point(
    exe: &Path,
    dir: &Path,
    manifest: &Manifest,
    point: &Point,
    threads: Option<&str>,
) -> Result<bool, String> {
    let mut command = Command::new(exe);
    command.arg("run").arg(&manifest.case);
    for o in point.overrides(manifest) {
        command.arg("--set").arg(o);
    }
    let folder = dir.join(point.folder());
    // An interrupted point of this case goes on from its checkpoint.
    let resume =
        point_state(dir, point).1 == INTERRUPTED && folder.join("checkpoint.bin").is_file();
    let flag = if resume { "--resume" } else { "--out" };
    command.arg(flag).arg(folder).arg("--quiet");
    if let Some(threads) = threads {
        command.env("RAYON_NUM_THREADS", threads);
    }
    let output = command
        .output()
        .map_err(|e| format!("cannot start {}: {e}", exe.display()))?;
    if output.status.success() {
        return Ok(resume);
    }
    let stderr = String::from_utf8_lossy(&output.stderr);
    let message = stderr
        .lines()
        .filter_map(|l| l.strip_prefix("error: "))
        .collect::<Vec<_>>()
        .join(" ");
    Err(match message.is_empty() {
        true => format!("exited with {:?}: {}", output.status.code(), stderr.trim()),
        false => message,
    })
}
