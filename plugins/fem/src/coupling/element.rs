//! The grains' terms in one triangle's equations, summed over the pieces of grains that
//! lie in it (the projection's pieces: area S_j, centroid ξ_j).
//!
//! Conventions (docs/validation.md, "The coupled step"): the unknown u is the superficial
//! fluid velocity, w = u / ε the interstitial one; the slip is w − v. For a piece j of
//! grain i (mass m, volume V, drag γ = β V, piece fraction s = S_j / V), the grain velocity
//! is eliminated as in MigFlow:
//!
//!   ṽ_j = [m v + dt (m g + F_other + γ w(ξ_j) − V ∇p)] / (m + dt γ) = c q + θ w − c (dt V / m) ∇p,
//!
//! with c = m / (m + dt γ), θ = dt γ / (m + dt γ), q = v + dt (g + F_other / m) the velocity
//! the grain would reach without the fluid. The fluid's force on the piece is then
//!
//!   f_j = s [γ (w − ṽ_j) − V ∇p] = s k (w − q) − S_j c ∇p,   k = γ c,
//!
//! linear in (u, p) with every coefficient fixed over the step: the terms below are exact
//! derivatives, and stay on the triangle's stencil. The fluid receives −f_j at ξ_j
//! (momentum row a: + N_a(ξ_j) f_j in the residual R = 0 of `kernel`), and its continuity
//! the solid flux: ∂ε/∂t = ∇·((1 − ε) v_s), tested with N_a and integrated by parts,
//! −Σ_j S_j ∇N_a · ṽ_j.

use sablier_framework::Vec2;

use crate::element::P1Triangle;
use crate::kernel::{ElementMatrix, ElementVector};

/// The grains' coefficients in one triangle, summed over its pieces; all zero in a
/// triangle no grain overlaps.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ElementCoupling {
    /// Σ_j s k N_a(ξ) N_b(ξ) / ε(ξ) (kg/s): momentum row a, velocity column b.
    pub drag: [[f64; 3]; 3],
    /// Σ_j s k N_a(ξ) q (N): the drag's part that does not move with the fluid.
    pub drag_target: [Vec2; 3],
    /// Σ_j S_j c N_a(ξ) (m² per unit depth): the −V ∇p force carried per node.
    pub pressure_area: [f64; 3],
    /// Σ_j S_j c q (m³/s per unit depth): the solid flux at the grains' own velocity.
    pub solid_flux: Vec2,
    /// Σ_j S_j θ N_b(ξ) / ε(ξ): the solid flux that moves with the fluid velocity at b.
    pub flux_velocity: [f64; 3],
    /// Σ_j S_j c dt V / m: the solid flux a pressure gradient drives.
    pub flux_pressure: f64,
    /// Σ_j S_j, the grains' area in the triangle.
    pub solid_area: f64,
    /// The nodes' porosity 1 − s_n / V_n before the clamp: the lumped gravity φ_a ρ g
    /// takes it, so that it and the pieces' −V ∇p add up to ρ g V_a at every node
    /// (hydrostatic rest) wherever the clamp acts.
    pub node_porosity: [f64; 3],
}

/// One piece as the fluid sees it over a step.
#[derive(Clone, Copy, Debug)]
pub struct PieceTerms {
    /// Barycentric weights N_a(ξ) of the piece's centroid.
    pub weights: [f64; 3],
    /// ε(ξ), clamped.
    pub porosity: f64,
    /// S_j: the piece's area (scaled by the solid-volume factor).
    pub area: f64,
    /// V: the grain's volume as the fluid sees it (per unit depth); S_j / V is the
    /// fraction of the grain in this piece.
    pub volume: f64,
    /// γ of the grain (kg/s per unit depth).
    pub gamma: f64,
    /// 1 / m (0 for a fixed grain).
    pub inv_mass: f64,
    /// q = v + dt (g + F_other / m).
    pub free_velocity: Vec2,
}

impl PieceTerms {
    /// (c, θ, c dt V / m) of the elimination.
    pub fn elimination(&self, dt: f64) -> (f64, f64, f64) {
        let c = 1.0 / (1.0 + dt * self.gamma * self.inv_mass);
        (
            c,
            dt * self.gamma * self.inv_mass * c,
            dt * self.volume * self.inv_mass * c,
        )
    }

    /// s = S_j / V.
    pub fn fraction(&self) -> f64 {
        self.area / self.volume
    }

    /// The fluid's force on the piece, f_j, at superficial velocities `u` (the triangle's
    /// nodes) and pressure gradient `grad_p`.
    pub fn force(&self, dt: f64, u: &[Vec2; 3], grad_p: Vec2) -> Vec2 {
        let (c, _, _) = self.elimination(dt);
        let w = (0..3).map(|a| self.weights[a] * u[a]).sum::<Vec2>() / self.porosity;
        self.fraction() * self.gamma * c * (w - self.free_velocity) - self.area * c * grad_p
    }

    /// ṽ_j at the same fluid state.
    pub fn eliminated_velocity(&self, dt: f64, u: &[Vec2; 3], grad_p: Vec2) -> Vec2 {
        let (c, theta, pressure) = self.elimination(dt);
        let w = (0..3).map(|a| self.weights[a] * u[a]).sum::<Vec2>() / self.porosity;
        c * self.free_velocity + theta * w - pressure * grad_p
    }
}

impl ElementCoupling {
    /// Adds one piece.
    pub fn add(&mut self, piece: &PieceTerms, dt: f64) {
        let (c, theta, pressure) = piece.elimination(dt);
        let n = piece.weights;
        let k = piece.fraction() * piece.gamma * c;
        for a in 0..3 {
            for b in 0..3 {
                self.drag[a][b] += k * n[a] * n[b] / piece.porosity;
            }
            self.drag_target[a] += k * n[a] * piece.free_velocity;
            self.pressure_area[a] += piece.area * c * n[a];
            self.flux_velocity[a] += piece.area * theta * n[a] / piece.porosity;
        }
        self.solid_flux += piece.area * c * piece.free_velocity;
        self.flux_pressure += piece.area * pressure;
        self.solid_area += piece.area;
    }

    /// Σ_j f_j / |T| at (u, ∇p) less its pressure part: the grains' force on the fluid
    /// as a density, for the strong residual of SUPG/PSPG; and the factor (1 − Σ S_j c / |T|)
    /// that multiplies ∇p there.
    pub fn strong_terms(&self, u: &[Vec2; 3], area: f64) -> (Vec2, f64) {
        let mut force = Vec2::zeros();
        for (row, target) in self.drag.iter().zip(&self.drag_target) {
            force += row[0] * u[0] + row[1] * u[1] + row[2] * u[2] - target;
        }
        let pressure = self.pressure_area.iter().sum::<f64>();
        (force / area, 1.0 - pressure / area)
    }

    /// σ = Σ_ab drag[a][b] / (ρ |T|) (1/s): the rate at which the grains' drag acts on
    /// the fluid in the triangle, a reaction term of the stabilisation's τ beside the
    /// inertial, advective and viscous rates (Codina 2001), as a fixed bed's drag is.
    pub fn drag_rate(&self, area: f64, density: f64) -> f64 {
        self.drag.iter().flatten().sum::<f64>() / (density * area)
    }

    /// Σ_a drag[a][b] / |T|: d(strong)/d u_b.
    pub fn strong_drag(&self, b: usize, area: f64) -> f64 {
        (0..3).map(|a| self.drag[a][b]).sum::<f64>() / area
    }

    /// Adds the pieces' Galerkin terms, exact (no quadrature: each is a point value at ξ_j),
    /// to the residual of `kernel::element_system` and, if `JACOBIAN`, its Jacobian.
    #[allow(clippy::needless_range_loop)]
    pub fn add_galerkin<const JACOBIAN: bool>(
        &self,
        tri: &P1Triangle,
        u: &[Vec2; 3],
        grad_p: Vec2,
        residual: &mut ElementVector,
        jacobian: &mut ElementMatrix,
    ) {
        let g = &tri.grad;
        let mut flux = self.solid_flux - self.flux_pressure * grad_p;
        for b in 0..3 {
            flux += self.flux_velocity[b] * u[b];
        }
        for a in 0..3 {
            let mut force = -self.drag_target[a] - self.pressure_area[a] * grad_p;
            for b in 0..3 {
                force += self.drag[a][b] * u[b];
            }
            for i in 0..2 {
                residual[3 * a + i] += force[i];
            }
            residual[3 * a + 2] -= g[a].dot(&flux);
            if !JACOBIAN {
                continue;
            }
            for b in 0..3 {
                for i in 0..2 {
                    jacobian[3 * a + i][3 * b + i] += self.drag[a][b];
                    jacobian[3 * a + i][3 * b + 2] -= self.pressure_area[a] * g[b][i];
                    jacobian[3 * a + 2][3 * b + i] -= g[a][i] * self.flux_velocity[b];
                }
                jacobian[3 * a + 2][3 * b + 2] += self.flux_pressure * g[a].dot(&g[b]);
            }
        }
    }
}
