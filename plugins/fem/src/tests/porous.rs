//! A uniform fixed bed with Ergun drag gives Ergun's pressure drop (ORACLES.md §5),
//! within 1 %.

use super::common;

use crate::kernel::ergun_resistance;
use sablier_framework::Vec2;

#[test]
fn pressure_drop_across_the_bed_is_ergun() {
    let table = common::fluid_table("porous_channel.toml", |_| {});
    let mut fluid = common::build(&table, Vec2::zeros());
    for _ in 0..10 {
        fluid.solver.step(1.0).expect("a converged step");
    }
    let solver = &fluid.solver;
    let (porosity, diameter, density, viscosity, speed, length) =
        (0.4, 1e-3, 1000.0, 1e-3, 0.01, 1.0);
    let (k0, k1) = ergun_resistance(porosity, diameter, density, viscosity);
    let ergun = (k0 + k1 * speed) * speed * length;
    // Mean pressure over the inflow boundary (the outflow is at 0).
    let inlet = solver.mesh.tag_index("left").unwrap();
    let nodes: std::collections::BTreeSet<usize> = solver
        .mesh
        .boundary()
        .iter()
        .filter(|e| e.tag == inlet)
        .flat_map(|e| e.nodes)
        .collect();
    let drop = nodes
        .iter()
        .map(|&n| solver.fields.pressure[n])
        .sum::<f64>()
        / nodes.len() as f64;
    eprintln!(
        "Δp = {drop:.3} Pa, Ergun {ergun:.3} Pa, ratio {:.5}",
        drop / ergun
    );
    assert!(
        (drop / ergun - 1.0).abs() < 0.01,
        "Δp {drop} vs Ergun {ergun}"
    );
    // Mass is conserved exactly: what enters leaves.
    let fluxes = solver.boundary_fluxes();
    let flux = |tag: &str| fluxes[solver.mesh.tag_index(tag).unwrap()];
    let (inflow, outflow) = (flux("left"), flux("right"));
    assert!(
        (inflow + speed).abs() < 1e-12 && (outflow - speed).abs() < 1e-9 * speed,
        "fluxes {inflow} {outflow}"
    );
    // The superficial velocity is uniform inside the bed. Over the one element where φ
    // jumps from 1 to 0.4 the P1 residual cannot vanish pointwise and PSPG leaves a
    // velocity wiggle of order U that dies out within a few elements (README: a
    // porosity jump should span several elements).
    let core = solver
        .mesh
        .nodes()
        .iter()
        .zip(&solver.fields.velocity)
        .filter(|(x, _)| (1.7..=2.3).contains(&x.x))
        .map(|(_, u)| (u - Vec2::new(speed, 0.0)).norm())
        .fold(0.0, f64::max);
    assert!(
        core < 0.01 * speed,
        "velocity in the bed off by {core:e} m/s"
    );
}
