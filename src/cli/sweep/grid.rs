//! The grid of a sweep: `--param KEY.PATH=[v1, v2, ...]` lists, their combinations as
//! points, each checked as `sablier run --set` would load it, and the manifest
//! `sweep.json` that `--collect` reads back.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::{load_case_with, read_case};
use sablier_framework::Registry;
use sablier_framework::checkpoint::text_hash;
use sablier_framework::config::Override;
use sablier_framework::run::column_names;

/// The manifest's name in the sweep folder.
pub const MANIFEST: &str = "sweep.json";

/// One swept key and its values, each as TOML text (`0.2`, `"nscd"`).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Param {
    pub key: String,
    pub values: Vec<String>,
}

/// One combination of values.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Point {
    pub index: usize,
    /// One value per parameter, as TOML text.
    pub values: Vec<String>,
    /// The case hash `summary.json` carries when this point has run (`case_hash`).
    pub case_hash: String,
    /// Why the point cannot run (the load error), None when it loads.
    pub refused: Option<String>,
}

impl Point {
    /// The `--set` overrides of this point, after the sweep's own.
    pub fn overrides(&self, manifest: &Manifest) -> Vec<String> {
        let mut all = manifest.overrides.clone();
        for (param, value) in manifest.params.iter().zip(&self.values) {
            all.push(format!("{}={value}", param.key));
        }
        all
    }

    /// The point's output folder name.
    pub fn folder(&self) -> String {
        format!("point-{}", self.index)
    }
}

/// What a sweep runs: written as `sweep.json` before any point runs.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Manifest {
    /// The case file, absolute.
    pub case: PathBuf,
    /// `--set` overrides applied to every point.
    pub overrides: Vec<String>,
    pub params: Vec<Param>,
    /// Columns of `series.csv` whose steady-state mean goes into the table.
    pub observe: Vec<String>,
    pub points: Vec<Point>,
}

/// Parses `KEY.PATH=[v1, v2, ...]`; the error names the option.
pub fn parse_param(text: &str) -> Result<Param, String> {
    let o = Override::parse(text)
        .map_err(|_| format!("--param {text}: expected KEY.PATH=[v1, v2, ...]"))?;
    let list: toml_edit::Value = o.value.parse().map_err(|_| {
        format!(
            "--param {text}: `{}` is not a TOML list [v1, v2, ...]",
            o.value
        )
    })?;
    let toml_edit::Value::Array(array) = list else {
        return Err(format!(
            "--param {text}: `{}` is not a list [v1, v2, ...]",
            o.value
        ));
    };
    let values: Vec<String> = array
        .iter()
        .map(|v| v.clone().decorated("", "").to_string())
        .collect();
    if values.is_empty() {
        return Err(format!("--param {text}: the list is empty"));
    }
    Ok(Param {
        key: o.path,
        values,
    })
}

/// Every combination of the parameters' values, the first parameter slowest.
pub fn combinations(params: &[Param]) -> Vec<Vec<String>> {
    let mut grid = vec![Vec::new()];
    for param in params {
        grid = grid
            .into_iter()
            .flat_map(|head| {
                param.values.iter().map(move |v| {
                    let mut row = head.clone();
                    row.push(v.clone());
                    row
                })
            })
            .collect();
    }
    grid
}

/// Builds the manifest: each point loaded (and dropped) as `sablier run` would load it,
/// so that a refused value is known before anything runs.
pub fn plan(
    registry: &Registry,
    case: &Path,
    overrides: &[String],
    params: Vec<Param>,
    observe: Vec<String>,
) -> Result<Manifest, String> {
    let case = std::path::absolute(case).map_err(|e| format!("{}: {e}", case.display()))?;
    let mut manifest = Manifest {
        case,
        overrides: overrides.to_vec(),
        params,
        observe,
        points: Vec::new(),
    };
    for (index, values) in combinations(&manifest.params).into_iter().enumerate() {
        let mut point = Point {
            index,
            values,
            case_hash: String::new(),
            refused: None,
        };
        match load_case_with(registry, &manifest.case, &point.overrides(&manifest)) {
            Ok((source, sim)) => {
                point.case_hash = format!("{:016x}", text_hash(&source.text));
                let columns = column_names(&sim);
                point.refused = manifest
                    .observe
                    .iter()
                    .find(|c| !columns.contains(c))
                    .map(|c| {
                        format!(
                            "--observe {c}: no such column of series.csv (columns: {})",
                            columns.join(", ")
                        )
                    });
            }
            Err(e) => point.refused = Some(e.to_string()),
        }
        manifest.points.push(point);
    }
    Ok(manifest)
}

/// The case text of a point (the case after its overrides), for a plan's case files.
pub fn point_text(manifest: &Manifest, point: &Point) -> Result<String, String> {
    read_case(&manifest.case, &point.overrides(manifest))
        .map(|source| source.text)
        .map_err(|e| e.to_string())
}

impl Manifest {
    /// Reads `DIR/sweep.json`.
    pub fn read(dir: &Path) -> Result<Manifest, String> {
        let path = dir.join(MANIFEST);
        let text = std::fs::read_to_string(&path)
            .map_err(|e| format!("{}: cannot read ({e}): not a sweep folder", path.display()))?;
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("the manifest serialises") + "\n"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn params_parse_and_combine_first_slowest() {
        let p = parse_param("friction.\"glass/glass\"=[0, 0.2, 1e-3]").unwrap();
        assert_eq!(p.key, "friction.\"glass/glass\"");
        assert_eq!(p.values, ["0", "0.2", "1e-3"]);
        let q = parse_param("contact.solver=[\"nscd\", 'rapier']").unwrap();
        assert_eq!(q.values, ["\"nscd\"", "'rapier'"]);
        let grid = combinations(&[p, q]);
        assert_eq!(grid.len(), 6);
        assert_eq!(grid[1], ["0", "'rapier'"]);
        assert!(parse_param("a.b=3").unwrap_err().contains("not a list"));
        assert!(parse_param("a.b=[]").unwrap_err().contains("empty"));
        assert!(parse_param("a.b").is_err());
    }
}
