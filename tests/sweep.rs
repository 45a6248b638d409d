//! `sablier sweep` on the inclined plane (a 2 × 2 grid of angle and friction, one
//! friction refused): the table's rows, the refused points marked failed while the others
//! run, a resumed sweep that recomputes nothing, and a planned sweep run by a plain shell
//! loop in place of SLURM whose collected table equals the local one; a point failing
//! midway, and an interrupted point that goes on from its checkpoint (box pile).

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::SystemTime;

use sablier::framework::statistics::steady_state;

const SABLIER: &str = env!("CARGO_BIN_EXE_sablier");

/// The grid and settings both sweeps share: 2 s of rolling, a row every 0.05 s.
fn grid_args(case: &Path) -> Vec<String> {
    [
        "sweep",
        &case.display().to_string(),
        "--set",
        "case.end_time=2",
        "--set",
        "case.output_every=0.05",
        "--set",
        "case.vtk=false",
        "--param",
        "scenario.angle_degrees=[20, 30]",
        "--param",
        "scenario.mu=[0.5, -1]",
        "--observe",
        "slip",
        "--observe",
        "v_slope",
    ]
    .map(String::from)
    .to_vec()
}

fn sablier(args: &[String]) -> Output {
    Command::new(SABLIER)
        .args(args)
        .output()
        .expect("sablier starts")
}

fn sweep_into(dir: &Path) -> Output {
    let mut args = grid_args(&common::case("inclined_plane.toml"));
    args.extend([
        "--out".into(),
        dir.display().to_string(),
        "--jobs".into(),
        "2".into(),
    ]);
    sablier(&args)
}

/// The cells of a CSV line, with double-quoted cells unquoted.
fn csv_cells(line: &str) -> Vec<String> {
    let (mut cells, mut cell, mut quoted, mut chars) =
        (Vec::new(), String::new(), false, line.chars().peekable());
    while let Some(c) = chars.next() {
        match (quoted, c) {
            (true, '"') if chars.peek() == Some(&'"') => {
                cell.push('"');
                chars.next();
            }
            (_, '"') => quoted = !quoted,
            (false, ',') => cells.push(std::mem::take(&mut cell)),
            _ => cell.push(c),
        }
    }
    cells.push(cell);
    cells
}

fn table(dir: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(dir.join("sweep.csv")).expect("sweep.csv written");
    let mut lines = text.lines().map(csv_cells);
    (lines.next().expect("a header"), lines.collect())
}

fn modified(path: PathBuf) -> SystemTime {
    std::fs::metadata(&path)
        .and_then(|m| m.modified())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

#[test]
fn a_local_sweep_tabulates_marks_refused_points_and_resumes() {
    let dir = common::scratch("sweep-local");
    let first = sweep_into(&dir);
    // A failed point makes the exit code 1; the others still ran.
    assert_eq!(first.status.code(), Some(1), "{}", stderr(&first));
    let (header, rows) = table(&dir);
    let at = |name: &str| header.iter().position(|h| h == name).expect(name);
    assert_eq!(
        header[..5],
        [
            "point",
            "scenario.angle_degrees",
            "scenario.mu",
            "status",
            "error"
        ]
    );
    assert_eq!(rows.len(), 4);
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row[0], k.to_string());
        assert_eq!(row[1], ["20", "20", "30", "30"][k]);
        assert_eq!(row[2], ["0.5", "-1", "0.5", "-1"][k]);
        if k % 2 == 1 {
            assert_eq!(row[at("status")], "failed");
            assert!(
                row[at("error")].contains("scenario.mu")
                    && row[at("error")].contains("non-negative"),
                "{row:?}"
            );
            assert!(!dir.join(format!("point-{k}")).exists());
            continue;
        }
        assert_eq!(row[at("status")], "completed", "{row:?}");
        // The table's numbers are the statistics of the point's own series.
        let series = common::Series::read(&dir.join(format!("point-{k}/series.csv")));
        let s = steady_state(&series.numbers("slip")).unwrap();
        assert_eq!(row[at("slip.mean")].parse::<f64>().unwrap(), s.mean);
        assert_eq!(
            row[at("slip.std_error")].parse::<f64>().unwrap(),
            s.std_error
        );
        // v_slope grows along the run: no steady estimate, and the note says why.
        assert_eq!(row[at("v_slope.mean")], "");
        assert!(
            row[at("note")].contains("v_slope: the autocorrelation time"),
            "{row:?}"
        );
    }
    for png in [
        "slip-vs-scenario_angle_degrees.png",
        "slip-vs-scenario_mu.png",
    ] {
        assert!(dir.join(png).exists(), "{png}");
    }
    let stamps = |dir: &Path| [0, 2].map(|k| modified(dir.join(format!("point-{k}/summary.json"))));
    let before = stamps(&dir);
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    let again = sweep_into(&dir);
    assert_eq!(again.status.code(), Some(1));
    assert!(
        stderr(&again).contains("2 already done, 2 refused at load, 0 to run"),
        "{}",
        stderr(&again)
    );
    assert_eq!(stamps(&dir), before, "a finished point was recomputed");
    assert_eq!(std::fs::read_to_string(dir.join("sweep.csv")).unwrap(), csv);
    // Another case (a longer run) has another hash: every point runs again.
    let mut longer = grid_args(&common::case("inclined_plane.toml"));
    longer.extend(["--set", "case.end_time=2.5", "--out"].map(String::from));
    longer.push(dir.display().to_string());
    let rerun = sablier(&longer);
    assert!(
        stderr(&rerun).contains("0 already done, 2 refused at load, 2 to run"),
        "{}",
        stderr(&rerun)
    );
}

#[test]
fn a_planned_sweep_run_by_a_shell_loop_collects_the_local_table() {
    let local = common::scratch("sweep-reference");
    sweep_into(&local);
    let planned = common::scratch("sweep-plan");
    let mut args = grid_args(&common::case("inclined_plane.toml"));
    args.extend(["--plan".into(), planned.display().to_string()]);
    let plan = sablier(&args);
    assert!(plan.status.success(), "{}", stderr(&plan));
    assert!(planned.join("point-0.toml").exists() && !planned.join("point-1.toml").exists());
    let script = planned.join("sweep.slurm");
    let text = std::fs::read_to_string(&script).unwrap();
    let array = text
        .lines()
        .find_map(|l| l.strip_prefix("#SBATCH --array="))
        .expect("an --array line");
    assert_eq!(array, "0,2", "the refused points are not in the array");
    let before_collect = sablier(&[
        "sweep".into(),
        "--collect".into(),
        planned.display().to_string(),
    ]);
    assert_eq!(before_collect.status.code(), Some(1));
    assert_eq!(table(&planned).1[0][3], "not run");
    // The job array, run by a plain loop: each task sees its SLURM_ARRAY_TASK_ID.
    let ids = array.replace(',', " ");
    let shell = Command::new("bash")
        .arg("-c")
        .arg(format!(
            "for K in {ids}; do SLURM_ARRAY_TASK_ID=$K bash \"$0\" || exit 1; done"
        ))
        .arg(&script)
        .output()
        .unwrap();
    assert!(shell.status.success(), "{}", stderr(&shell));
    let collect = sablier(&[
        "sweep".into(),
        "--collect".into(),
        planned.display().to_string(),
    ]);
    assert_eq!(collect.status.code(), Some(1), "{}", stderr(&collect));
    assert_eq!(
        std::fs::read_to_string(planned.join("sweep.csv")).unwrap(),
        std::fs::read_to_string(local.join("sweep.csv")).unwrap()
    );
    let hash = |dir: &Path| {
        let text = std::fs::read_to_string(dir.join("point-2/summary.json")).unwrap();
        serde_json::from_str::<serde_json::Value>(&text).unwrap()["state_hash"].clone()
    };
    assert_eq!(hash(&planned), hash(&local));
}

#[test]
fn bad_sweeps_are_refused_with_exit_code_2() {
    let case = common::case("inclined_plane.toml").display().to_string();
    let dir = common::scratch("sweep-bad").display().to_string();
    let cases: [(&[&str], &str); 4] = [
        (&["--param", "scenario.mu=0.5"], "not a list"),
        (&["--param", "scenario.mu=[-1, -2]"], "no point can run"),
        (
            &["--param", "scenario.mu=[0.5]", "--observe", "nope"],
            "--observe nope",
        ),
        (&["--param", "scenario.mu=[0.5]", "--jobs", "0"], "--jobs"),
    ];
    for (extra, message) in cases {
        let mut args: Vec<String> = ["sweep", &case, "--out", &dir].map(String::from).to_vec();
        args.extend(extra.iter().map(|s| s.to_string()));
        let output = sablier(&args);
        assert_eq!(
            output.status.code(),
            Some(2),
            "{extra:?}: {}",
            stderr(&output)
        );
        assert!(
            stderr(&output).contains(message),
            "{extra:?}: {}",
            stderr(&output)
        );
    }
    let output = sablier(&["sweep".into(), "--collect".into(), "/nonexistent".into()]);
    assert_eq!(output.status.code(), Some(2));
    assert!(
        stderr(&output).contains("not a sweep folder"),
        "{}",
        stderr(&output)
    );
}

#[test]
fn a_point_that_fails_midway_is_marked_with_its_error_and_retried_on_resume() {
    // One contact sweep per step cannot converge the settling pile: that point stops at
    // its first hard step; the default cap completes.
    let dir = common::scratch("sweep-midway");
    let case = common::case("box_pile.toml").display().to_string();
    let args: Vec<String> = [
        "sweep",
        &case,
        "--set",
        "case.end_time=0.05",
        "--set",
        "case.max_step_retries=0",
        "--set",
        "case.vtk=false",
        "--param",
        "contact.nscd.max_iterations=[1, 2000]",
        "--out",
        &dir.display().to_string(),
    ]
    .map(String::from)
    .to_vec();
    let first = sablier(&args);
    assert_eq!(first.status.code(), Some(1), "{}", stderr(&first));
    let (header, rows) = table(&dir);
    let [status, error] = ["status", "error"].map(|c| header.iter().position(|h| h == c).unwrap());
    assert_eq!(
        (rows[0][status].as_str(), rows[1][status].as_str()),
        ("failed", "completed")
    );
    assert!(
        rows[0][error].contains("contact solve did not converge"),
        "{:?}",
        rows[0]
    );
    let again = sablier(&args);
    assert!(
        stderr(&again).contains("1 already done, 0 refused at load, 1 to run"),
        "{}",
        stderr(&again)
    );
}

#[test]
fn an_interrupted_point_goes_on_from_its_checkpoint() {
    // At the defaults: a resumed box pile ends in the uninterrupted run's bits
    // (tests/resume.rs).
    let sets = [
        "case.output_every=0.01",
        "case.end_time=0.6",
        "case.vtk=false",
    ];
    let case = common::case("box_pile.toml").display().to_string();
    let dir = common::scratch("sweep-interrupted");
    let point = dir.join("point-0");
    let mut args: Vec<String> = vec!["sweep".into(), case.clone()];
    for set in sets {
        args.extend(["--set".into(), set.into()]);
    }
    args.extend(["--param", "case.dt_max=[1e-3]"].map(String::from));
    // A planned sweep (the folder is the sweep's), whose point 0 is started by hand as
    // the sweep would start it and stopped by SIGINT.
    let plan = [
        args.clone(),
        vec!["--plan".into(), dir.display().to_string()],
    ]
    .concat();
    assert!(sablier(&plan).status.success());
    let mut run = Command::new(SABLIER);
    run.args(["run", &case]);
    for set in sets.iter().chain(&["case.dt_max=1e-3"]) {
        run.args(["--set", set]);
    }
    let mut child = run
        .arg("--out")
        .arg(&point)
        .arg("--quiet")
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let rows =
        || std::fs::read_to_string(point.join("series.csv")).map_or(0, |t| t.lines().count());
    while rows() < 4 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    unsafe { libc::kill(child.id() as i32, libc::SIGINT) };
    assert_eq!(child.wait().unwrap().code(), Some(130));
    args.extend(["--out".into(), dir.display().to_string()]);
    let sweep = sablier(&args);
    assert!(sweep.status.success(), "{}", stderr(&sweep));
    assert!(
        stderr(&sweep).contains("point-0 completed (resumed from its checkpoint)"),
        "{}",
        stderr(&sweep)
    );
    // The resumed point ends where one uninterrupted run ends.
    let whole = common::scratch("sweep-uninterrupted");
    let mut args: Vec<String> = vec!["run".into(), case];
    for set in sets.iter().chain(&["case.dt_max=1e-3"]) {
        args.extend(["--set".into(), set.to_string()]);
    }
    args.extend([
        "--out".into(),
        whole.display().to_string(),
        "--quiet".into(),
    ]);
    assert!(sablier(&args).status.success());
    let summary = |dir: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
    };
    assert_eq!(summary(&point)["state_hash"], summary(&whole)["state_hash"]);
    let series = |dir: &Path| std::fs::read(dir.join("series.csv")).unwrap();
    assert!(
        series(&point) == series(&whole),
        "the resumed series differs"
    );
}
