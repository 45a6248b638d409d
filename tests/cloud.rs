//! MigFlow's falling cloud (`cases/cloud.toml`) against MigFlow 1.4's own run of the same
//! case (`docs/data/migflow_cloud.csv`): its fall distance stays within 10 % of MigFlow's
//! at 2, 4, 6, 8 and 10 s, and its width (2σ_x) within 10 % over the first 6 s
//! (docs/validation.md gives the whole run: the fall drifts to −9.1 % at 10 s, the width
//! to −9.6 %). The whole 10 s is the longest test of the suite, about two minutes.

mod common;

/// MigFlow's (fall distance, 2σ_x) at whole seconds, from its CSV.
fn migflow() -> Vec<(f64, f64, f64)> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/data/migflow_cloud.csv");
    let text = std::fs::read_to_string(path).expect("the MigFlow reference");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (t, fall, std_x) = (column("t_s"), column("fall_distance_m"), column("std_x_m"));
    lines
        .map(|line| {
            let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
            (v[t], v[fall], 2.0 * v[std_x])
        })
        .collect()
}

#[test]
fn the_cloud_falls_and_widens_as_migflows() {
    let sets = ["case.output_every=1", "case.vtk=false"];
    let (summary, series, _) = common::run(&common::case("cloud.toml"), &sets, "cloud");
    assert_eq!(summary.grains_lost, 0);
    let reference = migflow();
    for time in [2.0, 4.0, 6.0, 8.0, 10.0] {
        let (_, fall, width) = *reference
            .iter()
            .find(|r| (r.0 - time).abs() < 1e-9)
            .unwrap();
        let (ours_fall, ours_width) = (
            series.at("cloud.fall", time),
            series.at("cloud.width", time),
        );
        assert!(
            (ours_fall / fall - 1.0).abs() < 0.1,
            "fall at {time} s: {ours_fall:.4} m against MigFlow's {fall:.4} m"
        );
        assert!(
            time > 6.0 || (ours_width / width - 1.0).abs() < 0.1,
            "width at {time} s: {ours_width:.5} m against MigFlow's {width:.5} m"
        );
    }
}
