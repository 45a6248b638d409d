//! Helpers shared by the benchmarks: settings from the environment, running a case
//! in-process into a folder under `target/`, reading `series.csv`, writing CSV tables and
//! PNG plots into `benches/results/`.

#![allow(dead_code)]

use std::fmt::Display;
use std::path::{Path, PathBuf};
use std::time::Instant;

use sablier::framework::output::Summary;

/// A case file of `cases/` by name.
pub fn case(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cases")
        .join(name)
}

/// `benches/results/`, created if missing.
pub fn results_dir() -> PathBuf {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/results");
    std::fs::create_dir_all(&dir).expect("benches/results can be created");
    dir
}

/// A fresh output folder under `target/` for one run.
pub fn scratch(label: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("bench")
        .join(label);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// A number from the environment, or `default` when unset.
pub fn env_number<T: std::str::FromStr>(name: &str, default: T) -> T {
    match std::env::var(name) {
        Ok(text) if !text.trim().is_empty() => text
            .trim()
            .parse()
            .unwrap_or_else(|_| panic!("{name}={text} is not a number")),
        _ => default,
    }
}

/// Extra `--set` overrides from `SABLIER_BENCH_SET`, separated by ';'.
pub fn extra_overrides() -> Vec<String> {
    std::env::var("SABLIER_BENCH_SET")
        .unwrap_or_default()
        .split(';')
        .map(str::trim)
        .filter(|o| !o.is_empty())
        .map(String::from)
        .collect()
}

/// Runs `case_path` with `overrides` into `out_dir`; panics on any error.
pub fn run_case(case_path: &Path, overrides: &[String], out_dir: &Path) -> Summary {
    try_run_case(case_path, overrides, out_dir)
        .unwrap_or_else(|e| panic!("{}: {e}", case_path.display()))
}

/// Runs `case_path` with `overrides` into `out_dir`; a bad case or a failed run is the
/// error's text (the run's outputs up to the failure stay in `out_dir`).
pub fn try_run_case(
    case_path: &Path,
    overrides: &[String],
    out_dir: &Path,
) -> Result<Summary, String> {
    let (_, mut sim) = sablier::load_case(case_path, overrides).map_err(|e| e.to_string())?;
    let summary = sablier::framework::run::run(&mut sim, out_dir, case_path, &mut |_| {})
        .map_err(|e| e.to_string())?;
    match summary.status.as_str() {
        "completed" => Ok(summary),
        _ => Err(summary.error.unwrap_or(summary.status)),
    }
}

/// Seconds since `start`.
pub fn seconds_since(start: Instant) -> f64 {
    start.elapsed().as_secs_f64()
}

/// CPU seconds (user plus system) this process has used, all its threads together: on a
/// shared machine it moves less with the load than the wall time does.
pub fn cpu_seconds() -> f64 {
    // SAFETY: getrusage writes one plain struct that we own.
    let usage = unsafe {
        let mut usage = std::mem::zeroed::<libc::rusage>();
        libc::getrusage(libc::RUSAGE_SELF, &mut usage);
        usage
    };
    let seconds = |t: libc::timeval| t.tv_sec as f64 + 1e-6 * t.tv_usec as f64;
    seconds(usage.ru_utime) + seconds(usage.ru_stime)
}

/// Median of `values` (mean of the two middle ones for an even count).
pub fn median(values: &[f64]) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len();
    match n {
        0 => f64::NAN,
        _ if n % 2 == 1 => sorted[n / 2],
        _ => 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]),
    }
}

/// `count` values from `low` to `high`, evenly spaced in logarithm.
pub fn log_spaced(low: f64, high: f64, count: usize) -> Vec<f64> {
    if count < 2 {
        return vec![low; count];
    }
    let step = (high / low).ln() / (count - 1) as f64;
    (0..count).map(|k| low * (step * k as f64).exp()).collect()
}

/// Mean of `values` (NaN when empty).
pub fn mean(values: &[f64]) -> f64 {
    values.iter().sum::<f64>() / values.len() as f64
}

/// `series.csv` by column name.
pub struct Series {
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

impl Series {
    pub fn read(path: &Path) -> Series {
        let text =
            std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mut lines = text.lines();
        let split = |l: &str| l.split(',').map(String::from).collect::<Vec<_>>();
        let header = split(lines.next().expect("a header"));
        let rows = lines.map(split).collect();
        Series { header, rows }
    }

    fn column(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name} in {:?}", self.header))
    }

    pub fn texts(&self, name: &str) -> Vec<String> {
        let k = self.column(name);
        self.rows.iter().map(|r| r[k].clone()).collect()
    }

    pub fn numbers(&self, name: &str) -> Vec<f64> {
        self.texts(name)
            .iter()
            .map(|v| v.parse().unwrap_or(f64::NAN))
            .collect()
    }

    /// The rows whose time `t` is at least `from`.
    pub fn since(&self, from: f64) -> Series {
        let k = self.column("t");
        let rows = self
            .rows
            .iter()
            .filter(|r| r[k].parse::<f64>().is_ok_and(|t| t >= from))
            .cloned()
            .collect();
        Series {
            header: self.header.clone(),
            rows,
        }
    }
}

/// A CSV table: a header, then rows of already formatted cells.
pub struct Table {
    pub header: Vec<&'static str>,
    pub rows: Vec<Vec<String>>,
}

impl Table {
    pub fn new(header: &[&'static str]) -> Table {
        Table {
            header: header.to_vec(),
            rows: Vec::new(),
        }
    }

    pub fn push(&mut self, cells: Vec<String>) {
        assert_eq!(cells.len(), self.header.len(), "row width");
        self.rows.push(cells);
    }

    /// Writes the table as CSV and returns the path.
    pub fn write_csv(&self, path: &Path) -> PathBuf {
        let mut text = self.header.join(",") + "\n";
        for row in &self.rows {
            text += &(row.join(",") + "\n");
        }
        std::fs::write(path, text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        path.to_path_buf()
    }

    /// Prints the table with aligned columns.
    pub fn print(&self) {
        let widths: Vec<usize> = (0..self.header.len())
            .map(|k| {
                self.rows
                    .iter()
                    .map(|r| r[k].len())
                    .chain([self.header[k].len()])
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let line = |cells: Vec<&str>| {
            let padded: Vec<String> = cells
                .iter()
                .zip(&widths)
                .map(|(c, w)| format!("{c:>w$}"))
                .collect();
            println!("{}", padded.join("  "));
        };
        line(self.header.clone());
        for row in &self.rows {
            line(row.iter().map(String::as_str).collect());
        }
    }
}

/// A number with `digits` significant figures, as text for a CSV cell.
pub fn cell(value: f64, digits: usize) -> String {
    if value == 0.0 || !value.is_finite() {
        return format!("{value}");
    }
    let decimals = digits as i32 - 1 - value.abs().log10().floor() as i32;
    format!("{value:.*}", decimals.max(0) as usize)
}

/// Any value as text for a CSV cell.
pub fn text(value: impl Display) -> String {
    value.to_string()
}

#[allow(unused_imports)]
pub use sablier::plot::{PlotResult, draw_legend, draw_levels, register_font};
