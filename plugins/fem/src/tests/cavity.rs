//! Lid-driven cavity against Ghia, Ghia & Shin (J. Comput. Phys. 48, 1982), tables I
//! and II (ORACLES.md §6): |u − u_Ghia| ≤ 0.02 × lid speed at every tabulated point of
//! both centre lines, at Re = 100 and Re = 1000, from steady states reached by implicit
//! Euler with dt = 0.1.

use super::common;

use crate::plugin::FemFluid;
use sablier_framework::Vec2;

const Y: [f64; 17] = [
    0.0, 0.0547, 0.0625, 0.0703, 0.1016, 0.1719, 0.2813, 0.4531, 0.5, 0.6172, 0.7344, 0.8516,
    0.9531, 0.9609, 0.9688, 0.9766, 1.0,
];
const X: [f64; 17] = [
    0.0, 0.0625, 0.0703, 0.0781, 0.0938, 0.1563, 0.2266, 0.2344, 0.5, 0.8047, 0.8594, 0.9063,
    0.9453, 0.9531, 0.9609, 0.9688, 1.0,
];
const U_100: [f64; 17] = [
    0.0, -0.03717, -0.04192, -0.04775, -0.06434, -0.10150, -0.15662, -0.21090, -0.20581, -0.13641,
    0.00332, 0.23151, 0.68717, 0.73722, 0.78871, 0.84123, 1.0,
];
const V_100: [f64; 17] = [
    0.0, 0.09233, 0.10091, 0.10890, 0.12317, 0.16077, 0.17507, 0.17527, 0.05454, -0.24533,
    -0.22445, -0.16914, -0.10313, -0.08864, -0.07391, -0.05906, 0.0,
];
const U_1000: [f64; 17] = [
    0.0, -0.18109, -0.20196, -0.22220, -0.29730, -0.38289, -0.27805, -0.10648, -0.06080, 0.05702,
    0.18719, 0.33304, 0.46604, 0.51117, 0.57492, 0.65928, 1.0,
];
const V_1000: [f64; 17] = [
    0.0, 0.27485, 0.29012, 0.30353, 0.32627, 0.37095, 0.33075, 0.32235, 0.02526, -0.31966,
    -0.42665, -0.51500, -0.39188, -0.33714, -0.27669, -0.21388, 0.0,
];

fn velocity_at(fluid: &FemFluid, point: Vec2) -> Vec2 {
    let solver = &fluid.solver;
    crate::observe::Probe::locate(&solver.triangles, solver.mesh.nodes(), point)
        .expect("inside the cavity")
        .sample(solver)
        .0
}

/// Steps with dt = 0.1 until the largest velocity change of a step is below 1e-6
/// (the changes fall by about 0.7 % a step at Re = 1000, so what is left to steady is
/// under 2e-4, far below the 0.02 of the comparison); returns the change of every step.
fn steady(fluid: &mut FemFluid, max_steps: usize) -> Vec<f64> {
    let mut changes = Vec::new();
    for _ in 0..max_steps {
        let before = fluid.solver.fields.velocity.clone();
        fluid.solver.step(0.1).expect("a converged step");
        let change = before
            .iter()
            .zip(&fluid.solver.fields.velocity)
            .map(|(a, b)| (a - b).abs().max())
            .fold(0.0, f64::max);
        changes.push(change);
        if change < 1e-6 {
            break;
        }
    }
    changes
}

fn deviation(fluid: &FemFluid, u_ref: &[f64; 17], v_ref: &[f64; 17]) -> f64 {
    let mut worst: f64 = 0.0;
    for k in 0..17 {
        let u = velocity_at(fluid, Vec2::new(0.5, Y[k])).x;
        let v = velocity_at(fluid, Vec2::new(X[k], 0.5)).y;
        eprintln!(
            "y {:.4}: u {u:+.5} ghia {:+.5} | x {:.4}: v {v:+.5} ghia {:+.5}",
            Y[k], u_ref[k], X[k], v_ref[k]
        );
        worst = worst.max((u - u_ref[k]).abs()).max((v - v_ref[k]).abs());
    }
    worst
}

fn cavity(viscosity: f64, cells: i64, newton_iterations: i64) -> FemFluid {
    let table = common::fluid_table("cavity.toml", |fluid| {
        fluid.insert("viscosity".into(), viscosity.into());
        fluid.insert("newton_iterations".into(), newton_iterations.into());
        let mesh = common::mesh_table(fluid);
        mesh.insert(
            "cells".into(),
            toml::Value::Array(vec![cells.into(), cells.into()]),
        );
    });
    common::build(&table, Vec2::zeros())
}

#[test]
fn re_100_matches_ghia() {
    let mut fluid = cavity(1e-2, 64, 10);
    let changes = steady(&mut fluid, 400);
    assert!(
        *changes.last().unwrap() < 1e-6,
        "not steady after {} steps",
        changes.len()
    );
    let worst = deviation(&fluid, &U_100, &V_100);
    eprintln!(
        "Re 100: {} steps, worst deviation {worst:.4}",
        changes.len()
    );
    assert!(
        worst <= 0.02,
        "largest deviation from Ghia {worst:.4} > 0.02"
    );
}

/// One Newton step per time step (the case option): the steady state is the same, and
/// the approach to it must be monotone. After the start-up transient (the first quarter
/// of the steps) the change per step never grows: an implicit step that overshoots or
/// rings would.
#[test]
fn re_1000_matches_ghia_and_settles_without_oscillation() {
    let mut fluid = cavity(1e-3, 64, 1);
    let changes = steady(&mut fluid, 1500);
    let n = changes.len();
    assert!(changes[n - 1] < 1e-6, "not steady after {n} steps");
    let growing = (n / 4 + 1..n)
        .filter(|&k| changes[k] > changes[k - 1])
        .count();
    eprintln!(
        "Re 1000: {n} steps, {growing} growing changes after step {}",
        n / 4
    );
    assert_eq!(
        growing, 0,
        "the change per step grew {growing} times: oscillation"
    );
    let worst = deviation(&fluid, &U_1000, &V_1000);
    eprintln!("Re 1000: worst deviation {worst:.4}");
    assert!(
        worst <= 0.02,
        "largest deviation from Ghia {worst:.4} > 0.02"
    );
}
