//! The example binary: its plugins reach `plugins` and case files, and each does what
//! its doc says (the Jacobi solver's column carries its weight; the hopper keeps its
//! grains and discharges).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn my_sablier(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_my-sablier"))
        .args(args)
        .output()
        .expect("my-sablier runs")
}

fn case(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cases")
        .join(name)
        .display()
        .to_string()
}

fn scratch(label: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(label);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Runs a case and reads its series.csv as named columns of numbers.
fn run(name: &str, label: &str) -> Vec<(String, Vec<f64>)> {
    let out = scratch(label);
    let output = my_sablier(&["run", &case(name), "--out", out.to_str().unwrap(), "-q"]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let text = std::fs::read_to_string(out.join("series.csv")).unwrap();
    let mut lines = text.lines();
    let names: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().expect("a number")).collect())
        .collect();
    names
        .into_iter()
        .enumerate()
        .map(|(k, name)| (name, rows.iter().map(|r| r[k]).collect()))
        .collect()
}

fn column<'a>(series: &'a [(String, Vec<f64>)], name: &str) -> &'a [f64] {
    &series.iter().find(|(n, _)| n == name).expect(name).1
}

#[test]
fn the_examples_plugins_are_listed_beside_the_built_in_ones() {
    let output = my_sablier(&["plugins"]);
    let listed = String::from_utf8_lossy(&output.stdout);
    for name in ["jacobi", "hopper", "nscd", "scene"] {
        assert!(
            listed.lines().any(|l| l.trim_start().starts_with(name)),
            "{listed}"
        );
    }
}

/// Three disks of m = ρ π r² on a floor: at rest the floor carries 3 m g. A solver that
/// dropped a contact, or reported the wall impulse with the wrong sign or scale, is off
/// by a third or more.
#[test]
fn the_jacobi_column_carries_its_weight() {
    let series = run("column_jacobi.toml", "column_jacobi");
    let weight = 3.0 * 2500.0 * std::f64::consts::PI * 0.005f64.powi(2) * 9.81;
    let tolerance = 1e-4 * 0.005;
    for (k, t) in column(&series, "t").iter().enumerate() {
        assert!(
            column(&series, "max_penetration")[k] <= tolerance,
            "t = {t}"
        );
        if *t >= 0.2 {
            let floor = -column(&series, "wall.floor.fy")[k];
            assert!((floor - weight).abs() < 1e-6 * weight, "t = {t}: {floor} N");
        }
    }
}

/// No grain vanishes; the discharged count never falls, and the flat floor beside the
/// outlet keeps some grains back.
#[test]
fn the_hopper_keeps_its_grains_and_discharges() {
    let series = run("hopper.toml", "hopper");
    let grains = column(&series, "grains");
    assert!(grains.iter().all(|&n| n == grains[0]) && grains[0] == 230.0);
    assert!(column(&series, "grains_lost").iter().all(|&n| n == 0.0));
    let discharged = column(&series, "hopper.discharged");
    assert!(
        discharged.windows(2).all(|w| w[1] >= w[0]),
        "{discharged:?}"
    );
    let last = *discharged.last().unwrap();
    assert!(last > 0.3 * grains[0] && last < grains[0], "{last}");
}

#[test]
fn bad_example_keys_are_refused_with_their_name() {
    for (set, key) in [
        ("scenario.outlet=0.5", "scenario.outlet"),
        ("contact.jacobi.relaxation=1.5", "contact.jacobi.relaxation"),
    ] {
        let case = if key.starts_with("scenario") {
            "hopper.toml"
        } else {
            "column_jacobi.toml"
        };
        let output = my_sablier(&["check", &self::case(case), "--set", set]);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains(key), "{stderr}");
    }
}
