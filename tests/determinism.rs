//! Determinism as a checked property: the same case gives the same final state hash
//! (`summary.json`'s `state_hash`, every grain, wall and fluid value as bits), run after
//! run and whatever the size of the thread pool.

mod common;

use std::process::Command;

use common::{case, scratch};

/// `sablier run CASE --set SETS` with RAYON_NUM_THREADS = `threads`; the state hash.
fn hash(case_file: &str, sets: &[&str], threads: usize, label: &str) -> String {
    let out = scratch(label);
    let mut command = Command::new(env!("CARGO_BIN_EXE_sablier"));
    command
        .args(["run", case(case_file).to_str().unwrap(), "-q", "--out"])
        .arg(&out)
        .env("RAYON_NUM_THREADS", threads.to_string());
    for set in sets {
        command.args(["--set", set]);
    }
    let output = command.output().expect("sablier runs");
    assert!(
        output.status.success(),
        "{case_file}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let hash = summary["state_hash"]
        .as_str()
        .expect("a state hash")
        .to_owned();
    assert_eq!(hash.len(), 16, "{hash}");
    hash
}

fn same_hash_each_run(case_file: &str, sets: &[&str], threads: &[usize]) -> String {
    let first = hash(case_file, sets, threads[0], &format!("det_{case_file}_a"));
    for (k, &n) in threads.iter().enumerate() {
        let again = hash(case_file, sets, n, &format!("det_{case_file}_{k}"));
        assert_eq!(
            again, first,
            "{case_file}: run {k} with {n} threads differs"
        );
    }
    first
}

#[test]
fn the_box_pile_ends_in_the_same_state_each_run() {
    let short = same_hash_each_run("box_pile.toml", &["case.end_time=0.1"], &[1, 1]);
    // The hash sees the state: a run 10 ms longer ends elsewhere.
    let longer = hash(
        "box_pile.toml",
        &["case.end_time=0.11"],
        1,
        "det_box_longer",
    );
    assert_ne!(short, longer);
}

#[test]
fn the_mill_ends_in_the_same_state_each_run() {
    same_hash_each_run(
        "mill_2d.toml",
        &["case.end_time=0.02", "case.vtk=false"],
        &[1, 2],
    );
}

#[test]
fn the_porous_channel_ends_in_the_same_state_each_run() {
    let hashes = same_hash_each_run("porous_channel.toml", &["case.end_time=1.0"], &[1, 2, 4]);
    let longer = hash(
        "porous_channel.toml",
        &["case.end_time=2.0"],
        1,
        "det_channel_longer",
    );
    assert_ne!(hashes, longer, "the fluid's fields are in the hash");
}

#[test]
fn the_coupled_box_ends_in_the_same_state_each_run() {
    same_hash_each_run(
        "hindered_box.toml",
        &["case.end_time=0.004", "case.vtk=false"],
        &[1, 2, 4],
    );
}
