//! Run-level contracts: the same case gives the same bits, and a run that cannot go on
//! stops with a clear message, exit code 1, and readable outputs.

mod common;

use std::path::PathBuf;
use std::process::Command;

use common::{case, scratch};

/// `sablier run CASE --out <scratch LABEL> --set S...`; the output and the folder.
fn run_cli(case_file: &str, label: &str, sets: &[&str]) -> (std::process::Output, PathBuf) {
    let out = scratch(label);
    let mut args = vec![
        "run".to_owned(),
        case(case_file).display().to_string(),
        "--out".into(),
        out.display().to_string(),
        "-q".into(),
    ];
    for set in sets {
        args.extend(["--set".to_owned(), set.to_string()]);
    }
    let output = Command::new(env!("CARGO_BIN_EXE_sablier"))
        .args(&args)
        .output()
        .expect("sablier runs");
    (output, out)
}

#[test]
fn same_case_gives_the_same_bits() {
    let mut outputs = Vec::new();
    for label in ["determinism_a", "determinism_b"] {
        let (status, out) = run_cli("box_pile.toml", label, &["case.end_time=0.3"]);
        assert!(
            status.status.success(),
            "{}",
            String::from_utf8_lossy(&status.stderr)
        );
        let series = std::fs::read(out.join("series.csv")).unwrap();
        let last_frame = std::fs::read(out.join("grains_00006.vtu")).unwrap();
        outputs.push((series, last_frame));
    }
    assert!(outputs[0] == outputs[1], "two runs of the same case differ");
}

#[test]
fn unconverged_contact_solve_stops_the_run_readably() {
    let (result, out) = run_cli(
        "box_pile.toml",
        "not_converged",
        &["contact.nscd.max_iterations=1", "case.max_step_retries=2"],
    );
    assert_eq!(result.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert!(
        stderr.contains("did not converge") && stderr.contains("after 2 retries"),
        "{stderr}"
    );
    // The advice names the key that exists: the solver's own table (a solve stopped
    // after 4 sweeps was still converging).
    assert!(
        stderr.contains("raise contact.nscd.max_iterations"),
        "{stderr}"
    );
    // The message names the contacts still listed, with their residuals.
    assert!(
        stderr.contains("contacts still listed after 4 sweeps (largest residuals: grain "),
        "{stderr}"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "failed");
    assert!(
        summary["error"]
            .as_str()
            .unwrap()
            .contains("did not converge")
    );
    // series.csv holds the header, the initial row and the last accepted state; the
    // ParaView collection lists every frame written.
    let series = common::Series::read(&out.join("series.csv"));
    assert!(series.rows.len() >= 2);
    assert!(series.rows.iter().all(|r| r.len() == series.header.len()));
    let pvd = std::fs::read_to_string(out.join("grains.pvd")).unwrap();
    assert!(pvd.trim_end().ends_with("</VTKFile>"));
    assert_eq!(pvd.matches("<DataSet").count(), series.rows.len());
}

#[test]
fn step_log_has_one_row_per_accepted_step() {
    let (result, out) = run_cli(
        "inclined_plane.toml",
        "step_log",
        &["case.end_time=0.5", "case.step_log=true"],
    );
    assert!(result.status.success());
    let steps = common::Series::read(&out.join("steps.csv"));
    let series = common::Series::read(&out.join("series.csv"));
    assert_eq!(
        steps.rows.len() as f64,
        *series.numbers("steps").last().unwrap()
    );
    let dt_sum: f64 = steps.numbers("dt").iter().sum();
    assert!((dt_sum - 0.5).abs() < 1e-12, "steps add up to {dt_sum} s");
    // The tolerance is 1e-4 of the radius, 1e-6 m.
    assert!(steps.numbers("residual").iter().all(|r| *r <= 1e-6));
}

/// Every ParaView frame is complete: each data array holds one value per grain and
/// component, and the collection lists the frames at the output times.
#[test]
fn paraview_frames_are_complete() {
    let (result, out) = run_cli("box_pile.toml", "paraview", &["case.end_time=0.1"]);
    assert!(result.status.success());
    let frame = std::fs::read_to_string(out.join("grains_00002.vtu")).unwrap();
    let grains = 300;
    assert!(frame.contains(&format!("NumberOfPoints=\"{grains}\"")));
    for piece in frame.split("<DataArray").skip(1) {
        let (head, body) = piece.split_once('>').unwrap();
        let values = body
            .split("</DataArray>")
            .next()
            .unwrap()
            .split_whitespace()
            .count();
        let components = head
            .split("NumberOfComponents=\"")
            .nth(1)
            .map_or(1, |rest| rest.split('"').next().unwrap().parse().unwrap());
        assert_eq!(values, grains * components, "array {head}");
    }
    let pvd = std::fs::read_to_string(out.join("grains.pvd")).unwrap();
    for (k, t) in ["0", "0.05", "0.1"].iter().enumerate() {
        assert!(
            pvd.contains(&format!(
                "timestep=\"{t}\" part=\"0\" file=\"grains_{k:05}.vtu\""
            )),
            "{pvd}"
        );
    }
}
