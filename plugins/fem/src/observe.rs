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
}

/// Column names, in the order `observe` writes them.
pub fn observable_names(tags: &[String], probes: usize) -> Vec<String> {
    let mut names = vec![
        "fluid.newton_iterations".to_owned(),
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
    values.extend([solver.last.iterations as f64, kinetic, max_speed].map(Observation::Number));
    let tags = solver.mesh.tags().len();
    let (mut flux, mut open_force) = (vec![0.0; tags], vec![Vec2::zeros(); tags]);
    for edge in &solver.conditions.edges {
        let [a, b] = edge.nodes;
        let mean = 0.5 * (fields.velocity[a] + fields.velocity[b]);
        flux[edge.tag] += mean.dot(&edge.normal_length);
        if let Some(pressure) = solver.conditions.open_pressure[edge.tag] {
            open_force[edge.tag] += pressure * edge.normal_length;
        }
    }
    for tag in 0..tags {
        let force = match solver.conditions.open_pressure[tag] {
            Some(_) => open_force[tag],
            None => solver.reaction_force(tag),
        };
        values.extend([flux[tag], force.x, force.y].map(Observation::Number));
    }
    for probe in probes {
        let tri = &solver.triangles[probe.triangle];
        let w = probe.weights;
        let u: Vec2 = (0..3).map(|a| w[a] * fields.velocity[tri.nodes[a]]).sum();
        let p: f64 = (0..3).map(|a| w[a] * fields.pressure[tri.nodes[a]]).sum();
        values.extend([u.x, u.y, p].map(Observation::Number));
    }
}
