//! The fluid side of the grain coupling: a changing porosity displaces fluid
//! (∂φ/∂t + ∇·u = 0) and a force density of the grains is carried by the pressure.

use std::collections::BTreeMap;

use crate::assembly::Fields;
use crate::boundary::resolve;
use crate::params::BoundarySpec;
use crate::{FemSolver, FluidConstants, NewtonSettings};
use sablier_framework::Vec2;
use sablier_mesh::rectangle::Rectangle;

/// A unit box, walls on three sides and `top` as given.
fn box_solver(top: BoundarySpec) -> FemSolver {
    let mesh = Rectangle::uniform(Vec2::zeros(), Vec2::new(1.0, 1.0), [12, 12])
        .mesh()
        .unwrap();
    let mut specs = BTreeMap::new();
    for side in ["bottom", "left", "right"] {
        specs.insert(side.to_owned(), BoundarySpec::Wall {});
    }
    specs.insert("top".to_owned(), top);
    let conditions = resolve(&mesh, &specs, "fluid").unwrap();
    let fields = Fields::at_rest(mesh.nodes().len());
    let constants = FluidConstants {
        density: 1000.0,
        viscosity: 1e-3,
        gravity: Vec2::zeros(),
        bed_grain_diameter: None,
    };
    FemSolver::new(
        mesh,
        conditions,
        constants,
        NewtonSettings::default(),
        fields,
    )
    .unwrap()
}

fn outflow(solver: &FemSolver) -> f64 {
    solver.boundary_fluxes()[solver.mesh.tag_index("top").unwrap()]
}

/// Grains filling 10 % of a closed box in one step push out through the open top the
/// volume they take: ∫ u·n = −∫ ∂φ/∂t = 0.1 / dt, exactly (global mass balance; PSPG
/// and LSIC terms sum to zero over the domain).
#[test]
fn porosity_change_displaces_its_volume() {
    let mut solver = box_solver(BoundarySpec::Pressure { value: 0.0 });
    let dt = 0.01;
    solver.fields.porosity.fill(0.9);
    solver.step(dt).unwrap();
    let flux = outflow(&solver);
    assert!(
        (flux - 0.1 / dt).abs() < 1e-9 * (0.1 / dt),
        "outflow {flux}, expected {}",
        0.1 / dt
    );
    // Next step, porosity steady: nothing flows.
    solver.step(dt).unwrap();
    assert!(
        outflow(&solver).abs() < 1e-9,
        "outflow {} with φ steady",
        outflow(&solver)
    );
}

/// A uniform force density f of the grains on the fluid in a closed box is carried by a
/// pressure gradient ∇p = f with the fluid at rest (f linear: P1 is exact).
#[test]
fn grain_force_density_is_carried_by_the_pressure() {
    let mut solver = box_solver(BoundarySpec::Wall {});
    let f = Vec2::new(3.0, -7.0);
    solver.fields.force.fill(f);
    for _ in 0..3 {
        solver.step(0.1).unwrap();
    }
    let speed = solver
        .fields
        .velocity
        .iter()
        .map(|u| u.norm())
        .fold(0.0, f64::max);
    assert!(speed < 1e-10, "the fluid moves: {speed:e} m/s");
    let pin = solver.conditions.pressure_pin.unwrap();
    let x0 = solver.mesh.nodes()[pin];
    for (x, p) in solver.mesh.nodes().iter().zip(&solver.fields.pressure) {
        let expected = f.dot(&(x - x0));
        assert!(
            (p - expected).abs() < 1e-9,
            "p {p} at {x:?}, expected {expected}"
        );
    }
}
