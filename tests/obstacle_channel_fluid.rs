//! The `obstacle-channel` scenario's drag with a fluid: the total is the grains' contact
//! part plus the fluid's force on the mesh's hole, and without grains it is the FEM's
//! boundary force (the bookkeeping) and the DFG 2D-1 cylinder drag (the reference).

mod common;

/// The DFG benchmark 2D-1 (Schäfer & Turek 1996; c_D = 5.5795 from John & Matthies
/// 2001) turned to the scenario's frame: the stream flows down (−y), the cylinder
/// (D = 0.1 m) at the origin, 0.2 m below the inlet and 0.2 m from the left wall of a
/// channel 0.41 m wide and 2.2 m long; parabolic inflow of U_max = 0.3 m/s (mean 0.2),
/// ρ = 1, μ = 1e-3 (Re = 20), no gravity, no grains.
const DFG: &str = r#"[case]
name = "obstacle-channel-dfg"
end_time = 20.0
dt_max = 1.0
output_every = 5.0
gravity = [0.0, 0.0]
vtk = false

[scenario]
kind = "obstacle-channel"
count = 0
width = 0.41
height = 4.0
obstacle_radius = 0.05

[fluid]
solver = "fem"
density = 1.0
viscosity = 1e-3

[fluid.mesh]
kind = "rectangle-with-hole"
min = [-0.2, -2.0]
max = [0.21, 0.2]
radius = 0.05
size = 0.02
obstacle_size = 0.002

[fluid.boundaries]
top = { kind = "velocity", expression = ["0", "-4 * 0.3 * (x + 0.2) * (0.21 - x) / 0.41^2"] }
bottom = { kind = "pressure", value = 0.0 }
left = { kind = "wall" }
right = { kind = "wall" }
obstacle = { kind = "wall" }
"#;

fn write_case(name: &str, text: &str) -> std::path::PathBuf {
    let dir = common::scratch(name);
    std::fs::create_dir_all(&dir).unwrap();
    let case = dir.join("case.toml");
    std::fs::write(&case, text).unwrap();
    case
}

/// c_D = 2 F_D / (ρ U_mean² D) = channel.drag / (0.5 × 1 × 0.2² × 0.1), within 1 % of
/// 5.5795 (the FEM's own cylinder is checked to 0.5 % in tests/fluid_cases.rs).
#[test]
fn the_grain_free_channel_gives_the_dfg_drag_coefficient() {
    let case = write_case("channel_dfg", DFG);
    let (_, series, _) = common::run(&case, &[], "channel_dfg_out");
    let last = |name: &str| *series.numbers(name).last().unwrap();
    let drag = last("channel.drag") / 0.002;
    eprintln!("c_D {drag:.5}");
    assert!((drag / 5.57953523384 - 1.0).abs() < 0.01, "c_D {drag}");
    assert_eq!(last("channel.contact_drag"), 0.0);
}

/// Without grains the scenario's drag and lift are the FEM's force on the hole at every
/// output time, to the bit (several fluid steps per output interval), and not zero.
#[test]
fn without_grains_the_drag_is_the_fems_boundary_force() {
    let mut text = DFG.replace("end_time = 20.0", "end_time = 3.0");
    text = text.replace("output_every = 5.0", "output_every = 1.0\nfluid_dt = 0.25");
    text = text.replace("dt_max = 1.0", "dt_max = 0.25");
    let case = write_case("channel_bookkeeping", &text);
    let (_, series, _) = common::run(&case, &[], "channel_bookkeeping_out");
    let (drag, lift) = (
        series.numbers("channel.drag"),
        series.numbers("channel.lift"),
    );
    let (fx, fy) = (
        series.numbers("fluid.obstacle.fx"),
        series.numbers("fluid.obstacle.fy"),
    );
    assert_eq!(drag.len(), 4);
    for k in 1..drag.len() {
        assert!(
            fy[k] < -1e-3,
            "row {k}: the fluid pushes the cylinder down, {fy:?}"
        );
        assert_eq!(drag[k], -fy[k], "row {k}");
        assert_eq!(lift[k], fx[k], "row {k}");
    }
}

/// The channel implies MigFlow's boundary conditions at its stream speed: the shipped
/// immersed case, which writes none, run grain-free at v_e = 0.1 gives the bits of the
/// same case with those conditions written out at 0.1; the conditions at the shipped
/// 0.05 give other bits. So `--set scenario.speed` (and a sweep over it) moves the fluid's
/// inlet, outlet and sides with the grains.
#[test]
fn the_stream_speed_sets_the_fluids_boundary_conditions() {
    let shipped = std::fs::read_to_string(common::case("obstacle_channel.toml")).unwrap();
    let own = shipped.lines().any(|l| l.starts_with("[fluid.boundaries]"));
    assert!(!own, "the case writes its own");
    let explicit = |speed: f64| {
        let v = format!("{{ kind = \"velocity\", value = [0.0, {}] }}", -speed);
        format!(
            "{shipped}\n[fluid.boundaries]\nleft = {v}\nright = {v}\nbottom = {v}\n\
             top = {{ kind = \"pressure\", value = 0.0 }}\nobstacle = {{ kind = \"wall\" }}\n"
        )
    };
    let sets = [
        "scenario.count=0",
        "scenario.speed=0.1",
        "case.end_time=0.05",
        "case.output_every=0.025",
        "case.vtk=false",
    ];
    let run = |label: &str, text: Option<String>| {
        let case = match text {
            Some(text) => write_case(label, &text),
            None => common::case("obstacle_channel.toml"),
        };
        let (_, _, out) = common::run(&case, &sets, &format!("{label}_out"));
        std::fs::read(out.join("series.csv")).unwrap()
    };
    let implied = run("channel_implied", None);
    assert_eq!(implied, run("channel_explicit", Some(explicit(0.1))));
    assert_ne!(implied, run("channel_explicit_slow", Some(explicit(0.05))));
}
