//! Plane Poiseuille flow (ORACLES.md §6): the L2 error of the velocity falls at second
//! order under refinement, and the wall shear matches μ du/dy.

use super::common;

use crate::element::QUADRATURE;
use crate::plugin::FemFluid;
use sablier_framework::Vec2;

fn exact(x: Vec2) -> Vec2 {
    Vec2::new(4.0 * x.y * (1.0 - x.y), 0.0)
}

fn solved(cells: [i64; 2]) -> FemFluid {
    let table = common::fluid_table("poiseuille.toml", |fluid| {
        let mesh = common::mesh_table(fluid);
        mesh.insert(
            "cells".into(),
            toml::Value::Array(cells.map(Into::into).to_vec()),
        );
    });
    let mut fluid = common::build(&table, Vec2::zeros());
    for _ in 0..3 {
        fluid.solver.step(1.0).expect("a converged step");
    }
    fluid
}

fn l2_error(fluid: &FemFluid) -> f64 {
    let solver = &fluid.solver;
    let mut squared = 0.0;
    for tri in &solver.triangles {
        for q in QUADRATURE {
            let at = |v: &[Vec2]| (0..3).map(|a| q[a] * v[tri.nodes[a]]).sum::<Vec2>();
            let (u, x) = (at(&solver.fields.velocity), at(solver.mesh.nodes()));
            squared += tri.area / 3.0 * (u - exact(x)).norm_squared();
        }
    }
    squared.sqrt()
}

#[test]
fn velocity_converges_at_second_order() {
    let meshes = [[16, 8], [32, 16], [64, 32]];
    let errors: Vec<f64> = meshes.iter().map(|&c| l2_error(&solved(c))).collect();
    // Least-squares slope of log error against log h over the three meshes.
    let logs: Vec<(f64, f64)> = meshes
        .iter()
        .zip(&errors)
        .map(|(c, e)| ((1.0 / c[1] as f64).ln(), e.ln()))
        .collect();
    let (mx, my) = (
        logs.iter().map(|l| l.0).sum::<f64>() / 3.0,
        logs.iter().map(|l| l.1).sum::<f64>() / 3.0,
    );
    let slope = logs.iter().map(|l| (l.0 - mx) * (l.1 - my)).sum::<f64>()
        / logs.iter().map(|l| (l.0 - mx).powi(2)).sum::<f64>();
    eprintln!("L2 errors {errors:?}, slope {slope:.3}");
    assert!(
        slope >= 1.8,
        "L2 slope {slope:.3} < 1.8 (errors {errors:?})"
    );
}

/// The fluid drags each wall downstream with μ du/dy |wall × L = 1 × 4 × 2 = 8 N/m,
/// from the consistent reaction forces. A corner node belongs to the wall but also
/// carries half an edge of the inflow and outflow traction (p h / 2 at each end, about
/// 2 × 8 × h / 2 in all), so the force converges at first order in h: the error must
/// halve with h and be under 4 % on the finer mesh. A sign error, or the stabilisation
/// terms left out of the reactions, fails this.
#[test]
fn wall_shear_is_mu_du_dy() {
    let error = |cells: [i64; 2]| {
        let fluid = solved(cells);
        let solver = &fluid.solver;
        ["bottom", "top"]
            .map(|tag| solver.reaction_forces()[solver.mesh.tag_index(tag).unwrap()])
            .iter()
            .map(|f| (f.x - 8.0).abs().max(f.y.abs()))
            .fold(0.0, f64::max)
    };
    let (coarse, fine) = (error([32, 16]), error([64, 32]));
    eprintln!("wall force errors {coarse:.4} (h = 1/16), {fine:.4} (h = 1/32)");
    assert!(fine < 0.04 * 8.0, "wall force off by {fine}");
    assert!(
        coarse / fine > 1.8,
        "first order expected: {coarse} then {fine}"
    );
}
