//! A grain shot at 50 m/s at a wall and at a grain does not pass through them: the step
//! adapts so that no grain moves more than half the alert distance per step.

mod common;

use common::run;

const SHOT: &str = r#"
[case]
name = "shot"
end_time = 0.02
dt_max = 1e-3
output_every = 0.01
inertia = "disk"
gravity = [0.0, 0.0]
domain = { min = [-1.0, -1.0], max = [1.0, 1.0] }

[contact]
solver = "nscd"

[scenario]
kind = "scene"

[friction]
"glass/glass" = 0.3
"glass/wall" = 0.3

[[walls]]
name = "target"
kind = "segment"
from = [0.5, -0.5]
to = [0.5, 0.5]
material = "wall"

[[grains]]
position = [0.0, 0.0]
radius = 0.005
density = 2500.0
material = "glass"
velocity = [50.0, 0.0]

[[grains]]
position = [0.0, 0.2]
radius = 0.005
density = 2500.0
material = "glass"
velocity = [50.0, 0.0]

[[grains]]
position = [0.3, 0.2]
radius = 0.005
density = 2500.0
material = "glass"
"#;

#[test]
fn fast_grains_neither_cross_a_wall_nor_each_other() {
    // 50 m/s with an alert distance of 5 mm: at most 2.5 mm per step, so the first
    // grain's 0.495 m to the wall take at least 198 steps.
    shoot(&[], 0.495 / 2.5e-3, "shot");
}

/// In the frame of the bodies' common velocity (`case.relative_displacement`) the
/// grains at 50 m/s and the wall and grain at rest each move 25 m/s from it: each pair
/// closes by at most the whole alert distance per step, 99 steps to the wall, and
/// still nothing crosses or overlaps.
#[test]
fn in_the_relative_frame_nothing_crosses_either() {
    let sets = ["case.relative_displacement=true"];
    shoot(&sets, 0.495 / 5e-3, "shot_relative");
}

fn shoot(sets: &[&str], min_steps: f64, name: &str) {
    let path = common::scratch(&format!("{name}_case")).with_extension("toml");
    std::fs::write(&path, SHOT).unwrap();
    let (summary, series, out) = run(&path, sets, name);
    assert_eq!(summary.grains_lost, 0);
    let steps = series.at("steps", 0.01);
    assert!(steps >= min_steps, "{steps} steps to t = 0.01 s");
    let overlap = series.numbers("max_penetration");
    assert!(overlap.iter().all(|p| *p <= 5e-7), "overlaps {overlap:?}");
    // Every grain is still on the near side of the wall (x + r ≤ 0.5), read from the
    // last ParaView frame.
    let frame = std::fs::read_to_string(out.join("grains_00002.vtu")).unwrap();
    let points = frame.split("Name=\"Points\"").nth(1).unwrap();
    let values: Vec<f64> = points
        .split_once('>')
        .unwrap()
        .1
        .split("</DataArray>")
        .next()
        .unwrap()
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect();
    for x in values.chunks(3).map(|p| p[0]) {
        assert!(x + 0.005 <= 0.5 + 5e-7, "a grain crossed the wall: x = {x}");
    }
    // The first grain stopped at the wall (perfectly inelastic): it pushed on it.
    let fx = series.numbers("wall.target.fx");
    assert!(fx[1] > 0.0, "the wall was hit: {fx:?}");
}
