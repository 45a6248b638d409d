//! The output folder: a foreign non-empty folder is refused (exit 2) unless --force; a
//! rerun into Sablier's own folder leaves no stale frame of the longer run before it,
//! and a file Sablier did not write stays.

mod common;

use std::path::Path;
use std::process::{Command, Output};

use common::{case, scratch};

fn run(out: &Path, extra: &[&str]) -> Output {
    let case = case("box_pile.toml");
    let mut args = vec![
        "run",
        case.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "-q",
        "--set",
        "case.output_every=0.02",
    ];
    args.extend_from_slice(extra);
    Command::new(env!("CARGO_BIN_EXE_sablier"))
        .args(&args)
        .output()
        .expect("sablier runs")
}

fn frames(out: &Path, stem: &str) -> usize {
    std::fs::read_dir(out)
        .unwrap()
        .filter(|e| {
            let name = e.as_ref().unwrap().file_name().into_string().unwrap();
            name.starts_with(stem) && name.ends_with(".vtu")
        })
        .count()
}

#[test]
fn a_foreign_folder_is_refused_unless_forced() {
    let out = scratch("folder_foreign");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("mine.txt"), "not sablier's").unwrap();
    let refused = run(&out, &["--set", "case.end_time=0.02"]);
    let stderr = String::from_utf8_lossy(&refused.stderr);
    assert_eq!(refused.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("--force") && stderr.contains("not empty"),
        "{stderr}"
    );
    assert!(
        !out.join("series.csv").exists(),
        "a refused run wrote nothing"
    );
    let forced = run(&out, &["--set", "case.end_time=0.02", "--force"]);
    assert!(
        forced.status.success(),
        "{}",
        String::from_utf8_lossy(&forced.stderr)
    );
    assert!(out.join("summary.json").exists());
    assert_eq!(
        std::fs::read_to_string(out.join("mine.txt")).unwrap(),
        "not sablier's"
    );
}

#[test]
fn a_rerun_leaves_no_stale_frame_and_keeps_the_users_files() {
    let out = scratch("folder_rerun");
    let long = run(&out, &["--set", "case.end_time=0.1"]);
    assert!(
        long.status.success(),
        "{}",
        String::from_utf8_lossy(&long.stderr)
    );
    assert_eq!(frames(&out, "grains_"), 6);
    std::fs::write(out.join("mine.txt"), "notes").unwrap();
    let short = run(&out, &["--set", "case.end_time=0.04"]);
    assert!(
        short.status.success(),
        "{}",
        String::from_utf8_lossy(&short.stderr)
    );
    assert_eq!(
        frames(&out, "grains_"),
        3,
        "frames of the longer run stayed"
    );
    assert_eq!(frames(&out, "walls_"), 3);
    let rows = std::fs::read_to_string(out.join("series.csv"))
        .unwrap()
        .lines()
        .count();
    assert_eq!(rows, 4, "header and three rows");
    assert_eq!(
        std::fs::read_to_string(out.join("mine.txt")).unwrap(),
        "notes"
    );
}
