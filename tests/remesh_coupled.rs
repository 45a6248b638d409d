//! A mesh that follows the grains (`[fluid.remesh]`, the default quadtree mesher) in the
//! settling suspension of `cases/hindered_box.toml`: remeshed every 10 steps, fine within
//! 4 mm (8 d) of the grains, its grains' momentum stays within 1e-3 of the same run on
//! the fixed fine mesh (the quadtree at its finest level everywhere) at every output of
//! the second half of the run (measured: 1.6e-4 at worst; the fluid's, 1.9e-3). With a
//! band of 2 mm the grains differ by up to 4e-3, the coarse cells' own discretisation
//! error: the same mesh made once and not followed is 1.3 % off. The transfer carries
//! the field's own divergence over (`sablier_fem::remesh`): projecting onto a zero
//! Galerkin divergence instead lost 7 % of the momentum over ten remeshes onto the very
//! same mesh.

mod common;

/// The grains' and the fluid's vertical momentum at each output of a run remeshed every
/// `every` steps, fine within `band` of the grains.
fn momenta(every: usize, band: f64) -> Vec<(f64, f64)> {
    let every = format!("fluid.remesh.every={every}");
    let band = format!("fluid.remesh.band={band}");
    let sets = [
        every.as_str(),
        band.as_str(),
        "fluid.remesh.fine=2e-3",
        "fluid.remesh.coarse=4e-3",
    ];
    let label = format!("remesh-{every}-{band}");
    let (summary, series, _) = common::run(&common::case("hindered_box.toml"), &sets, &label);
    assert_eq!(summary.status, "completed", "{label}");
    assert_eq!(summary.grains_lost, 0, "{label}");
    assert_eq!(summary.solver.fluid_steps, 100, "{label}");
    let grains = series.numbers("fluid.grain_momentum.y");
    let fluid = series.numbers("fluid.momentum.y");
    grains.into_iter().zip(fluid).collect()
}

#[test]
fn a_remeshed_suspension_settles_as_on_the_fixed_fine_mesh() {
    let fixed_fine = momenta(1000, 1.0);
    let remeshed = momenta(10, 4e-3);
    assert_eq!(fixed_fine.len(), remeshed.len());
    let half = remeshed.len() / 2;
    for (k, (a, b)) in remeshed.iter().zip(&fixed_fine).enumerate().skip(half) {
        assert!(b.0 < 0.0, "the grains settle");
        let grains = (a.0 / b.0 - 1.0).abs();
        let fluid = (a.1 / b.1 - 1.0).abs();
        eprintln!("output {k}: grains {grains:.2e}, fluid {fluid:.2e}");
        assert!(
            grains < 1e-3,
            "output {k}: remeshing changed the grains' momentum by {grains:.2e}"
        );
    }
}

#[test]
fn remeshing_is_refused_without_grains() {
    let cavity = common::case("cavity.toml");
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_sablier"))
        .args(["check", cavity.to_str().unwrap()])
        .args([
            "--set",
            "fluid.remesh.fine=1e-2",
            "--set",
            "fluid.remesh.coarse=5e-2",
        ])
        .args(["--set", "fluid.remesh.band=1e-2"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("fluid.remesh") && stderr.contains("needs grains"),
        "{stderr}"
    );
}
