//! The `obstacle-channel` scenario, dry, at a reduced size (a channel 6 cm × 40 cm,
//! 400 grains of r = 3 mm, a disk of R = 1 cm): recycling conserves the grains, a
//! reinjected grain overlaps nothing, the buffer zone's reset holds, bad keys exit 2.

mod common;

use std::path::PathBuf;
use std::process::Command;

use sablier::framework::Vec2;
use sablier::framework::step::{StepWorkspace, step};

const SMALL: &str = r#"[case]
name = "obstacle-channel-small"
end_time = 2.0
dt_max = 5e-3
output_every = 0.05
vtk = false

[contact]
solver = "nscd"

[scenario]
kind = "obstacle-channel"
width = 0.06
height = 0.4
obstacle_radius = 0.01
count = 400
recycle_below = -0.16
hold_below = -0.145
buffer_min = 0.11
inject_min = 0.14
inject_max = 0.185
"#;

/// The fluid on the flow zone only (between hold_below and buffer_min), MigFlow's
/// conditions: sides and bottom at the stream velocity (superficial), top open at p = 0.
const FLUID: &str = r#"
[fluid]
solver = "fem"
density = 1000.0
viscosity = 1e-3
outside = "dry"
solid_volume_factor = 0.7

[fluid.mesh]
kind = "rectangle-with-hole"
min = [-0.03, -0.145]
max = [0.03, 0.11]
radius = 0.01
size = 0.01
obstacle_size = 0.002

[fluid.boundaries]
left = { kind = "velocity", value = [0.0, -0.05] }
right = { kind = "velocity", value = [0.0, -0.05] }
bottom = { kind = "velocity", value = [0.0, -0.05] }
top = { kind = "pressure", value = 0.0 }
obstacle = { kind = "wall" }

[drag]
law = "migflow"
"#;

const SPEED: f64 = 0.05;
const RECYCLE_BELOW: f64 = -0.16;
const BUFFER: (f64, f64) = (0.11, 0.14);

fn small_case(label: &str) -> PathBuf {
    write_case(label, SMALL.to_string())
}

fn wet_case(label: &str) -> PathBuf {
    let text = SMALL.replace("dt_max = 5e-3\n", "dt_max = 5e-3\nfluid_dt = 5e-3\n");
    write_case(label, text + FLUID)
}

fn write_case(label: &str, text: String) -> PathBuf {
    let dir = common::scratch(label);
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("small.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// `sablier run CASE --set SET --out OUT`: exit code and stderr.
fn run_cli(case: &std::path::Path, set: &str, out: &std::path::Path) -> (Option<i32>, String) {
    let output = Command::new(env!("CARGO_BIN_EXE_sablier"))
        .args(["run", case.to_str().unwrap(), "--set", set, "--out"])
        .arg(out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    (output.status.code(), stderr)
}

/// Over 2 s (about 1.5 passes of the stream through the flow zone), grains are recycled
/// and none is lost: every row counts 400 grains, in the channel or waiting.
#[test]
fn recycling_conserves_the_grains() {
    let case = small_case("channel_conserves");
    let (summary, series, _) = common::run(&case, &[], "channel_conserves_out");
    assert_eq!(summary.grains_lost, 0);
    let (grains, lost) = (series.numbers("grains"), series.numbers("grains_lost"));
    let (inside, parked) = (
        series.numbers("channel.in_channel"),
        series.numbers("channel.parked"),
    );
    for k in 0..grains.len() {
        assert_eq!((grains[k], lost[k]), (400.0, 0.0), "row {k}");
        assert_eq!(inside[k] + parked[k], 400.0, "row {k}");
    }
    let recycled: f64 = series.numbers("channel.recycled").iter().sum();
    assert!(recycled >= 20.0, "only {recycled} grains recycled");
    let drag = series.numbers("channel.drag");
    assert!(
        drag[1..].iter().all(|d| *d > 0.0),
        "drag along the stream: {drag:?}"
    );
}

/// With one draw per grain and a reinjection zone one grain tall, some grains find no
/// room and wait beside the channel; they come back, and none is lost.
#[test]
fn grains_without_room_wait_and_come_back() {
    let case = small_case("channel_parks");
    let sets = [
        "scenario.inject_attempts=1",
        "scenario.inject_max=0.15",
        "case.end_time=1.5",
    ];
    let (summary, series, _) = common::run(&case, &sets, "channel_parks_out");
    assert_eq!(summary.grains_lost, 0);
    let (inside, parked) = (
        series.numbers("channel.in_channel"),
        series.numbers("channel.parked"),
    );
    assert!(parked.iter().any(|p| *p > 0.0), "no grain waited");
    for k in 0..inside.len() {
        assert_eq!(inside[k] + parked[k], 400.0, "row {k}");
    }
    assert!(series.numbers("max_penetration").iter().all(|p| *p < 3e-6));
}

/// Every step: the scenario's action leaves each grain of the buffer zone at exactly
/// (0, −v_e) without spin, and each grain it moved from below `recycle_below` overlaps
/// no other grain (|x_i − x_j| ≥ r_i + r_j) and lies in the reinjection zone, moving
/// down faster than v_e.
#[test]
fn reinjected_grains_overlap_nothing_and_the_buffer_resets() {
    let case = small_case("channel_steps");
    let (_, mut sim) = sablier::load_case(&case, &[]).unwrap();
    let mut ws = StepWorkspace::default();
    let (mut reinjected, mut buffered) = (0, 0);
    for _ in 0..600 {
        let below: Vec<usize> = (0..sim.state.grains.len())
            .filter(|&i| sim.state.grains.position[i].y < RECYCLE_BELOW)
            .collect();
        sim.scenario.act(&mut sim.state, 5e-3);
        let g = &sim.state.grains;
        for &i in &below {
            let x = g.position[i];
            assert!((0.14..=0.185).contains(&x.y), "grain {i} re-entered at {x}");
            assert!(-g.velocity[i].y > SPEED && g.velocity[i].x == 0.0);
            for j in (0..g.len()).filter(|&j| j != i) {
                let gap = (g.position[j] - x).norm() - g.radius[i] - g.radius[j];
                assert!(gap >= 0.0, "grain {i} re-entered {gap:e} m into grain {j}");
            }
            reinjected += 1;
        }
        for i in (0..g.len()).filter(|&i| (BUFFER.0..BUFFER.1).contains(&g.position[i].y)) {
            assert_eq!(g.velocity[i], Vec2::new(0.0, -SPEED), "grain {i}");
            assert_eq!(g.omega[i], 0.0);
            buffered += 1;
        }
        step(&mut sim, &mut ws, 1.0).unwrap();
    }
    assert!(reinjected >= 10, "{reinjected} grains reinjected");
    assert!(buffered >= 600, "{buffered} buffer resets seen");
}

/// A bad value or an unknown key stops `sablier run` with exit code 2, naming the key.
#[test]
fn bad_keys_exit_2_naming_the_key() {
    let case = small_case("channel_bad");
    for (set, key) in [
        ("scenario.speed=-0.05", "scenario.speed"),
        ("scenario.inject_speed=0.01", "scenario.inject_speed"),
        ("scenario.count=5000", "scenario.count"),
        ("scenario.inject_min=0.1", "scenario.inject_min"),
        ("scenario.obstacle_radius=0.03", "scenario.width"),
        ("scenario.sped=1.0", "sped"),
    ] {
        let out = case.with_file_name(format!("out-{key}"));
        let (code, stderr) = run_cli(&case, set, &out);
        assert_eq!(code, Some(2), "{set}: {stderr}");
        assert!(stderr.contains(key), "{set}: {stderr}");
        assert!(!out.exists(), "{set}: output folder written");
    }
}

/// The immersed variant: the fluid on the flow zone, the grains outside it dry. Over
/// 0.5 s the grains are conserved, the fluid's force on the hole is written beside the
/// contact force and added to it in the drag, and the grains outside the mesh are
/// counted dry.
#[test]
fn the_immersed_channel_keeps_its_grains_and_writes_the_fluid_force() {
    let case = wet_case("channel_wet");
    let (summary, series, _) = common::run(&case, &["case.end_time=0.5"], "channel_wet_out");
    assert_eq!(summary.grains_lost, 0);
    assert!(series.numbers("grains").iter().all(|n| *n == 400.0));
    let fluid = series.numbers("fluid.obstacle.fy");
    assert!(
        fluid[1..].iter().all(|f| f.is_finite() && *f != 0.0),
        "{fluid:?}"
    );
    let dry = series.numbers("fluid.dry_grains");
    assert!(dry[1..].iter().all(|d| *d > 0.0 && *d < 400.0), "{dry:?}");
    // The drag is the contact part plus the fluid's, which is the FEM's force on the hole.
    let (drag, contact) = (
        series.numbers("channel.drag"),
        series.numbers("channel.contact_drag"),
    );
    let part = series.numbers("channel.fluid_drag");
    for k in 0..drag.len() {
        assert_eq!(part[k], -fluid[k], "row {k}");
        assert_eq!(drag[k], contact[k] + part[k], "row {k}");
    }
    assert!(
        contact.iter().any(|c| *c > 0.0),
        "grains touch the disk: {contact:?}"
    );
}

/// The obstacle the grains meet and the hole the fluid sees must be one circle: a
/// mesh's radius or centre off the scenario's, or an obstacle off the mesh's, exits 2
/// naming the mesh's key; nothing is written.
#[test]
fn the_hole_and_the_obstacle_wall_must_be_one_circle() {
    let case = wet_case("channel_hole");
    for set in [
        "fluid.mesh.radius=0.0105",
        "fluid.mesh.centre=[0.001, 0.0]",
        "scenario.obstacle_radius=0.011",
    ] {
        let out = case.with_file_name("out");
        let (code, stderr) = run_cli(&case, set, &out);
        assert_eq!(code, Some(2), "{set}: {stderr}");
        assert!(stderr.contains("fluid.mesh.radius"), "{set}: {stderr}");
        assert!(stderr.contains("same circle"), "{set}: {stderr}");
        assert!(!out.exists());
    }
}

/// The shipped cases load (the full immersed one builds its mesh and checks its hole
/// against the obstacle wall); the dry one runs 0.2 s with its grains.
#[test]
fn the_shipped_cases_load_and_the_dry_one_runs() {
    let (_, sim) = sablier::load_case(&common::case("obstacle_channel.toml"), &[]).unwrap();
    assert_eq!(sim.state.grains.len(), 9500);
    assert!(sim.fluid.is_some());
    let dry = common::case("obstacle_channel_dry.toml");
    let (summary, series, _) = common::run(&dry, &["case.end_time=0.2"], "channel_dry_case");
    assert_eq!(summary.grains_lost, 0);
    assert!(
        series
            .numbers("channel.in_channel")
            .iter()
            .all(|n| *n == 470.0)
    );
}

/// The small immersed channel of the drag study, with the fluid off, is the shipped dry
/// case to the bit: the study's dry points are that case's runs.
#[test]
fn the_small_immersed_channel_run_dry_is_the_dry_case() {
    let (_, sim) = sablier::load_case(&common::case("obstacle_channel_small.toml"), &[]).unwrap();
    assert!(sim.fluid.is_some());
    let sets = [
        "case.end_time=0.3",
        "case.output_every=0.05",
        "case.vtk=false",
        "fluid.solver=\"none\"",
    ];
    let series = |name: &str| {
        let (_, _, out) = common::run(&common::case(name), &sets, &format!("{name}_off"));
        std::fs::read(out.join("series.csv")).unwrap()
    };
    assert_eq!(
        series("obstacle_channel_small.toml"),
        series("obstacle_channel_dry.toml")
    );
}

/// A run stopped at 0.3 s (checkpoints every 0.2 s) and resumed to 0.6 s writes the same `series.csv` bits
/// and ends in the same state as one run to 0.6 s: held and parked grains are found from
/// their positions, and the reinjection draws are seeded by the step (NSCD's warm start
/// and polish, kept in no checkpoint, are off as in tests/resume.rs).
#[test]
fn a_resumed_channel_run_equals_the_uninterrupted_one() {
    let case = small_case("channel_resume");
    let sablier = |mode: &str, out: &std::path::Path, end: &str| {
        let output = Command::new(env!("CARGO_BIN_EXE_sablier"))
            .args(["run", case.to_str().unwrap(), "-q", mode])
            .arg(out)
            .args(["--set", "case.checkpoint_every=0.2", "--set"])
            .arg(format!("case.end_time={end}"))
            .args(["--set", "contact.nscd.warm_start=false"])
            .args(["--set", "contact.nscd.polish=\"off\""])
            .output()
            .unwrap();
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
    };
    let (whole, parts) = (case.with_file_name("whole"), case.with_file_name("parts"));
    sablier("--out", &whole, "0.6");
    sablier("--out", &parts, "0.3");
    sablier("--resume", &parts, "0.6");
    let read = |dir: &std::path::Path, name: &str| std::fs::read(dir.join(name)).unwrap();
    assert!(read(&whole, "series.csv") == read(&parts, "series.csv"));
    let hash = |dir: &std::path::Path| {
        let text = String::from_utf8(read(dir, "summary.json")).unwrap();
        let at = text.find("\"state_hash\"").unwrap();
        text[at..at + 60].to_owned()
    };
    assert_eq!(hash(&whole), hash(&parts));
    let recycled: f64 = common::Series::read(&whole.join("series.csv"))
        .numbers("channel.recycled")
        .iter()
        .sum();
    assert!(recycled > 0.0, "no recycling before the end");
}

/// `--set fluid.solver="none"` on the immersed file runs it dry, as a sweep between
/// the two does: the fluid's keys and the drag law are named as unused on stderr, and
/// the run is the dry case's, bit for bit.
#[test]
fn the_immersed_file_with_the_fluid_off_is_the_dry_case() {
    let wet = wet_case("channel_fluid_off");
    let off = wet.with_file_name("out-off");
    let output = Command::new(env!("CARGO_BIN_EXE_sablier"))
        .args(["run", wet.to_str().unwrap(), "-q", "--out"])
        .arg(&off)
        .args([
            "--set",
            "fluid.solver=\"none\"",
            "--set",
            "case.end_time=0.2",
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(0), "{stderr}");
    assert!(
        stderr.contains("fluid.solver = \"none\"") && stderr.contains("fluid.mesh"),
        "{stderr}"
    );
    let dry = small_case("channel_fluid_off_dry");
    let (_, _, dry_out) = common::run(&dry, &["case.end_time=0.2"], "channel_fluid_off_dry_out");
    let series = |dir: &std::path::Path| std::fs::read(dir.join("series.csv")).unwrap();
    assert!(series(&off) == series(&dry_out), "the runs differ");
}
