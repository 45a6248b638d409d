//! SIGINT stops a run cleanly (exit 130, "status": "interrupted", a checkpoint that
//! `--resume` completes to the uninterrupted run's hash); SIGKILL at any moment leaves a
//! parseable `series.csv` and `.pvd` files that name only complete frames.

mod common;

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

use common::{case, scratch};

const SETS: [&str; 4] = [
    "contact.nscd.warm_start=false",
    "contact.nscd.polish=\"off\"",
    "case.output_every=0.01",
    "case.end_time=0.6",
];

fn start(out: &Path, flag: &str) -> Child {
    let mut command = Command::new(env!("CARGO_BIN_EXE_sablier"));
    command
        .args(["run", case("box_pile.toml").to_str().unwrap(), "-q", flag])
        .arg(out);
    for set in SETS {
        command.args(["--set", set]);
    }
    command
        .stderr(Stdio::piped())
        .spawn()
        .expect("sablier starts")
}

fn rows(out: &Path) -> usize {
    std::fs::read_to_string(out.join("series.csv")).map_or(0, |t| t.lines().count())
}

fn summary(out: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn sigint_checkpoints_and_the_resumed_run_ends_as_an_uninterrupted_one() {
    let whole = scratch("signal_whole");
    assert!(start(&whole, "--out").wait().unwrap().success());
    let out = scratch("signal_interrupted");
    let mut child = start(&out, "--out");
    while rows(&out) < 4 {
        std::thread::sleep(Duration::from_millis(5));
    }
    unsafe { libc::kill(child.id() as i32, libc::SIGINT) };
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    assert_eq!(summary(&out)["status"], "interrupted");
    assert!(out.join("checkpoint.bin").is_file());
    assert!(rows(&out) < rows(&whole), "it stopped early");
    assert!(start(&out, "--resume").wait().unwrap().success());
    assert_eq!(summary(&out)["status"], "completed");
    assert_eq!(summary(&out)["state_hash"], summary(&whole)["state_hash"]);
    let series = |dir: &Path| std::fs::read(dir.join("series.csv")).unwrap();
    assert!(
        series(&out) == series(&whole),
        "series.csv differs from the uninterrupted run's"
    );
}

#[test]
fn sigkill_at_any_moment_leaves_readable_files() {
    for (seed, wait_ms) in [3u64, 17, 41, 90, 160].into_iter().enumerate() {
        let out = scratch(&format!("signal_kill_{seed}"));
        let mut child = start(&out, "--out");
        std::thread::sleep(Duration::from_millis(wait_ms));
        child.kill().unwrap();
        child.wait().unwrap();
        let Ok(text) = std::fs::read_to_string(out.join("series.csv")) else {
            continue;
        };
        let columns = text.lines().next().map_or(0, |h| h.split(',').count());
        for line in text.lines().skip(1) {
            let cells: Vec<&str> = line.split(',').collect();
            assert_eq!(cells.len(), columns, "a cut row: {line}");
            assert!(cells.iter().all(|c| c.parse::<f64>().is_ok()), "{line}");
        }
        assert!(text.is_empty() || text.ends_with('\n'), "a cut last row");
        for pvd in ["grains.pvd", "walls.pvd"] {
            let Ok(index) = std::fs::read_to_string(out.join(pvd)) else {
                continue;
            };
            assert!(index.ends_with("</VTKFile>\n"), "{pvd} is cut");
            for frame in index
                .split("file=\"")
                .skip(1)
                .map(|s| s.split('"').next().unwrap())
            {
                let text = std::fs::read_to_string(out.join(frame)).unwrap();
                assert!(text.ends_with("</VTKFile>\n"), "{frame} is named but cut");
            }
        }
    }
}
