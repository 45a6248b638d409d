//! `sablier sweep --plan DIR`: one case file per point (`DIR/point-K.toml`, the case
//! after its overrides) and `DIR/sweep.slurm`, a SLURM job array whose task K runs
//! `sablier run DIR/point-K.toml --out DIR/point-K` with this same binary.

use std::path::Path;

use sablier_framework::output::OutputFolder;

use super::grid::{MANIFEST, Manifest, point_text};

/// The job-array script's name.
pub const SCRIPT: &str = "sweep.slurm";

/// A word quoted for bash.
fn quoted(text: &str) -> String {
    format!("'{}'", text.replace('\'', "'\\''"))
}

/// The job-array script for the runnable points of `manifest` in `dir` (absolute).
pub fn script(dir: &Path, exe: &Path, indices: &[usize]) -> String {
    let list: Vec<String> = indices.iter().map(usize::to_string).collect();
    let dir = quoted(&dir.display().to_string());
    format!(
        "#!/bin/bash
# A Sablier sweep as a SLURM job array: `sbatch {SCRIPT}`, then `sablier sweep --collect DIR`.
# Task K runs point K; outside SLURM: SLURM_ARRAY_TASK_ID=K bash {SCRIPT}.
#SBATCH --job-name=sablier-sweep
#SBATCH --array={}
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
set -euo pipefail
K=${{SLURM_ARRAY_TASK_ID:?set by sbatch --array}}
export RAYON_NUM_THREADS=${{RAYON_NUM_THREADS:-${{SLURM_CPUS_PER_TASK:-1}}}}
exec {} run {dir}/point-\"$K\".toml --out {dir}/point-\"$K\" --quiet
",
        list.join(","),
        quoted(&exe.display().to_string()),
    )
}

/// Writes the manifest, the point case files and the script into `folder`.
pub fn write(folder: &mut OutputFolder, manifest: &Manifest) -> Result<(), String> {
    let dir = std::path::absolute(&folder.path).map_err(|e| e.to_string())?;
    let mut put = |name: &str, text: &str| -> Result<(), String> {
        let path = folder.file(name).map_err(|e| e.to_string())?;
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))
    };
    put(MANIFEST, &manifest.to_json())?;
    let mut runnable = Vec::new();
    for point in manifest.points.iter().filter(|p| p.refused.is_none()) {
        put(
            &format!("{}.toml", point.folder()),
            &point_text(manifest, point)?,
        )?;
        runnable.push(point.index);
    }
    let exe = std::env::current_exe().map_err(|e| format!("cannot locate this binary: {e}"))?;
    put(SCRIPT, &script(&dir, &exe, &runnable))
}
