//! The element residual and Jacobian of the stabilised P1-P1 volume-averaged
//! Navier–Stokes equations (seed, section 2), implicit Euler in time:
//!
//!   ρ (∂u/∂t + ∇·(u u / φ)) = ∇·(2 μ φ d(u) − p I) + f + φ ρ g,   ∂φ/∂t + ∇·u = 0,
//!
//! u the superficial velocity, φ the porosity (nodal, P1), f the force density of the
//! grains (or of a fixed bed: Ergun, ORACLES.md §5) on the fluid. The convective term is
//! written (u·∇)(u/φ) + (u/φ) ∇·u with ∇·u replaced by −∂φ/∂t, its exact value: for φ = 1
//! this is the usual advective form. P1 has no second derivatives, so the strong residual
//! used by SUPG/PSPG has no viscous term.
//!
//! Stabilisation (Tezduyar): SUPG and PSPG with
//! τ = [(2/dt)² + (2|w|/h)² + (4ν/h²)² + σ²]^(−1/2) (σ the bed drag rate, 0 without a bed), w = u/φ the interstitial velocity at the
//! centroid, h = 2 √(area/π); LSIC with τ_c = |w| h min(|w| h / (6ν), 1/2).
//! τ, τ_c and the SUPG advecting velocity are evaluated at a Newton iterate and held
//! while the Jacobian is formed (the Jacobian is exact for them held): the solver
//! refreshes them while Newton is far from converged and then holds them, so that the
//! last iterations converge quadratically (`crate::solver`).

use sablier_framework::Vec2;

use crate::coupling::ElementCoupling;
use crate::element::{P1Triangle, QUADRATURE};

/// Material constants and the step.
#[derive(Clone, Copy, Debug)]
pub struct StepConstants {
    pub density: f64,
    pub viscosity: f64,
    pub gravity: Vec2,
    pub dt: f64,
    /// Grain diameter of a fixed bed whose Ergun drag acts where φ < 1; `None`: no bed.
    pub bed_grain_diameter: Option<f64>,
}

/// Nodal values of one triangle.
#[derive(Clone, Copy, Debug, Default)]
pub struct ElementState {
    pub velocity: [Vec2; 3],
    pub velocity_old: [Vec2; 3],
    pub pressure: [f64; 3],
    pub porosity: [f64; 3],
    pub porosity_old: [f64; 3],
    /// Force density of the grains on the fluid (N/m³).
    pub force: [Vec2; 3],
}

/// Local dofs: 3 a + c, c = 0, 1 velocity components, 2 pressure.
pub type ElementVector = [f64; 9];
pub type ElementMatrix = [[f64; 9]; 9];

/// Ergun resistance of a fixed bed, f = −(k0 + k1 |u|) u: (k0, k1).
pub fn ergun_resistance(porosity: f64, diameter: f64, density: f64, viscosity: f64) -> (f64, f64) {
    let solid = 1.0 - porosity;
    let cube = porosity.powi(3);
    (
        150.0 * viscosity * solid * solid / (cube * diameter * diameter),
        1.75 * density * solid / (cube * diameter),
    )
}

/// What the Jacobian holds fixed: τ (SUPG/PSPG), τ_c (LSIC) and the nodal advecting
/// (interstitial) velocity u/φ of the SUPG test function, from one Newton iterate.
#[derive(Clone, Copy, Debug)]
pub struct Stabilisation {
    pub tau: f64,
    pub tau_c: f64,
    pub advecting: [Vec2; 3],
}

impl Stabilisation {
    /// τ from the element's state; `grains`, the grains' terms in the element, add their
    /// drag rate to the reaction.
    pub fn new(
        tri: &P1Triangle,
        state: &ElementState,
        c: &StepConstants,
        grains: Option<&ElementCoupling>,
    ) -> Self {
        let advecting: [Vec2; 3] = std::array::from_fn(|a| state.velocity[a] / state.porosity[a]);
        let speed = (advecting.iter().sum::<Vec2>() / 3.0).norm();
        let nu = c.viscosity / c.density;
        let h = tri.h;
        // The bed drag is a reaction term σ u, σ = k / ρ (1/s): it enters τ beside the
        // inertial, advective and viscous rates (Codina, CMAME 190, 2001), or PSPG and
        // SUPG would weigh a drag a thousand times the inertia with the inertial τ.
        let porosity = state.porosity.iter().sum::<f64>() / 3.0;
        let reaction = match c.bed_grain_diameter {
            Some(d) if porosity < 1.0 => {
                let (k0, k1) = ergun_resistance(porosity, d, c.density, c.viscosity);
                (k0 + k1 * speed * porosity) / c.density
            }
            _ => 0.0,
        } + grains.map_or(0.0, |e| e.drag_rate(tri.area, c.density));
        let tau = ((2.0 / c.dt).powi(2)
            + (2.0 * speed / h).powi(2)
            + (4.0 * nu / (h * h)).powi(2)
            + reaction.powi(2))
        .powf(-0.5);
        let tau_c = speed * h * (speed * h / (6.0 * nu)).min(0.5);
        Stabilisation {
            tau,
            tau_c,
            advecting,
        }
    }
}

/// Adds the triangle's residual and Jacobian to `residual` and `jacobian` (zeroed by
/// the caller). With `grains`, the grains' pieces in the triangle add their drag, their
/// −V ∇p and their solid flux (`crate::coupling`), the gravity term φ ρ g is lumped at the
/// nodes (φ_a |T| / 3 ρ g, as the pieces' −V ∇p is: a bed at rest under a hydrostatic
/// pressure then has a zero Galerkin residual), and the strong residual of SUPG/PSPG
/// takes the element's solid fraction: both vanish at hydrostatic rest.
// Index loops follow the tensor notation of the equations (a, b nodes; i, j, k axes).
pub fn element_system(
    tri: &P1Triangle,
    state: &ElementState,
    c: &StepConstants,
    stab: &Stabilisation,
    grains: Option<&ElementCoupling>,
    residual: &mut ElementVector,
    jacobian: &mut ElementMatrix,
) {
    element_terms::<true>(tri, state, c, stab, grains, residual, jacobian);
}

/// `element_system`'s residual alone, the same bits (its operations are the same).
pub fn element_residual(
    tri: &P1Triangle,
    state: &ElementState,
    c: &StepConstants,
    stab: &Stabilisation,
    grains: Option<&ElementCoupling>,
    residual: &mut ElementVector,
) {
    let mut unused = [[0.0; 9]; 9];
    element_terms::<false>(tri, state, c, stab, grains, residual, &mut unused);
}

/// The residual, and the Jacobian if `JACOBIAN` (else `jacobian` is left as it is).
#[allow(clippy::needless_range_loop)]
fn element_terms<const JACOBIAN: bool>(
    tri: &P1Triangle,
    state: &ElementState,
    c: &StepConstants,
    stab: &Stabilisation,
    grains: Option<&ElementCoupling>,
    residual: &mut ElementVector,
    jacobian: &mut ElementMatrix,
) {
    let (rho, mu, dt) = (c.density, c.viscosity, c.dt);
    let g = &tri.grad;
    // ∂_j u_i, constant over the triangle.
    let mut grad_u = [[0.0; 2]; 2];
    for a in 0..3 {
        for i in 0..2 {
            for j in 0..2 {
                grad_u[i][j] += state.velocity[a][i] * g[a][j];
            }
        }
    }
    let grad_phi: Vec2 = (0..3).map(|a| state.porosity[a] * g[a]).sum();
    let grad_p: Vec2 = (0..3).map(|a| state.pressure[a] * g[a]).sum();
    let div_u = grad_u[0][0] + grad_u[1][1];
    let (tau, tau_c) = (stab.tau, stab.tau_c);
    let weight = tri.area / 3.0;
    // The grains' force density and the factor of ∇p in the strong residual, and the
    // porosity its gravity term takes (the element's, 1 − solid area / |T|).
    let (grain_density, pressure_factor, strong_porosity) = match grains {
        Some(e) => {
            let (force, factor) = e.strong_terms(&state.velocity, tri.area);
            (force, factor, Some(1.0 - e.solid_area / tri.area))
        }
        None => (Vec2::zeros(), 1.0, None),
    };
    // d(grains' force density)/d u_b, the same at every quadrature point.
    let strong_drag: [f64; 3] =
        std::array::from_fn(|b| grains.map_or(0.0, |e| e.strong_drag(b, tri.area)));
    // Σ_q φ(x_q), for the viscous block integrated after the loop.
    let mut phi_sum = 0.0;
    let coupled = grains.is_some();
    for n in QUADRATURE {
        let at = |v: &[Vec2; 3]| n[0] * v[0] + n[1] * v[1] + n[2] * v[2];
        let at_s = |v: &[f64; 3]| n[0] * v[0] + n[1] * v[1] + n[2] * v[2];
        let (u, u_old, f) = (
            at(&state.velocity),
            at(&state.velocity_old),
            at(&state.force),
        );
        let (phi, p) = (at_s(&state.porosity), at_s(&state.pressure));
        let dphi_dt = (phi - at_s(&state.porosity_old)) / dt;
        let u_grad_phi = u.dot(&grad_phi);
        let grad_u_u = Vec2::new(
            grad_u[0][0] * u.x + grad_u[0][1] * u.y,
            grad_u[1][0] * u.x + grad_u[1][1] * u.y,
        );
        let convection = grad_u_u / phi - u * (u_grad_phi / (phi * phi));
        let (k0, k1) = match c.bed_grain_diameter {
            Some(d) if phi < 1.0 => ergun_resistance(phi, d, rho, mu),
            _ => (0.0, 0.0),
        };
        let speed = u.norm();
        let resistance = k0 + k1 * speed;
        // Momentum equation without the viscous and pressure-gradient terms of the weak
        // form. With grains, gravity is lumped at the nodes and the convection is
        // written in conservative form, −∫ ρ (u ⊗ u / φ) : ∇N_a (`conservative_convection`),
        // so that the fluid's momentum changes only by the boundary forces, gravity and
        // the grains' forces; the strong residual then takes ∇·(u ⊗ u / φ) in full.
        let inertia = rho * (u - u_old) / dt - f + resistance * u;
        let (local, strong) = match strong_porosity {
            None => {
                let local = inertia + rho * convection - phi * rho * c.gravity;
                (local, local + grad_p)
            }
            Some(porosity) => (
                inertia,
                inertia + rho * (convection + u * (div_u / phi)) - porosity * rho * c.gravity
                    + grain_density
                    + pressure_factor * grad_p,
            ),
        };
        let advecting = at(&stab.advecting);
        let supg: [f64; 3] = std::array::from_fn(|a| tau * advecting.dot(&g[a]));
        for a in 0..3 {
            for i in 0..2 {
                let viscous = mu
                    * phi
                    * (0..2)
                        .map(|j| (grad_u[i][j] + grad_u[j][i]) * g[a][j])
                        .sum::<f64>();
                residual[3 * a + i] += weight
                    * (local[i] * n[a] + viscous - p * g[a][i]
                        + supg[a] * strong[i]
                        + rho * tau_c * g[a][i] * (div_u + dphi_dt));
            }
            residual[3 * a + 2] +=
                weight * (n[a] * (dphi_dt + div_u) + tau / rho * g[a].dot(&strong));
        }
        if coupled {
            conservative_convection::<JACOBIAN>(weight * rho / phi, u, n, g, residual, jacobian);
        }
        phi_sum += phi;
        if !JACOBIAN {
            continue;
        }
        // d local_i / d u_{b,k} (Galerkin) and d strong_i / d u_{b,k}.
        // The Jacobian takes reciprocals (the residual, which defines the solution, keeps
        // its divisions): the derivative's round-off only moves Newton's path.
        let inv_phi = 1.0 / phi;
        let inv_phi2 = inv_phi * inv_phi;
        let drag_slope = if speed > 0.0 { k1 / speed } else { 0.0 };
        let rho_dt = rho / dt;
        let d_of = |b: usize, i: usize, k: usize| {
            let delta = if i == k { 1.0 } else { 0.0 };
            let d_convection = (delta * g[b].dot(&u) + grad_u[i][k] * n[b]) * inv_phi
                - (delta * n[b] * u_grad_phi + u[i] * n[b] * grad_phi[k]) * inv_phi2;
            let d_divergence = (delta * n[b] * div_u + u[i] * g[b][k]) * inv_phi;
            let d_drag = (resistance * delta + drag_slope * u[i] * u[k]) * n[b];
            let d_inertia = rho_dt * delta * n[b] + d_drag;
            match coupled {
                false => [d_inertia + rho * d_convection; 2],
                true => [d_inertia, d_inertia + rho * (d_convection + d_divergence)],
            }
        };
        // d_local[b][k] = (d local_0, d local_1) / d u_{b,k}, shared by every test node a;
        // the grains' drag adds to the strong residual's diagonal only.
        let mut d_local = [[[0.0; 2]; 2]; 3];
        let mut d_strong = [[[0.0; 2]; 2]; 3];
        for b in 0..3 {
            for k in 0..2 {
                for i in 0..2 {
                    [d_local[b][k][i], d_strong[b][k][i]] = d_of(b, i, k);
                }
                d_strong[b][k][k] += strong_drag[b];
            }
        }
        for a in 0..3 {
            for b in 0..3 {
                for k in 0..2 {
                    let [d0, d1] = d_strong[b][k];
                    for (i, d) in [(0, d0), (1, d1)] {
                        jacobian[3 * a + i][3 * b + k] +=
                            weight * (d_local[b][k][i] * n[a] + supg[a] * d);
                    }
                    jacobian[3 * a + 2][3 * b + k] +=
                        weight * (tau / rho * (g[a][0] * d0 + g[a][1] * d1));
                }
                for i in 0..2 {
                    jacobian[3 * a + i][3 * b + 2] +=
                        weight * (supg[a] * pressure_factor * g[b][i]);
                }
            }
        }
    }
    if JACOBIAN {
        let held = HeldTerms {
            viscosity: mu * phi_sum,
            lsic: 3.0 * rho * tau_c,
            pspg: 3.0 * tau / rho * pressure_factor,
        };
        add_held_terms(tri, &held, jacobian);
    }
    if let Some(e) = grains {
        for a in 0..3 {
            for i in 0..2 {
                residual[3 * a + i] -= weight * e.node_porosity[a] * rho * c.gravity[i];
            }
        }
        e.add_galerkin::<JACOBIAN>(tri, &state.velocity, grad_p, residual, jacobian);
    }
}

/// The Jacobian's factors that are constant over the triangle, or linear in φ, so that
/// the 3-point rule's sum over its points is taken once: Σ_q w φ(x_q) = w Σ_q φ(x_q) and
/// Σ_q N_a(x_q) = 1 (w = |T| / 3).
struct HeldTerms {
    /// μ Σ_q φ(x_q) of the viscous block.
    viscosity: f64,
    /// 3 ρ τ_c of LSIC.
    lsic: f64,
    /// 3 τ / ρ times the grains' factor of ∇p, of PSPG's pressure block.
    pspg: f64,
}

/// Adds the blocks of `HeldTerms`: viscous μ φ (δ_ik ∇N_a·∇N_b + ∂_i N_b ∂_k N_a), LSIC
/// ρ τ_c ∂_i N_a ∂_k N_b, the Galerkin divergence N_a ∂_k N_b and pressure gradient
/// −N_b ∂_i N_a, and PSPG's τ/ρ ∇N_a·∇N_b, each times w.
#[allow(clippy::needless_range_loop)]
fn add_held_terms(tri: &P1Triangle, held: &HeldTerms, jacobian: &mut ElementMatrix) {
    let g = &tri.grad;
    let weight = tri.area / 3.0;
    for a in 0..3 {
        for b in 0..3 {
            let gg = g[a].dot(&g[b]);
            for k in 0..2 {
                for i in 0..2 {
                    let delta = if i == k { 1.0 } else { 0.0 };
                    jacobian[3 * a + i][3 * b + k] += weight
                        * (held.viscosity * (delta * gg + g[b][i] * g[a][k])
                            + held.lsic * g[a][i] * g[b][k]);
                }
                jacobian[3 * a + 2][3 * b + k] += weight * g[b][k];
                jacobian[3 * a + k][3 * b + 2] -= weight * g[a][k];
            }
            jacobian[3 * a + 2][3 * b + 2] += weight * held.pspg * gg;
        }
    }
}

/// Adds −scale ∫ u_i u_j ∂_j N_a at one quadrature point (scale = weight ρ / φ, with
/// shape values `n` there) and its derivative in u: Σ_a ∂_j N_a = 0, so the term moves no
/// momentum in total.
#[allow(clippy::needless_range_loop)]
fn conservative_convection<const JACOBIAN: bool>(
    scale: f64,
    u: Vec2,
    n: [f64; 3],
    g: &[Vec2; 3],
    residual: &mut ElementVector,
    jacobian: &mut ElementMatrix,
) {
    for a in 0..3 {
        let flux = u.dot(&g[a]);
        for i in 0..2 {
            residual[3 * a + i] -= scale * u[i] * flux;
            if !JACOBIAN {
                continue;
            }
            for b in 0..3 {
                for k in 0..2 {
                    let delta = if i == k { 1.0 } else { 0.0 };
                    jacobian[3 * a + i][3 * b + k] -=
                        scale * n[b] * (delta * flux + u[i] * g[a][k]);
                }
            }
        }
    }
}
