//! `sablier stats OUT_DIR --column NAME`: a steady column gives its statistics (exit 0,
//! `stats.csv` listed in the folder's marker), a growing one the reason it has none (exit 0),
//! a missing column or folder is bad input (exit 2, naming the file and the column).

mod common;

use std::os::unix::process::ExitStatusExt;
use std::process::{Command, Output};

use sablier::framework::statistics::steady_state;

fn sablier(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sablier"))
        .args(args)
        .output()
        .expect("sablier starts")
}

#[test]
fn stats_of_a_run_folder() {
    let dir = common::scratch("stats-command");
    let out = dir.display().to_string();
    let case = common::case("inclined_plane.toml").display().to_string();
    let run = sablier(&[
        "run",
        &case,
        "--set",
        "case.end_time=2",
        "--set",
        "case.output_every=0.05",
        "--set",
        "case.vtk=false",
        "--out",
        &out,
        "--quiet",
    ]);
    assert!(run.status.success());
    let ok = sablier(&["stats", &out, "--column", "slip"]);
    assert_eq!(
        ok.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let csv = std::fs::read_to_string(dir.join("stats.csv")).unwrap();
    let row: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
    let expected =
        steady_state(&common::Series::read(&dir.join("series.csv")).numbers("slip")).unwrap();
    assert_eq!(
        (row[0], row[4].parse::<f64>().unwrap()),
        ("slip", expected.mean)
    );
    let marker = std::fs::read_to_string(dir.join(".sablier-output")).unwrap();
    assert!(marker.lines().any(|l| l == "stats.csv"));

    let short = sablier(&["stats", &out, "--column", "v_slope"]);
    assert_eq!(short.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&short.stderr).contains("v_slope: no statistics"));

    // Piped into a reader that has already gone (`sablier stats … | head`): it ends
    // by SIGPIPE, as a Unix filter does, and does not panic.
    let (reader, writer) = std::io::pipe().expect("a pipe");
    drop(reader);
    let piped = Command::new(env!("CARGO_BIN_EXE_sablier"))
        .args(["stats", &out, "--column", "slip"])
        .stdout(writer)
        .output()
        .expect("sablier starts");
    let stderr = String::from_utf8_lossy(&piped.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(piped.status.signal(), Some(libc::SIGPIPE), "{stderr}");

    let missing = sablier(&["stats", &out, "--column", "nope"]);
    assert_eq!(missing.status.code(), Some(2));
    let message = String::from_utf8_lossy(&missing.stderr);
    assert!(
        message.contains("series.csv") && message.contains("no column `nope`"),
        "{message}"
    );
    let nowhere = sablier(&["stats", "/nonexistent", "--column", "slip"]);
    assert_eq!(nowhere.status.code(), Some(2));
}
