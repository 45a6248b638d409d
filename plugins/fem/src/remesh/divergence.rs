//! The projection of an interpolated velocity onto the discrete continuity constraint.
//!
//! The constraint is the Galerkin part of the solver's continuity rows (`kernel`,
//! `coupling::element`), at every node but the pinned pressure node:
//!
//!   c_a(u) = Σ_T [ ∫_T N_a ∇·u − ∇N_a · Σ_j S_j ṽ_j ] − s_a = 0,
//!
//! ṽ_j = c q + θ w(ξ_j) − c dt V/m ∇p the grains' eliminated velocity (its θ part moves
//! with u: `ElementCoupling::flux_velocity`; the rest is known at the interpolated
//! pressure) and s_a a source the caller may add. Without grains, and with the porosity
//! fixed in time, this is ∫ N_a ∇·u = 0: the P1 weak divergence. The PSPG term of the
//! solver's rows, τ/ρ ∇N_a · (strong residual), is not part of it: it is consistent
//! (it vanishes with the strong residual) and the next Newton solve restores it.
//!
//! The correction is the smallest one in the lumped-mass norm, with the boundary
//! conditions kept:
//!
//!   min ½ (u − u*)ᵀ M (u − u*)  subject to  B u = s,  u = g on fixed nodes, u·n = 0 on
//!   slip nodes,
//!
//! so u = u* + D Bᵀ λ with D = M⁻¹ on free nodes, (I − n nᵀ) / V_n on slip nodes, 0 on
//! fixed ones, and λ solves (B D Bᵀ) λ = s − B u*: a symmetric positive semidefinite
//! Poisson-like matrix (the discrete Laplacian of the potential whose gradient is the
//! correction), factorised by faer's sparse Cholesky. Its null space is the constants
//! when every boundary is closed: the pinned row removes it, as in the solver.

use faer::linalg::solvers::Solve;
use faer::sparse::{SparseColMat, Triplet};
use faer::{MatMut, Side};
use sablier_framework::Vec2;
use sablier_mesh::Mesh;

use crate::assembly::Fields;
use crate::boundary::{Conditions, VelocityCondition};
use crate::coupling::ElementCoupling;
use crate::element::P1Triangle;

/// Where B D Bᵀ is singular (P1-P1 has spurious pressure modes on some structured meshes,
/// such as a rectangle's chequerboard of diagonals: Bᵀ λ = 0 for a non-constant λ), its
/// diagonal is raised by this fraction of itself. The correction D Bᵀ λ does not see the
/// null-space part of λ, so it stays the smallest one; the part of the residual along
/// those modes is beyond any velocity and stays, as it does in the solver without PSPG.
const REGULARISATION: f64 = 1e-10;

/// What the continuity rows hold besides ∫ N_a ∇·u.
#[derive(Clone, Copy, Debug, Default)]
pub struct Continuity<'a> {
    /// The grains' terms per triangle of the new mesh (the solid flux Σ_j S_j ṽ_j).
    pub grains: Option<&'a [ElementCoupling]>,
    /// s_a per node of the new mesh, added to the right-hand side.
    pub source: Option<&'a [f64]>,
}

/// The continuity residual before and after, each as max_a |c_a| over the largest row's
/// Σ |terms| (the scale of ∇·u that cancels in it).
#[derive(Clone, Copy, Debug, Default)]
#[cfg_attr(not(test), allow(dead_code))]
pub struct ProjectionReport {
    pub residual_before: f64,
    pub residual_after: f64,
    /// Largest |u − u*| over the nodes, u* the interpolated velocity with the boundary
    /// conditions imposed.
    pub max_change: f64,
    /// Whether B D Bᵀ was singular, and [`REGULARISATION`] was used.
    pub regularised: bool,
}

/// One entry of B: continuity row `row`, the velocity of `node`.
#[derive(Clone, Copy, Debug)]
struct Entry {
    node: usize,
    row: usize,
    value: Vec2,
}

/// Projects `fields.velocity` (on `mesh`) as the module describes; `fields.pressure`
/// enters the grains' solid flux.
pub fn project_divergence(
    mesh: &Mesh,
    conditions: &Conditions,
    fields: &mut Fields,
    continuity: &Continuity<'_>,
) -> Result<ProjectionReport, String> {
    let n = mesh.nodes().len();
    let triangles: Vec<P1Triangle> = mesh
        .triangles()
        .iter()
        .map(|&t| P1Triangle::new(mesh.nodes(), t))
        .collect();
    let velocity = &mut fields.velocity;
    impose_conditions(conditions, velocity);
    let start = velocity.clone();
    let entries = constraint_entries(&triangles, continuity.grains);
    let target = target(&triangles, n, fields.pressure.as_slice(), continuity);
    let inverse_mass = inverse_mass(&triangles, conditions, n);
    let inactive = inactive_rows(&entries, &inverse_mass, n, conditions.pressure_pin);
    let residual_of = |u: &[Vec2]| residual(&entries, &target, u, &inactive);
    let scale = row_scale(&entries, velocity, n);
    let mut report = ProjectionReport {
        residual_before: max_abs(&residual_of(velocity)) / scale,
        ..ProjectionReport::default()
    };
    let llt =
        match potential_matrix(&entries, &inverse_mass, &inactive, 0.0)?.sp_cholesky(Side::Lower) {
            Ok(llt) => llt,
            Err(_) => {
                report.regularised = true;
                potential_matrix(&entries, &inverse_mass, &inactive, REGULARISATION)?
                    .sp_cholesky(Side::Lower)
                    .map_err(|e| format!("the continuity projection's matrix ({e:?})"))?
            }
        };
    // Two rounds: the second removes what round-off left of the first (iterative
    // refinement on the same factors).
    for _ in 0..2 {
        let mut lambda = residual_of(velocity);
        llt.solve_in_place(MatMut::from_column_major_slice_mut(&mut lambda, n, 1));
        correct(&entries, &inverse_mass, &lambda, velocity);
    }
    report.residual_after = max_abs(&residual_of(velocity)) / scale;
    report.max_change = start
        .iter()
        .zip(velocity.iter())
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    Ok(report)
}

/// Fixed nodes take their value, slip nodes lose their normal component.
fn impose_conditions(conditions: &Conditions, velocity: &mut [Vec2]) {
    for (u, condition) in velocity.iter_mut().zip(&conditions.velocity) {
        match *condition {
            VelocityCondition::Free => {}
            VelocityCondition::Fixed(value) => *u = value,
            VelocityCondition::Slip(normal) => *u -= u.dot(&normal) * normal,
        }
    }
}

/// B's entries, duplicates merged: ∫_T N_a ∂_i N_b = |T|/3 ∂_i N_b, less the grains'
/// ∇N_a Σ_j S_j θ N_b(ξ_j) / ε(ξ_j).
fn constraint_entries(triangles: &[P1Triangle], grains: Option<&[ElementCoupling]>) -> Vec<Entry> {
    let mut entries = Vec::with_capacity(9 * triangles.len());
    for (t, tri) in triangles.iter().enumerate() {
        for a in 0..3 {
            for b in 0..3 {
                let mut value = tri.area / 3.0 * tri.grad[b];
                if let Some(g) = grains {
                    value -= g[t].flux_velocity[b] * tri.grad[a];
                }
                entries.push(Entry {
                    node: tri.nodes[b],
                    row: tri.nodes[a],
                    value,
                });
            }
        }
    }
    entries.sort_unstable_by_key(|e| (e.node, e.row));
    entries.dedup_by(|later, kept| {
        let same = later.node == kept.node && later.row == kept.row;
        if same {
            kept.value += later.value;
        }
        same
    });
    entries
}

/// s_a plus the grains' flux that does not move with u: ∇N_a · (Σ S_j c q − Σ S_j c dt
/// V/m ∇p).
fn target(
    triangles: &[P1Triangle],
    n: usize,
    pressure: &[f64],
    continuity: &Continuity<'_>,
) -> Vec<f64> {
    let mut target = continuity.source.map_or(vec![0.0; n], <[f64]>::to_vec);
    if let Some(grains) = continuity.grains {
        for (tri, g) in triangles.iter().zip(grains) {
            let grad_p: Vec2 = (0..3).map(|a| pressure[tri.nodes[a]] * tri.grad[a]).sum();
            let flux = g.solid_flux - g.flux_pressure * grad_p;
            for a in 0..3 {
                target[tri.nodes[a]] += tri.grad[a].dot(&flux);
            }
        }
    }
    target
}

/// The rows the projection leaves out: the pinned one, and those whose velocities are
/// all fixed (a corner triangle's corner node): boundary data alone decide them, in the
/// solver as here.
fn inactive_rows(
    entries: &[Entry],
    inverse_mass: &[[Vec2; 2]],
    n: usize,
    pinned: Option<usize>,
) -> Vec<bool> {
    let mut inactive = vec![true; n];
    for e in entries {
        if inverse_mass[e.node] != [Vec2::zeros(); 2] {
            inactive[e.row] = false;
        }
    }
    if let Some(p) = pinned {
        inactive[p] = true;
    }
    inactive
}

/// target − B u, zero at the inactive rows.
fn residual(entries: &[Entry], target: &[f64], u: &[Vec2], inactive: &[bool]) -> Vec<f64> {
    let mut r = target.to_vec();
    for e in entries {
        r[e.row] -= e.value.dot(&u[e.node]);
    }
    for (r, &skip) in r.iter_mut().zip(inactive) {
        if skip {
            *r = 0.0;
        }
    }
    r
}

/// The largest row's Σ |B_{a,n} u_n|, the residual's scale (1 for a fluid at rest).
fn row_scale(entries: &[Entry], u: &[Vec2], n: usize) -> f64 {
    let mut sum = vec![0.0; n];
    for e in entries {
        sum[e.row] += e.value.dot(&u[e.node]).abs();
    }
    let largest = max_abs(&sum);
    if largest > 0.0 { largest } else { 1.0 }
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// D per node as a 2×2 matrix: M⁻¹ (lumped mass V_n = Σ |T|/3), projected on the slip
/// tangent, zero where the velocity is fixed.
fn inverse_mass(triangles: &[P1Triangle], conditions: &Conditions, n: usize) -> Vec<[Vec2; 2]> {
    let mut volume = vec![0.0; n];
    for tri in triangles {
        for &a in &tri.nodes {
            volume[a] += tri.area / 3.0;
        }
    }
    (0..n)
        .map(|a| {
            let identity = [Vec2::new(1.0, 0.0), Vec2::new(0.0, 1.0)];
            match conditions.velocity[a] {
                VelocityCondition::Free => identity.map(|c| c / volume[a]),
                VelocityCondition::Fixed(_) => [Vec2::zeros(); 2],
                VelocityCondition::Slip(m) => {
                    let tangent = Vec2::new(-m.y, m.x);
                    [tangent * tangent.x, tangent * tangent.y].map(|c| c / volume[a])
                }
            }
        })
        .collect()
}

fn apply(d: &[Vec2; 2], v: Vec2) -> Vec2 {
    d[0] * v.x + d[1] * v.y
}

/// K = B D Bᵀ, the inactive rows and columns replaced by the identity's, the diagonal
/// raised by `regularisation` times itself.
fn potential_matrix(
    entries: &[Entry],
    inverse_mass: &[[Vec2; 2]],
    inactive: &[bool],
    regularisation: f64,
) -> Result<SparseColMat<usize, f64>, String> {
    let n = inactive.len();
    let mut triplets = Vec::new();
    // Entries are sorted by node: each node's rows are one run.
    for run in entries.chunk_by(|x, y| x.node == y.node) {
        let d = &inverse_mass[run[0].node];
        for x in run {
            let dx = apply(d, x.value);
            for y in run {
                if !inactive[x.row] && !inactive[y.row] && y.row >= x.row {
                    let scale = if y.row == x.row {
                        1.0 + regularisation
                    } else {
                        1.0
                    };
                    triplets.push(Triplet::new(y.row, x.row, scale * y.value.dot(&dx)));
                }
            }
        }
    }
    triplets.extend(
        (0..n)
            .filter(|&a| inactive[a])
            .map(|a| Triplet::new(a, a, 1.0)),
    );
    SparseColMat::try_new_from_triplets(n, n, &triplets)
        .map_err(|e| format!("the continuity projection's matrix: {e:?}"))
}

/// u ← u + D Bᵀ λ.
fn correct(entries: &[Entry], inverse_mass: &[[Vec2; 2]], lambda: &[f64], u: &mut [Vec2]) {
    for run in entries.chunk_by(|x, y| x.node == y.node) {
        let node = run[0].node;
        let push: Vec2 = run.iter().map(|e| lambda[e.row] * e.value).sum();
        u[node] += apply(&inverse_mass[node], push);
    }
}
