//! The element kernel (`crate::kernel`): its Jacobian against finite differences, its
//! residual-only path, hydrostatic rest.

use crate::coupling::ElementCoupling;
use crate::element::P1Triangle;
use crate::kernel::*;
use sablier_framework::Vec2;

fn setup() -> (P1Triangle, ElementState, StepConstants) {
    let points = [
        Vec2::new(0.0, 0.0),
        Vec2::new(0.02, 0.003),
        Vec2::new(0.004, 0.018),
    ];
    let tri = P1Triangle::new(&points, [0, 1, 2]);
    let state = ElementState {
        velocity: [
            Vec2::new(0.3, -0.1),
            Vec2::new(0.5, 0.2),
            Vec2::new(-0.2, 0.4),
        ],
        velocity_old: [
            Vec2::new(0.25, 0.0),
            Vec2::new(0.4, 0.1),
            Vec2::new(0.0, 0.3),
        ],
        pressure: [10.0, -4.0, 3.0],
        porosity: [0.9, 0.6, 0.75],
        porosity_old: [0.85, 0.65, 0.7],
        force: [
            Vec2::new(1.0, 2.0),
            Vec2::new(-3.0, 0.5),
            Vec2::new(0.0, 1.0),
        ],
    };
    let c = StepConstants {
        density: 1000.0,
        viscosity: 0.05,
        gravity: Vec2::new(0.0, -9.81),
        dt: 1e-3,
        bed_grain_diameter: Some(1e-3),
    };
    (tri, state, c)
}

fn residual_of(
    tri: &P1Triangle,
    state: &ElementState,
    c: &StepConstants,
    stab: &Stabilisation,
    grains: Option<&ElementCoupling>,
) -> ElementVector {
    let mut r = [0.0; 9];
    element_system(tri, state, c, stab, grains, &mut r, &mut [[0.0; 9]; 9]);
    r
}

/// Two pieces of a light and a fixed grain, at different points of the triangle.
fn grain_pieces(dt: f64) -> ElementCoupling {
    let mut e = ElementCoupling {
        node_porosity: [0.8, 0.5, 0.65],
        ..ElementCoupling::default()
    };
    for (weights, inv_mass) in [([0.2, 0.5, 0.3], 1.0 / 3e-4), ([0.6, 0.1, 0.3], 0.0)] {
        e.add(
            &crate::coupling::PieceTerms {
                weights,
                porosity: 0.7,
                area: 2e-5,
                volume: 5e-5,
                gamma: 0.2,
                inv_mass,
                free_velocity: Vec2::new(0.05, -0.2),
            },
            dt,
        );
    }
    e
}

/// The Jacobian is the derivative of the residual at frozen stabilisation: central
/// differences agree to 1e-6 of the column scale. A wrong sign or a dropped term in
/// any block (convection, drag, SUPG, PSPG, LSIC, viscous) fails this.
#[test]
#[allow(clippy::needless_range_loop)]
fn jacobian_matches_finite_differences() {
    let (tri, state, c) = setup();
    let pieces = grain_pieces(c.dt);
    for grains in [None, Some(&pieces)] {
        check_jacobian(&tri, &state, &c, grains);
    }
}

#[allow(clippy::needless_range_loop)]
fn check_jacobian(
    tri: &P1Triangle,
    state: &ElementState,
    c: &StepConstants,
    grains: Option<&ElementCoupling>,
) {
    let (tri, state, c) = (*tri, *state, *c);
    let stab = Stabilisation::new(&tri, &state, &c, grains);
    let mut jacobian = [[0.0; 9]; 9];
    element_system(
        &tri,
        &state,
        &c,
        &stab,
        grains,
        &mut [0.0; 9],
        &mut jacobian,
    );
    for col in 0..9 {
        let (a, comp) = (col / 3, col % 3);
        let step = if comp == 2 { 1e-3 } else { 1e-6 };
        let shifted = |sign: f64| {
            let mut s = state;
            if comp == 2 {
                s.pressure[a] += sign * step;
            } else {
                s.velocity[a][comp] += sign * step;
            }
            residual_of(&tri, &s, &c, &stab, grains)
        };
        let (plus, minus) = (shifted(1.0), shifted(-1.0));
        let scale = (0..9)
            .map(|row| jacobian[row][col].abs())
            .fold(0.0, f64::max);
        for row in 0..9 {
            let fd = (plus[row] - minus[row]) / (2.0 * step);
            assert!(
                (fd - jacobian[row][col]).abs() <= 1e-6 * scale,
                "J[{row}][{col}] = {} but finite differences give {fd}",
                jacobian[row][col]
            );
        }
    }
}

/// The residual-only path is the same operations: the same bits, with and without
/// grains.
#[test]
fn the_residual_alone_has_the_systems_bits() {
    let (tri, state, c) = setup();
    let pieces = grain_pieces(c.dt);
    for grains in [None, Some(&pieces)] {
        let stab = Stabilisation::new(&tri, &state, &c, grains);
        let mut alone = [0.0; 9];
        element_residual(&tri, &state, &c, &stab, grains, &mut alone);
        let full = residual_of(&tri, &state, &c, &stab, grains);
        assert_eq!(alone.map(f64::to_bits), full.map(f64::to_bits));
    }
}

/// Fluid at rest under hydrostatic pressure (φ = 1, no bed, no grains).
#[test]
fn hydrostatic_rest_has_zero_residual() {
    let (tri, mut state, mut c) = setup();
    c.bed_grain_diameter = None;
    state.velocity = [Vec2::zeros(); 3];
    state.velocity_old = state.velocity;
    state.porosity = [1.0; 3];
    state.porosity_old = state.porosity;
    state.force = [Vec2::zeros(); 3];
    let points = [
        Vec2::new(0.0, 0.0),
        Vec2::new(0.02, 0.003),
        Vec2::new(0.004, 0.018),
    ];
    state.pressure = points.map(|x| c.density * c.gravity.dot(&x));
    let stab = Stabilisation::new(&tri, &state, &c, None);
    let r = residual_of(&tri, &state, &c, &stab, None);
    // The strong residual vanishes, so the continuity rows (Galerkin ∇·u plus PSPG)
    // are exactly zero; a sign error between ∇p and φ ρ g in PSPG would not be.
    assert!((0..3).all(|a| r[3 * a + 2].abs() < 1e-15), "{r:?}");
}
