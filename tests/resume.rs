//! Checkpoints and `--resume`: a run checkpointed at an output and resumed ends with the
//! same `series.csv` bits, frames and state hash as an uninterrupted run (box pile, drum,
//! a fluid channel, a coupled box); a checkpoint of another case, another version, or a
//! truncated one is refused with exit code 2 naming why.
//!
//! Every case runs at its defaults: NSCD saves its warm-start impulses and polish
//! back-off, the FEM its fields, its last Newton correction, the matrix its reused LU
//! was factorised from and, remeshed, its mesh.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use common::{case, scratch};

pub fn sablier(case_file: &str, folder: (&str, &Path), sets: &[&str]) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_sablier"));
    command
        .args(["run", case(case_file).to_str().unwrap(), "-q", folder.0])
        .arg(folder.1);
    for set in sets {
        command.args(["--set", set]);
    }
    command.output().expect("sablier runs")
}

fn refs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

fn ok(output: &Output) {
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
}

fn hash(out: &Path) -> String {
    let text = std::fs::read_to_string(out.join("summary.json")).unwrap();
    let summary: serde_json::Value = serde_json::from_str(&text).unwrap();
    summary["state_hash"].as_str().unwrap().to_owned()
}

/// Runs `case_file` to `end` in one go, and to `stop` then resumed to `end`, with
/// checkpoints every `every`; asserts the same series, frames and state hash. The runs
/// go into `resume_LABEL_whole` and `resume_LABEL_parts`; returns the latter and the
/// stderr of the first part and of the resumed one.
fn resumed_equals_uninterrupted(
    label: &str,
    case_file: &str,
    sets: &[&str],
    every: &str,
    stop: &str,
    end: &str,
) -> (PathBuf, [String; 2]) {
    let checkpoint = format!("case.checkpoint_every={every}");
    let with = |end: &str| {
        let mut all: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        all.extend([checkpoint.clone(), format!("case.end_time={end}")]);
        all
    };
    let whole = scratch(&format!("resume_{label}_whole"));
    ok(&sablier(case_file, ("--out", &whole), &refs(&with(end))));
    let parts = scratch(&format!("resume_{label}_parts"));
    let first = sablier(case_file, ("--out", &parts), &refs(&with(stop)));
    ok(&first);
    assert!(parts.join("checkpoint.bin").is_file());
    let resumed = sablier(case_file, ("--resume", &parts), &refs(&with(end)));
    ok(&resumed);
    let read = |dir: &Path, name: &str| std::fs::read(dir.join(name)).unwrap_or_default();
    assert!(
        read(&whole, "series.csv") == read(&parts, "series.csv"),
        "{label}: series.csv differs"
    );
    for name in ["grains.pvd", "walls.pvd", "fluid.pvd"] {
        assert!(
            read(&whole, name) == read(&parts, name),
            "{label}: {name} differs"
        );
    }
    assert_eq!(hash(&whole), hash(&parts), "{label}: final states differ");
    let stderr = |o: &Output| String::from_utf8_lossy(&o.stderr).into_owned();
    let resumed_stderr = stderr(&resumed);
    assert!(
        !resumed_stderr.contains("keeps no checkpoint state"),
        "{label}: {resumed_stderr}"
    );
    (parts, [stderr(&first), resumed_stderr])
}

#[test]
fn the_box_pile_resumes_bit_for_bit() {
    let sets = ["case.output_every=0.02"];
    let (parts, _) =
        resumed_equals_uninterrupted("box_pile", "box_pile.toml", &sets, "0.02", "0.07", "0.12");
    let last = format!("grains_{:05}.vtu", 6);
    let frame = |dir: &Path| std::fs::read(dir.join(&last)).unwrap();
    assert!(frame(&parts) == frame(&parts.with_file_name("resume_box_pile_whole")));
}

#[test]
fn the_drum_resumes_bit_for_bit() {
    let sets = ["case.output_every=0.02", "case.vtk=false"];
    resumed_equals_uninterrupted("drum", "rotating_drum.toml", &sets, "0.04", "0.05", "0.1");
}

/// At the defaults: the LU held for Jacobian reuse (saved as the matrix it came from)
/// and the last correction GMRES starts from carry over; f64 factors too.
#[test]
fn a_fluid_channel_resumes_bit_for_bit() {
    let case = "porous_channel.toml";
    resumed_equals_uninterrupted("channel", case, &[], "1.0", "1.5", "3.0");
    let double = ["fluid.lu_precision=\"double\""];
    resumed_equals_uninterrupted("channel_f64", case, &double, "1.0", "1.5", "3.0");
}

/// At the defaults, NSCD's and the fluid's state both saved. The drag law warns once per
/// run that it is used outside its fitted range: the resumed part does not warn again.
#[test]
fn a_coupled_box_resumes_bit_for_bit() {
    let sets = ["case.vtk=true"];
    let case = "hindered_box.toml";
    let (_, [first, resumed]) =
        resumed_equals_uninterrupted("coupled", case, &sets, "2e-3", "4.5e-3", "8e-3");
    let warning = "drag law used outside its range";
    assert!(first.contains(warning), "{first}");
    assert!(!resumed.contains(warning), "{resumed}");
}

/// Remeshed every third fluid step (1 ms each): the remeshes at 3 and 6 ms bracket the
/// checkpoint at 4 ms, whose mesh is the one made at 3 ms.
#[test]
fn a_remeshed_coupled_box_resumes_bit_for_bit() {
    let sets = [
        "fluid.remesh.every=3",
        "fluid.remesh.band=4e-3",
        "fluid.remesh.fine=2e-3",
        "fluid.remesh.coarse=4e-3",
        "case.vtk=true",
    ];
    let (label, case) = ("remeshed", "hindered_box.toml");
    resumed_equals_uninterrupted(label, case, &sets, "2e-3", "4.5e-3", "8e-3");
}

/// The cloud scenario saves the height that `cloud.fall` is measured from; remeshed.
#[test]
fn the_falling_cloud_resumes_bit_for_bit() {
    let sets = ["case.output_every=0.02", "case.vtk=false"];
    resumed_equals_uninterrupted("cloud", "cloud.toml", &sets, "0.02", "0.03", "0.06");
}

#[test]
fn a_checkpoint_of_another_case_version_or_length_is_refused() {
    let out = scratch("resume_refused");
    let sets = [
        "case.end_time=0.05",
        "case.checkpoint_every=0.05",
        "case.output_every=0.025",
    ];
    ok(&sablier("box_pile.toml", ("--out", &out), &sets));
    let refused = |sets: &[&str], why: &str| {
        let output = sablier("box_pile.toml", ("--resume", &out), sets);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{stderr}");
        assert!(
            stderr.contains("checkpoint.bin") && stderr.contains(why),
            "{stderr}"
        );
    };
    refused(
        &[
            "case.checkpoint_every=0.05",
            "case.output_every=0.025",
            "case.dt_max=5e-4",
        ],
        "another case",
    );
    let file = out.join("checkpoint.bin");
    let good = std::fs::read(&file).unwrap();
    let mut other_version = good.clone();
    other_version[12] = 7;
    std::fs::write(&file, &other_version).unwrap();
    refused(&sets, "format version 7");
    // Version 2 held no reused LU, Newton correction or remeshed mesh.
    other_version[12] = 2;
    std::fs::write(&file, &other_version).unwrap();
    refused(&sets, "format version 2,");
    for length in [5, 40, good.len() / 2, good.len() - 1] {
        std::fs::write(&file, &good[..length]).unwrap();
        refused(&sets, "truncated");
    }
    let mut damaged = good.clone();
    damaged[good.len() / 2] ^= 1;
    std::fs::write(&file, &damaged).unwrap();
    refused(&sets, "damaged");
    std::fs::write(&file, &good).unwrap();
    ok(&sablier(
        "box_pile.toml",
        ("--resume", &out),
        &[
            "case.end_time=0.1",
            "case.checkpoint_every=0.05",
            "case.output_every=0.025",
        ],
    ));
}
