//! `sablier stats OUT_DIR --column NAME`: the steady-state statistics of `series.csv`
//! columns (`sablier_framework::statistics`), printed and written as `OUT_DIR/stats.csv`.
//! A column too short for them gets its reason instead (exit 0); a missing folder,
//! series or column, or a column that is not numbers, is bad input (exit 2).

use std::path::Path;
use std::process::ExitCode;

use sablier_framework::output::{FolderMode, OutputFolder};
use sablier_framework::statistics::{self, Steady, Windows};

use crate::cli::EXIT_INPUT;

/// Successive windows compared by the steadiness check.
const WINDOWS: usize = 4;

/// The statistics of one column over its steady window.
pub struct ColumnStats {
    pub name: String,
    /// Time of the first and last value of the steady window.
    pub window: (f64, f64),
    pub steady: Steady,
    pub windows: Option<Windows>,
}

impl ColumnStats {
    /// What the numbers cannot be trusted for, empty when nothing.
    pub fn note(&self) -> String {
        let mut notes = Vec::new();
        if self.steady.cut_at_limit {
            notes.push("MSER-5 cut half the series: the transient may not be over");
        }
        if !self.steady.tau_converged {
            notes.push("Sokal's window not reached: tau is a lower estimate");
        }
        match &self.windows {
            None => notes.push("too short to compare successive windows"),
            Some(w) if !w.agree() => notes.push("successive windows disagree: not steady"),
            Some(_) => {}
        }
        notes.join("; ")
    }
}

/// `series.csv` of `dir` as its header and rows of cells.
pub fn read_series(dir: &Path) -> Result<(Vec<String>, Vec<Vec<String>>), String> {
    let path = dir.join("series.csv");
    let text = std::fs::read_to_string(&path)
        .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    let mut lines = text.lines();
    let split = |l: &str| l.split(',').map(String::from).collect::<Vec<_>>();
    let header = split(lines.next().ok_or(format!("{}: empty", path.display()))?);
    Ok((header, lines.map(split).collect()))
}

/// A numeric column of a series; the error names the file, the column and the row.
pub fn column(
    dir: &Path,
    header: &[String],
    rows: &[Vec<String>],
    name: &str,
) -> Result<Vec<f64>, String> {
    let path = dir.join("series.csv");
    let k = header.iter().position(|h| h == name).ok_or_else(|| {
        format!(
            "{}: no column `{name}` (columns: {})",
            path.display(),
            header.join(", ")
        )
    })?;
    rows.iter()
        .enumerate()
        .map(|(r, row)| {
            let cell = row.get(k).map(String::as_str).unwrap_or("");
            cell.parse().map_err(|_| {
                format!(
                    "{}: column `{name}` row {}: `{cell}` is not a number",
                    path.display(),
                    r + 1
                )
            })
        })
        .collect()
}

/// The statistics of column `name` of the run in `dir`: Err(input) for a missing file
/// or column, Ok(Err(reason)) for a series too short for them.
pub fn column_stats(dir: &Path, name: &str) -> Result<Result<ColumnStats, String>, String> {
    let (header, rows) = read_series(dir)?;
    let times = column(dir, &header, &rows, "t")?;
    let values = column(dir, &header, &rows, name)?;
    Ok(statistics::steady_state(&values).map(|steady| ColumnStats {
        name: name.to_owned(),
        window: (times[steady.start], times[times.len() - 1]),
        windows: statistics::successive_windows(&values, &steady, WINDOWS),
        steady,
    }))
}

const HEADER: &str =
    "column,t_start,t_end,values,mean,std_error,tau,batch_length,batches,windows_max_z,note";

fn csv_row(s: &ColumnStats) -> String {
    let z = s
        .windows
        .as_ref()
        .map_or(String::new(), |w| w.max_z.to_string());
    let st = &s.steady;
    format!(
        "{},{},{},{},{:e},{:e},{},{},{},{z},{}",
        s.name,
        s.window.0,
        s.window.1,
        st.len,
        st.mean,
        st.std_error,
        st.tau,
        st.batch_length,
        st.batches,
        s.note()
    )
}

/// The `stats` subcommand.
pub fn command(dir: &Path, columns: &[String]) -> ExitCode {
    let mut lines = vec![HEADER.to_owned()];
    for name in columns {
        match column_stats(dir, name) {
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(EXIT_INPUT);
            }
            Ok(Err(reason)) => {
                eprintln!("{name}: no statistics: {reason}");
                lines.push(format!("{name},,,,,,,,,,{reason}"));
            }
            Ok(Ok(s)) => {
                let st = &s.steady;
                println!(
                    "{name}: mean {:.6e} ± {:.2e} (standard error) over t = {} .. {} s ({} values); tau = {:.1} samples, {} batches of {}{}",
                    st.mean,
                    st.std_error,
                    s.window.0,
                    s.window.1,
                    st.len,
                    st.tau,
                    st.batches,
                    st.batch_length,
                    match s.note() {
                        n if n.is_empty() => String::new(),
                        n => format!("; {n}"),
                    }
                );
                lines.push(csv_row(&s));
            }
        }
    }
    if let Err(e) = write_stats(dir, &(lines.join("\n") + "\n")) {
        eprintln!("error: {e}");
        return ExitCode::from(EXIT_INPUT);
    }
    println!("written to {}", dir.join("stats.csv").display());
    ExitCode::SUCCESS
}

/// Writes `stats.csv` into the run's folder, listed in its marker (a rerun removes it).
fn write_stats(dir: &Path, text: &str) -> Result<(), String> {
    let mut folder = OutputFolder::prepare(dir, FolderMode::Resume).map_err(|e| e.to_string())?;
    let path = folder.file("stats.csv").map_err(|e| e.to_string())?;
    std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))
}
