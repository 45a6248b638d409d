//! SIGINT stops a run cleanly (exit 130, "status": "interrupted", a checkpoint that
//! `--resume` completes to the uninterrupted run's hash: the box pile and a coupled
//! suspension, both at the defaults); SIGKILL at any moment leaves a
//! parseable `series.csv` and `.pvd` files that name only complete frames.

mod common;

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

use common::{case, scratch};

/// The box pile at the defaults (NSCD's warm start and polish saved in the checkpoint).
const BOX_PILE: (&str, &[&str]) = (
    "box_pile.toml",
    &["case.output_every=0.01", "case.end_time=0.6"],
);

/// The settling suspension at the defaults: grains, NSCD and the FEM fluid with its
/// reused LU, 100 fluid steps of 1 ms, an output each.
const COUPLED: (&str, &[&str]) = ("hindered_box.toml", &[]);

fn start((case_file, sets): (&str, &[&str]), out: &Path, flag: &str) -> Child {
    let mut command = Command::new(env!("CARGO_BIN_EXE_sablier"));
    command
        .args(["run", case(case_file).to_str().unwrap(), "-q", flag])
        .arg(out);
    for set in sets {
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

/// Runs `run` whole, and interrupted by SIGINT after its third output then resumed;
/// asserts exit 130, "interrupted", a checkpoint, and the same series and final hash.
fn interrupted_and_resumed_equals_whole(run: (&str, &[&str]), label: &str) {
    let whole = scratch(&format!("signal_{label}_whole"));
    assert!(start(run, &whole, "--out").wait().unwrap().success());
    let out = scratch(&format!("signal_{label}_interrupted"));
    let mut child = start(run, &out, "--out");
    while rows(&out) < 4 {
        std::thread::sleep(Duration::from_millis(5));
    }
    unsafe { libc::kill(child.id() as i32, libc::SIGINT) };
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "{label}");
    assert_eq!(summary(&out)["status"], "interrupted", "{label}");
    assert!(out.join("checkpoint.bin").is_file(), "{label}");
    assert!(rows(&out) < rows(&whole), "{label}: it stopped early");
    assert!(start(run, &out, "--resume").wait().unwrap().success());
    assert_eq!(summary(&out)["status"], "completed", "{label}");
    assert_eq!(
        summary(&out)["state_hash"],
        summary(&whole)["state_hash"],
        "{label}"
    );
    let series = |dir: &Path| std::fs::read(dir.join("series.csv")).unwrap();
    assert!(
        series(&out) == series(&whole),
        "{label}: series.csv differs from the uninterrupted run's"
    );
}

#[test]
fn sigint_checkpoints_and_the_resumed_run_ends_as_an_uninterrupted_one() {
    interrupted_and_resumed_equals_whole(BOX_PILE, "box_pile");
}

#[test]
fn an_interrupted_coupled_run_resumes_to_the_uninterrupted_hash() {
    interrupted_and_resumed_equals_whole(COUPLED, "coupled");
}

#[test]
fn sigkill_at_any_moment_leaves_readable_files() {
    for (seed, wait_ms) in [3u64, 17, 41, 90, 160].into_iter().enumerate() {
        let out = scratch(&format!("signal_kill_{seed}"));
        let mut child = start(BOX_PILE, &out, "--out");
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
