//! Carrying the fluid over to a new mesh: interpolation of the nodal fields, a projection
//! that restores the discrete divergence the field had (`divergence`), and a solver on
//! the new mesh (its own pattern and symbolic LU).
//!
//! The projection's target is the old field's own weak divergence ∫ N_a ∇·u, carried
//! over as a density ([`carried_divergence`]), not zero: a PSPG-stabilised solution
//! satisfies its Galerkin continuity only up to the stabilisation's term
//! τ/ρ ∇N_a · (strong residual), which in a suspension (drag and pressure gradient
//! balanced per element, not pointwise) is a large part of the flow. Forcing the
//! Galerkin divergence to zero at each remesh took that part out of the flow every time
//! (a settling suspension lost 7 % of its momentum over ten remeshes onto the very same
//! mesh); carrying it over leaves a field on an unchanged mesh as it was, and the next
//! Newton solve restores the stabilised continuity on a changed one as it does after
//! any step.
//!
//! Remeshing replaces the solver between two accepted steps: the new solver has no saved
//! state (`FemSolver::save` again before a step that may be retried), and its reaction
//! forces are zero until its first step (observe before remeshing).
//!
//! Usage, without grains:
//! ```ignore
//! let mesh = GradedRectangle { .. }.mesh(&|x| field.size(x))?;
//! let conditions = boundary::resolve(&mesh, &specs, "fluid")?;
//! let (solver, report) = remesh::remesh(&old, mesh, conditions)?;
//! ```
//! With grains the same transfer holds: the grains' solid flux is not projected, it is
//! recomputed from the grains on the new mesh.

pub mod divergence;

use sablier_framework::Vec2;
use sablier_mesh::Mesh;

pub use divergence::{Continuity, ProjectionReport, project_divergence};

use crate::assembly::Fields;
use crate::boundary::Conditions;
use crate::element::P1Triangle;
use crate::projection::TriangleGrid;
use crate::solver::FemSolver;

/// Where each node of a new mesh lies on the old one: the old triangle's nodes and the
/// barycentric weights of the point in it. A node outside the old mesh (a curved boundary
/// whose polygon changed) takes the triangle it is least outside of, extrapolated
/// linearly, so that linear fields are carried over exactly everywhere.
#[derive(Clone, Debug)]
pub struct NodeMap {
    pub nodes: Vec<[usize; 3]>,
    pub weights: Vec<[f64; 3]>,
    /// New nodes that lay outside the old mesh.
    pub outside: usize,
}

impl NodeMap {
    /// Locates `points` on `old` through a [`TriangleGrid`] of it.
    pub fn new(old: &Mesh, points: &[Vec2]) -> NodeMap {
        let grid = TriangleGrid::new(old.nodes(), old.triangles());
        let mut map = NodeMap {
            nodes: Vec::with_capacity(points.len()),
            weights: Vec::with_capacity(points.len()),
            outside: 0,
        };
        let mut near = Vec::new();
        for &p in points {
            let t = match grid.locate(p) {
                Some(t) => t,
                None => {
                    map.outside += 1;
                    least_outside(&grid, p, &mut near)
                }
            };
            map.nodes.push(old.triangles()[t]);
            map.weights.push(barycentric(grid.corners(t), p));
        }
        map
    }

    /// A nodal scalar of the old mesh at the new nodes.
    pub fn scalar(&self, old: &[f64]) -> Vec<f64> {
        self.nodes
            .iter()
            .zip(&self.weights)
            .map(|(n, w)| (0..3).map(|a| w[a] * old[n[a]]).sum())
            .collect()
    }

    /// A nodal vector of the old mesh at the new nodes.
    pub fn vector(&self, old: &[Vec2]) -> Vec<Vec2> {
        self.nodes
            .iter()
            .zip(&self.weights)
            .map(|(n, w)| (0..3).map(|a| w[a] * old[n[a]]).sum())
            .collect()
    }

    /// Every field of `old` at the new nodes (velocity, pressure, porosity, force).
    pub fn fields(&self, old: &Fields) -> Fields {
        Fields {
            velocity: self.vector(&old.velocity),
            pressure: self.scalar(&old.pressure),
            porosity: self.scalar(&old.porosity),
            force: self.vector(&old.force),
        }
    }
}

/// Barycentric coordinates of `p` in the triangle `[a, b, c]` (any sign outside it).
fn barycentric([a, b, c]: [Vec2; 3], p: Vec2) -> [f64; 3] {
    let twice = (b - a).perp(&(c - a));
    let wb = (p - a).perp(&(c - a)) / twice;
    let wc = (b - a).perp(&(p - a)) / twice;
    [1.0 - wb - wc, wb, wc]
}

/// The triangle whose most negative barycentric coordinate at `p` is largest, among
/// those whose boxes meet boxes around `p` of growing size.
fn least_outside(grid: &TriangleGrid, p: Vec2, near: &mut Vec<usize>) -> usize {
    let mut reach = 1e-9 * (1.0 + p.norm());
    loop {
        grid.triangles_overlapping_box(p.add_scalar(-reach), p.add_scalar(reach), near);
        let best = near.iter().copied().max_by(|&s, &t| {
            let worst = |t: usize| {
                barycentric(grid.corners(t), p)
                    .into_iter()
                    .fold(1.0, f64::min)
            };
            worst(s).total_cmp(&worst(t))
        });
        if let Some(t) = best {
            return t;
        }
        reach *= 4.0;
    }
}

/// The old mesh's weak divergence b_a = ∫ N_a ∇·u of `velocity`, as a density b_a / V_a
/// (V_a = Σ |T| / 3, the lumped volume) interpolated by `map` to the nodes of `new`,
/// times their lumped volumes: the projection's source ([`Continuity::source`]).
pub fn carried_divergence(old: &Mesh, velocity: &[Vec2], map: &NodeMap, new: &Mesh) -> Vec<f64> {
    let density: Vec<f64> = weak_divergence(old, velocity)
        .iter()
        .zip(&lumped_volumes(old))
        .map(|(b, v)| b / v)
        .collect();
    map.scalar(&density)
        .iter()
        .zip(&lumped_volumes(new))
        .map(|(d, v)| d * v)
        .collect()
}

/// ∫ N_a ∇·u per node (P1: ∇·u is constant on each triangle, ∫_T N_a = |T| / 3).
fn weak_divergence(mesh: &Mesh, velocity: &[Vec2]) -> Vec<f64> {
    let mut divergence = vec![0.0; mesh.nodes().len()];
    for &nodes in mesh.triangles() {
        let tri = P1Triangle::new(mesh.nodes(), nodes);
        let div: f64 = (0..3).map(|b| tri.grad[b].dot(&velocity[nodes[b]])).sum();
        for a in nodes {
            divergence[a] += tri.area / 3.0 * div;
        }
    }
    divergence
}

/// The lumped volumes V_a = Σ |T| / 3 over the triangles holding node a.
fn lumped_volumes(mesh: &Mesh) -> Vec<f64> {
    let mut volume = vec![0.0; mesh.nodes().len()];
    for &nodes in mesh.triangles() {
        let area = P1Triangle::new(mesh.nodes(), nodes).area;
        for a in nodes {
            volume[a] += area / 3.0;
        }
    }
    volume
}

/// What a remeshing did; the tests check it.
#[derive(Clone, Copy, Debug)]
#[cfg_attr(not(test), allow(dead_code))]
pub struct RemeshReport {
    pub projection: ProjectionReport,
}

impl FemSolver {
    /// A solver on `mesh` with the same constants and Newton and linear settings, at
    /// `fields` (nodal on `mesh`): a new pattern, a new symbolic LU.
    pub fn on_new_mesh(
        &self,
        mesh: Mesh,
        conditions: Conditions,
        fields: Fields,
    ) -> Result<FemSolver, String> {
        let (constants, newton, linear) = (self.constants, self.newton, self.linear.settings);
        let mut solver =
            FemSolver::with_linear(mesh, conditions, constants, newton, fields, linear)?;
        solver.lu_threads = self.lu_threads;
        Ok(solver)
    }
}

/// The fluid carried over to `mesh`: interpolated, then projected onto the old field's
/// weak divergence carried over as a density (PSPG leaves a Galerkin divergence that a
/// projection onto zero would take out of the flow).
pub fn transfer(
    old: &FemSolver,
    mesh: &Mesh,
    conditions: &Conditions,
) -> Result<(Fields, RemeshReport), String> {
    let map = NodeMap::new(&old.mesh, mesh.nodes());
    let mut fields = map.fields(&old.fields);
    let source = carried_divergence(&old.mesh, &old.fields.velocity, &map, mesh);
    let continuity = Continuity {
        grains: None,
        source: Some(&source),
    };
    let projection = project_divergence(mesh, conditions, &mut fields, &continuity)?;
    Ok((fields, RemeshReport { projection }))
}

/// The whole transfer and the solver on `mesh` (for a fluid without grains).
#[cfg(test)]
pub fn remesh(
    old: &FemSolver,
    mesh: Mesh,
    conditions: Conditions,
) -> Result<(FemSolver, RemeshReport), String> {
    let (fields, report) = transfer(old, &mesh, &conditions)?;
    Ok((old.on_new_mesh(mesh, conditions, fields)?, report))
}
