//! What the fluid writes to `series.csv`: flux and force per tagged boundary, probes.

use sablier_framework::{Observation, Vec2};

use crate::FemSolver;
use crate::element::P1Triangle;

/// A point where the fields are sampled: its triangle and barycentric coordinates.
#[derive(Clone, Copy, Debug)]
pub struct Probe {
    pub triangle: usize,
    pub weights: [f64; 3],
}

impl Probe {
    /// The triangle holding `point` (within round-off), if any.
    pub fn locate(triangles: &[P1Triangle], nodes: &[Vec2], point: Vec2) -> Option<Probe> {
        triangles.iter().enumerate().find_map(|(t, tri)| {
            let weights = tri.barycentric(nodes, point);
            weights.iter().all(|&w| w >= -1e-12).then_some(Probe {
                triangle: t,
                weights,
            })
        })
    }

    /// Velocity and pressure at the probe.
    pub fn sample(&self, solver: &FemSolver) -> (Vec2, f64) {
        let (nodes, w) = (solver.triangles[self.triangle].nodes, self.weights);
        let u = (0..3)
            .map(|a| w[a] * solver.fields.velocity[nodes[a]])
            .sum();
        let p = (0..3)
            .map(|a| w[a] * solver.fields.pressure[nodes[a]])
            .sum();
        (u, p)
    }
}

/// Column names, in the order `observe` writes them.
pub fn observable_names(tags: &[String], probes: usize) -> Vec<String> {
    let mut names = vec![
        "fluid.newton_iterations".to_owned(),
        "fluid.factorisations".to_owned(),
        "fluid.krylov_iterations".to_owned(),
        "fluid.kinetic_energy".to_owned(),
        "fluid.max_speed".to_owned(),
    ];
    for tag in tags {
        for what in ["flux", "fx", "fy"] {
            names.push(format!("fluid.{tag}.{what}"));
        }
    }
    for k in 0..probes {
        for what in ["ux", "uy", "p"] {
            names.push(format!("fluid.probe.{k}.{what}"));
        }
    }
    names
}

pub fn observe(solver: &FemSolver, probes: &[Probe], values: &mut Vec<Observation>) {
    let fields = &solver.fields;
    let kinetic: f64 = solver
        .triangles
        .iter()
        .map(|tri| {
            // ∫ |u|² over a P1 triangle: (area / 6) (Σ|u_a|² + Σ_{a<b} u_a·u_b).
            let u = tri.nodes.map(|n| fields.velocity[n]);
            let squares: f64 = u.iter().map(|v| v.norm_squared()).sum();
            let cross = u[0].dot(&u[1]) + u[1].dot(&u[2]) + u[0].dot(&u[2]);
            tri.area / 6.0 * (squares + cross)
        })
        .sum::<f64>()
        * 0.5
        * solver.constants.density;
    let max_speed = fields.velocity.iter().map(|u| u.norm()).fold(0.0, f64::max);
    let last = &solver.last;
    values.extend(
        [
            last.iterations as f64,
            last.factorisations as f64,
            last.krylov_iterations as f64,
            kinetic,
            max_speed,
        ]
        .map(Observation::Number),
    );
    let (flux, force) = (solver.boundary_fluxes(), boundary_forces(solver));
    for (flux, force) in flux.iter().zip(&force) {
        values.extend([*flux, force.x, force.y].map(Observation::Number));
    }
    for probe in probes {
        let (u, p) = probe.sample(solver);
        values.extend([u.x, u.y, p].map(Observation::Number));
    }
}

/// The fluid's force on each tagged boundary (N per unit depth), from the reactions of
/// the last assembly (`FemSolver::refresh_reactions`). Open boundaries own no node (so
/// have no reaction): their force is p n.
pub fn boundary_forces(solver: &FemSolver) -> Vec<Vec2> {
    let mut force = solver.reaction_forces();
    for edge in &solver.conditions.edges {
        if let Some(pressure) = solver.conditions.open_pressure[edge.tag] {
            force[edge.tag] += pressure * edge.normal_length;
        }
    }
    force
}
