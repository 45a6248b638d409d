//! Assembly of the Newton system J δ = −R, in parallel over the colours of the
//! triangles, with the boundary conditions applied row by row.

use rayon::prelude::*;
use sablier_framework::Vec2;

use crate::boundary::{Conditions, VelocityCondition};
use crate::coupling::ElementCoupling;
use crate::element::P1Triangle;
use crate::kernel::{
    ElementMatrix, ElementState, Stabilisation, StepConstants, element_residual, element_system,
};
use crate::pattern::Pattern;

/// Nodal fields of the fluid.
#[derive(Clone, Debug, Default)]
pub struct Fields {
    pub velocity: Vec<Vec2>,
    pub pressure: Vec<f64>,
    pub porosity: Vec<f64>,
    /// Force density of the grains on the fluid (N/m³).
    pub force: Vec<Vec2>,
}

impl Fields {
    /// `nodes` nodes of clear fluid at rest: zero velocity and pressure, porosity 1, no
    /// grain force.
    pub fn at_rest(nodes: usize) -> Fields {
        Fields {
            velocity: vec![Vec2::zeros(); nodes],
            pressure: vec![0.0; nodes],
            porosity: vec![1.0; nodes],
            force: vec![Vec2::zeros(); nodes],
        }
    }
}

/// The fields at the start of the step.
pub struct Previous<'a> {
    pub velocity: &'a [Vec2],
    pub porosity: &'a [f64],
}

/// What one assembly fills.
pub struct System {
    pub residual: Vec<f64>,
    /// Momentum residual of each constrained node before its rows are replaced:
    /// Σ_i ∫_Γ (σ n) N_i, the traction the boundary exerts on the fluid.
    pub reaction: Vec<Vec2>,
    /// Per triangle, held between refreshes.
    pub stabilisation: Vec<Stabilisation>,
}

impl System {
    pub fn new(pattern: &Pattern) -> Self {
        let nodes = pattern.self_rank.len();
        System {
            residual: vec![0.0; 3 * nodes],
            reaction: vec![Vec2::zeros(); nodes],
            stabilisation: vec![
                Stabilisation {
                    tau: 0.0,
                    tau_c: 0.0,
                    advecting: [Vec2::zeros(); 3],
                };
                pattern.rank.len()
            ],
        }
    }
}

/// Shared output buffers written by triangles of one colour, which share no node and
/// so never write the same entry.
struct Scatter {
    values: *mut f64,
    residual: *mut f64,
    reaction: *mut Vec2,
    stabilisation: *mut Stabilisation,
}

// SAFETY: within a colour every triangle writes only entries of its own nodes' rows
// and columns, and no two triangles of a colour share a node (`Pattern::colours`).
unsafe impl Sync for Scatter {}

/// What one Newton iteration assembles from.
pub struct Iterate<'a> {
    pub fields: &'a Fields,
    pub previous: Previous<'a>,
    pub constants: &'a StepConstants,
    pub conditions: &'a Conditions,
    /// Recompute τ from `fields` (else hold the last τ).
    pub refresh_stabilisation: bool,
    /// The grains' terms per triangle, when grains are coupled.
    pub grains: Option<&'a [ElementCoupling]>,
    /// Assemble the Jacobian too (else the matrix values are left as they are).
    pub jacobian: bool,
}

/// Fills `values` (the matrix, in the pattern's order) and `system`.
pub fn assemble(
    pattern: &Pattern,
    triangles: &[P1Triangle],
    iterate: &Iterate<'_>,
    values: &mut [f64],
    system: &mut System,
) {
    let Iterate {
        fields,
        previous,
        constants,
        conditions,
        refresh_stabilisation,
        grains,
        jacobian: with_jacobian,
    } = iterate;
    if *with_jacobian {
        values.fill(0.0);
    }
    system.residual.fill(0.0);
    system.reaction.fill(Vec2::zeros());
    let scatter = Scatter {
        values: values.as_mut_ptr(),
        residual: system.residual.as_mut_ptr(),
        reaction: system.reaction.as_mut_ptr(),
        stabilisation: system.stabilisation.as_mut_ptr(),
    };
    for group in &pattern.colours {
        group.par_iter().for_each(|&t| {
            let tri = &triangles[t];
            let state = element_state(tri, fields, previous);
            // SAFETY: see `Scatter`; each triangle owns its own slot.
            let stab = unsafe { &mut *scatter.stabilisation.add(t) };
            let coupled = grains.map(|g| &g[t]);
            if *refresh_stabilisation {
                *stab = Stabilisation::new(tri, &state, constants, coupled);
            }
            let mut residual = [0.0; 9];
            let mut jacobian: ElementMatrix = [[0.0; 9]; 9];
            if *with_jacobian {
                element_system(
                    tri,
                    &state,
                    constants,
                    stab,
                    coupled,
                    &mut residual,
                    &mut jacobian,
                );
            } else {
                element_residual(tri, &state, constants, stab, coupled, &mut residual);
            }
            constrain_rows(tri, conditions, &scatter, &mut residual, &mut jacobian);
            // SAFETY: see `Scatter`.
            unsafe {
                scatter_element(
                    pattern,
                    t,
                    tri,
                    &scatter,
                    &residual,
                    &jacobian,
                    *with_jacobian,
                )
            };
        });
    }
    open_boundary_traction(conditions, system);
    constraint_equations(pattern, fields, conditions, values, system, *with_jacobian);
}

/// Traction −p₀ n on open boundaries: the weak form gains ∫_Γ p₀ n·v, exact for P1 as
/// p₀ n L / 2 per edge node. Only rows that keep their momentum equation take it.
fn open_boundary_traction(conditions: &Conditions, system: &mut System) {
    for edge in &conditions.edges {
        let Some(pressure) = conditions.open_pressure[edge.tag] else {
            continue;
        };
        for node in edge.nodes {
            if conditions.velocity[node] == VelocityCondition::Free {
                for c in 0..2 {
                    system.residual[3 * node + c] += 0.5 * pressure * edge.normal_length[c];
                }
            }
        }
    }
}

fn element_state(tri: &P1Triangle, fields: &Fields, previous: &Previous<'_>) -> ElementState {
    let n = tri.nodes;
    ElementState {
        velocity: n.map(|a| fields.velocity[a]),
        velocity_old: n.map(|a| previous.velocity[a]),
        pressure: n.map(|a| fields.pressure[a]),
        porosity: n.map(|a| fields.porosity[a]),
        porosity_old: n.map(|a| previous.porosity[a]),
        force: n.map(|a| fields.force[a]),
    }
}

/// The row of a slip node that carries n·u = 0: the component along which n is larger.
pub fn slip_constraint_row(normal: Vec2) -> usize {
    usize::from(normal.x.abs() < normal.y.abs())
}

/// Records reactions, then replaces the momentum rows of constrained nodes: zero for a
/// fixed velocity, the tangential projection for slip; zeroes the pinned pressure row.
fn constrain_rows(
    tri: &P1Triangle,
    conditions: &Conditions,
    scatter: &Scatter,
    residual: &mut [f64; 9],
    jacobian: &mut ElementMatrix,
) {
    for (a, &node) in tri.nodes.iter().enumerate() {
        let (rx, ry) = (3 * a, 3 * a + 1);
        if conditions.owner[node].is_some() {
            // SAFETY: see `Scatter`.
            unsafe { *scatter.reaction.add(node) += Vec2::new(residual[rx], residual[ry]) };
        }
        match conditions.velocity[node] {
            VelocityCondition::Free => {}
            VelocityCondition::Fixed(_) => {
                residual[rx] = 0.0;
                residual[ry] = 0.0;
                jacobian[rx] = [0.0; 9];
                jacobian[ry] = [0.0; 9];
            }
            VelocityCondition::Slip(n) => {
                let t = Vec2::new(-n.y, n.x);
                let c = slip_constraint_row(n);
                let (row_c, row_t) = (3 * a + c, 3 * a + 1 - c);
                let tangential_r = t.x * residual[rx] + t.y * residual[ry];
                let tangential_j: [f64; 9] =
                    std::array::from_fn(|k| t.x * jacobian[rx][k] + t.y * jacobian[ry][k]);
                residual[row_t] = tangential_r;
                jacobian[row_t] = tangential_j;
                residual[row_c] = 0.0;
                jacobian[row_c] = [0.0; 9];
            }
        }
        if conditions.pressure_pin == Some(node) {
            residual[3 * a + 2] = 0.0;
            jacobian[3 * a + 2] = [0.0; 9];
        }
    }
}

/// # Safety
/// Only for triangles of one colour at a time (see `Scatter`).
unsafe fn scatter_element(
    pattern: &Pattern,
    t: usize,
    tri: &P1Triangle,
    scatter: &Scatter,
    residual: &[f64; 9],
    jacobian: &ElementMatrix,
    with_jacobian: bool,
) {
    let rank = &pattern.rank[t];
    for (a, &node_a) in tri.nodes.iter().enumerate() {
        for i in 0..3 {
            unsafe { *scatter.residual.add(3 * node_a + i) += residual[3 * a + i] };
        }
        if !with_jacobian {
            continue;
        }
        for (b, &node_b) in tri.nodes.iter().enumerate() {
            for k in 0..3 {
                let start = pattern.position(node_b, k, rank[3 * a + b], 0);
                for i in 0..3 {
                    unsafe { *scatter.values.add(start + i) += jacobian[3 * a + i][3 * b + k] };
                }
            }
        }
    }
}

/// The equations of constrained rows: u = value, n·u = 0, p = 0 at the pin.
fn constraint_equations(
    pattern: &Pattern,
    fields: &Fields,
    conditions: &Conditions,
    values: &mut [f64],
    system: &mut System,
    with_jacobian: bool,
) {
    let mut set = |position: usize, value: f64| {
        if with_jacobian {
            values[position] = value;
        }
    };
    let diagonal = |node: usize, row: usize, col: usize| {
        pattern.position(node, col, pattern.self_rank[node], row)
    };
    for (node, condition) in conditions.velocity.iter().enumerate() {
        let u = fields.velocity[node];
        match *condition {
            VelocityCondition::Free => {}
            VelocityCondition::Fixed(value) => {
                for c in 0..2 {
                    set(diagonal(node, c, c), 1.0);
                    system.residual[3 * node + c] = u[c] - value[c];
                }
            }
            VelocityCondition::Slip(n) => {
                let c = slip_constraint_row(n);
                set(diagonal(node, c, 0), n.x);
                set(diagonal(node, c, 1), n.y);
                system.residual[3 * node + c] = n.dot(&u);
            }
        }
    }
    if let Some(node) = conditions.pressure_pin {
        set(diagonal(node, 2, 2), 1.0);
        system.residual[3 * node + 2] = fields.pressure[node];
    }
}
