//! `sweep.csv` and its plots, from what the points wrote: the same code for a local
//! sweep and for `--collect` after a job array.

use std::collections::BTreeMap;
use std::path::Path;

use crate::plot::{ErrorBars, error_bar_plot};
use sablier_framework::output::OutputFolder;

use super::grid::{Manifest, Point};
use crate::cli::stats::column_stats;

/// A point's state in the table.
pub struct Row {
    pub status: &'static str,
    pub error: String,
    /// Per observed column: (mean, standard error, tau, window start), None without.
    pub stats: Vec<Option<(f64, f64, f64, f64)>>,
    pub note: String,
}

/// The error cell of a point interrupted by a signal (of this case: it can resume).
pub const INTERRUPTED: &str = "interrupted";

/// What the point's `summary.json` says: completed with this hash, failed, or not run.
pub fn point_state(dir: &Path, point: &Point) -> (&'static str, String) {
    if let Some(reason) = &point.refused {
        return ("failed", reason.clone());
    }
    let path = dir.join(point.folder()).join("summary.json");
    let Ok(text) = std::fs::read_to_string(&path) else {
        return ("not run", String::new());
    };
    let summary: serde_json::Value = match serde_json::from_str(&text) {
        Ok(v) => v,
        Err(e) => return ("not run", format!("{}: {e}", path.display())),
    };
    let field = |k: &str| summary.get(k).and_then(|v| v.as_str()).unwrap_or("");
    if field("case_hash") != point.case_hash {
        let hash = field("case_hash");
        return (
            "not run",
            format!("summary.json is of another case (hash `{hash}`)"),
        );
    }
    match field("status") {
        "completed" => ("completed", String::new()),
        "failed" => ("failed", field("error").to_owned()),
        "interrupted" => ("not run", INTERRUPTED.to_owned()),
        other => ("not run", format!("status {other}")),
    }
}

/// The row of one point.
pub fn row(dir: &Path, manifest: &Manifest, point: &Point) -> Row {
    let (status, error) = point_state(dir, point);
    let mut row = Row {
        status,
        error,
        stats: vec![None; manifest.observe.len()],
        note: String::new(),
    };
    if status != "completed" {
        return row;
    }
    let run = dir.join(point.folder());
    let mut notes = Vec::new();
    for (k, name) in manifest.observe.iter().enumerate() {
        match column_stats(&run, name) {
            Ok(Ok(s)) => {
                let st = &s.steady;
                row.stats[k] = Some((st.mean, st.std_error, st.tau, s.window.0));
                match s.note() {
                    n if n.is_empty() => {}
                    n => notes.push(format!("{name}: {n}")),
                }
            }
            Ok(Err(reason)) | Err(reason) => notes.push(format!("{name}: {reason}")),
        }
    }
    row.note = notes.join("; ");
    row
}

/// A CSV cell: quoted when it holds a comma, a quote or a line break.
fn cell(text: &str) -> String {
    let flat = text.replace(['\n', '\r'], " ");
    match flat.contains([',', '"']) {
        true => format!("\"{}\"", flat.replace('"', "\"\"")),
        false => flat,
    }
}

/// A parameter value as a cell: strings without their TOML quotes.
pub fn value_text(value: &str) -> String {
    match value.parse::<toml_edit::Value>() {
        Ok(toml_edit::Value::String(s)) => s.value().clone(),
        _ => value.to_owned(),
    }
}

/// The table as CSV text.
pub fn csv(manifest: &Manifest, rows: &[Row]) -> String {
    let mut header = vec!["point".to_owned()];
    header.extend(manifest.params.iter().map(|p| cell(&p.key)));
    header.extend(["status".into(), "error".into()]);
    for name in &manifest.observe {
        for part in ["mean", "std_error", "tau", "t_start"] {
            header.push(cell(&format!("{name}.{part}")));
        }
    }
    header.push("note".into());
    let mut text = header.join(",") + "\n";
    for (point, row) in manifest.points.iter().zip(rows) {
        let mut cells = vec![point.index.to_string()];
        cells.extend(point.values.iter().map(|v| cell(&value_text(v))));
        cells.extend([row.status.to_owned(), cell(&row.error)]);
        for s in &row.stats {
            match s {
                Some((m, e, tau, t0)) => cells.extend([
                    format!("{m:e}"),
                    format!("{e:e}"),
                    tau.to_string(),
                    t0.to_string(),
                ]),
                None => cells.extend(std::iter::repeat_n(String::new(), 4)),
            }
        }
        cells.push(cell(&row.note));
        text += &(cells.join(",") + "\n");
    }
    text
}

/// A file-name-safe form of a column or key.
fn safe(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// One PNG per observed column and parameter: the means ± standard errors against the
/// parameter's values, one curve per combination of the others. Returns the file names.
pub fn plots(
    folder: &mut OutputFolder,
    manifest: &Manifest,
    rows: &[Row],
) -> Result<Vec<String>, String> {
    let mut written = Vec::new();
    for (c, name) in manifest.observe.iter().enumerate() {
        for (p, param) in manifest.params.iter().enumerate() {
            let mut curves: BTreeMap<String, Vec<(f64, f64, f64)>> = BTreeMap::new();
            for (point, row) in manifest.points.iter().zip(rows) {
                let Some((mean, se, _, _)) = row.stats[c] else {
                    continue;
                };
                let position = param.values.iter().position(|v| *v == point.values[p]);
                let x = value_text(&point.values[p])
                    .parse::<f64>()
                    .unwrap_or(position.unwrap_or(0) as f64);
                let others: Vec<String> = (manifest.params.iter().zip(&point.values))
                    .enumerate()
                    .filter(|(k, _)| *k != p)
                    .map(|(_, (q, v))| format!("{} = {}", q.key, value_text(v)))
                    .collect();
                curves
                    .entry(others.join(", "))
                    .or_default()
                    .push((x, mean, se));
            }
            if curves.is_empty() {
                continue;
            }
            let curves: Vec<ErrorBars> = curves
                .into_iter()
                .map(|(label, mut points)| {
                    points.sort_by(|a, b| a.0.total_cmp(&b.0));
                    ErrorBars { label, points }
                })
                .collect();
            let file = format!("{}-vs-{}.png", safe(name), safe(&param.key));
            let path = folder.file(&file).map_err(|e| e.to_string())?;
            let caption = format!("{name}: steady mean ± standard error");
            error_bar_plot(&path, &caption, &param.key, name, &curves)
                .map_err(|e| format!("{}: {e}", path.display()))?;
            written.push(file);
        }
    }
    Ok(written)
}
