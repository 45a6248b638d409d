//! Single-contact solves against hand-derived impulses.

use sablier_framework::model::{
    GrainSpec, Grains, InertiaModel, Materials, Wall, WallMotion, WallShape,
};
use sablier_framework::{ContactProblem, ContactReport, ContactSolver, Vec2};
use sablier_nscd::{Convergence, Nscd, NscdSettings, Polish, Sweeps};

/// A grain of density 1000 and material "grain".
fn grain(position: Vec2, radius: f64, velocity: Vec2) -> GrainSpec {
    GrainSpec {
        position,
        velocity,
        omega: 0.0,
        radius,
        density: 1000.0,
        material: "grain".into(),
        fixed: false,
    }
}

fn grains_of(specs: &[GrainSpec], materials: &mut Materials, inertia: InertiaModel) -> Grains {
    let mut grains = Grains::default();
    let material = materials.intern("grain");
    for spec in specs {
        grains.push(spec, material, inertia);
    }
    grains
}

fn settings(convergence: Convergence, far_gap: f64) -> NscdSettings {
    NscdSettings {
        tolerance: 1e-12,
        max_iterations: 100,
        relaxation: 1.0,
        warm_start: false,
        convergence,
        polish: Polish::Off,
        polish_interval: 50,
        far_gap,
        sweeps: Sweeps::Forward,
        newton: false,
    }
}

/// One solve to round-off (dt = 1 ms, alert distance 1 cm).
fn solve(grains: &mut Grains, walls: &[Wall], materials: &Materials) -> ContactReport {
    let settings = settings(Convergence::Verified, f64::INFINITY);
    solve_with(settings, grains, walls, materials)
}

fn solve_with(
    settings: NscdSettings,
    grains: &mut Grains,
    walls: &[Wall],
    materials: &Materials,
) -> ContactReport {
    let mut solver = Nscd::new(settings);
    let mut report = ContactReport::default();
    let problem = ContactProblem {
        grains,
        walls,
        materials,
        dt: 1e-3,
        alert_distance: 0.01,
    };
    solver.solve(problem, &mut report);
    assert!(report.converged);
    report
}

/// A grain pressed onto a belt moving at V sticks to it: the contact point moves at V.
/// For a disk (a = 1/2) from rest, p_t = m V a / (1 + a): v = V/3, and the friction
/// force at the bottom spins the grain counter-clockwise, ω r = +2V/3.
#[test]
fn moving_wall_drags_a_sticking_grain() {
    let mut materials = Materials::default();
    let spec = grain(Vec2::new(0.0, 0.01), 0.01, Vec2::new(0.0, -0.1));
    let mut grains = grains_of(&[spec], &mut materials, InertiaModel::Disk);
    let belt = Wall {
        name: "belt".into(),
        shape: WallShape::Segment {
            from: Vec2::new(-1.0, 0.0),
            to: Vec2::new(1.0, 0.0),
        },
        material: materials.intern("belt"),
        motion: WallMotion {
            velocity: Vec2::new(0.3, 0.0),
            angular_velocity: 0.0,
            pivot: Vec2::zeros(),
        },
    };
    materials.set_friction("grain", "belt", 10.0);
    let report = solve(&mut grains, &[belt], &materials);
    let (v, omega_r) = (grains.velocity[0], grains.omega[0] * 0.01);
    assert!(v.y.abs() < 1e-15, "normal velocity cancelled: {}", v.y);
    assert!((v.x - 0.1).abs() < 1e-12, "v = {}", v.x);
    assert!((omega_r - 0.2).abs() < 1e-12, "ω r = {omega_r}");
    // The contact point (the bottom of the grain) moves with the belt: v + ω ẑ × (−r ŷ).
    assert!((v.x + omega_r - 0.3).abs() < 1e-12);
    // The grain pushes the belt down and drags it back.
    let m = 1000.0 * std::f64::consts::PI * 1e-4;
    assert!((report.wall_impulse[0] - Vec2::new(-m * 0.1, -m * 0.1)).norm() < 1e-12);
}

/// A contact left out of the sweeps (no impulse, 2 mm end-of-step gap at the start,
/// above `far_gap`) that an impact closes is taken in. Grain A hits B at 10 m/s and B
/// is pushed 5 mm towards C in 1 ms: with equal masses, the least-energy solution
/// keeps A with B (v_A = v_B) and closes B–C exactly (v_B − v_C = 2 mm / dt), so
/// v_A = v_B = 4 and v_C = 2 m/s. Left out, C would stay at rest inside B. (Both sweep
/// orders: the grains share a cell row, so the backward sweep meets them in reverse.)
#[test]
fn a_far_contact_closed_by_an_impact_is_taken_in() {
    let cases = [Convergence::Local, Convergence::Verified]
        .into_iter()
        .flat_map(|c| [Sweeps::Forward, Sweeps::Symmetric].map(|s| (c, s)));
    for (convergence, sweeps) in cases {
        for far_gap in [0.0, 1e-3, f64::INFINITY] {
            let mut materials = Materials::default();
            let specs = [
                grain(Vec2::new(-0.02, 0.0), 0.01, Vec2::new(10.0, 0.0)),
                grain(Vec2::new(0.0, 0.0), 0.01, Vec2::zeros()),
                grain(Vec2::new(0.022, 0.0), 0.01, Vec2::zeros()),
            ];
            let mut grains = grains_of(&specs, &mut materials, InertiaModel::Disk);
            materials.set_friction("grain", "grain", 0.5);
            let settings = NscdSettings {
                sweeps,
                ..settings(convergence, far_gap)
            };
            solve_with(settings, &mut grains, &[], &materials);
            let v: Vec<f64> = grains.velocity.iter().map(|v| v.x).collect();
            let expected = [4.0, 4.0, 2.0];
            for (k, (v, e)) in v.iter().zip(expected).enumerate() {
                assert!(
                    (v - e).abs() < 1e-8,
                    "{convergence:?}, {sweeps:?}, far_gap {far_gap}: grain {k} at {v} m/s, not {e}"
                );
            }
        }
    }
}

/// Two equal grains approaching head-on stop (perfectly inelastic), and a sliding
/// contact carries μ p_n, not μ δv_n.
#[test]
fn head_on_grains_stop_and_sliding_impulse_is_mu_pn() {
    let mut materials = Materials::default();
    let specs = [
        grain(Vec2::new(-0.01, 0.0), 0.01, Vec2::new(1.0, 0.5)),
        grain(Vec2::new(0.01, 0.0), 0.01, Vec2::new(-1.0, -0.5)),
    ];
    let mut grains = grains_of(&specs, &mut materials, InertiaModel::Sphere);
    materials.set_friction("grain", "grain", 0.1);
    solve(&mut grains, &[], &materials);
    // p_n = m_i m_j / (m_i + m_j) · 2 = m; sliding p_t = μ m reduces each v_y by μ.
    assert!(grains.velocity[0].x.abs() < 1e-12 && grains.velocity[1].x.abs() < 1e-12);
    assert!(
        (grains.velocity[0].y - 0.4).abs() < 1e-12,
        "v_y = {}",
        grains.velocity[0].y
    );
    assert!((grains.velocity[1].y + 0.4).abs() < 1e-12);
    // Spin-up −r Δp_t / I on both grains (same sign: they roll against each other).
    let spin = -0.01 * 0.1 * grains.mass[0] * grains.inv_inertia[0];
    assert!((grains.omega[0] - grains.omega[1]).abs() < 1e-12);
    assert!((grains.omega[0].abs() - spin.abs()).abs() < 1e-9);
}

/// Unequal grains in a sliding contact: each spins up by −r Δp_t / I with its own
/// radius and inertia (the printed algorithm divides both by r_j), and the impulse is
/// μ p_n with p_n = m_i m_j / (m_i + m_j) times the approach speed.
#[test]
fn unequal_grains_spin_up_with_their_own_radius() {
    let mut materials = Materials::default();
    let (r_small, r_large, mu) = (0.01, 0.02, 0.2);
    let specs = [
        grain(Vec2::new(-r_small, 0.0), r_small, Vec2::new(1.0, 1.0)),
        grain(Vec2::new(r_large, 0.0), r_large, Vec2::zeros()),
    ];
    let mut grains = grains_of(&specs, &mut materials, InertiaModel::Disk);
    materials.set_friction("grain", "grain", mu);
    let (m_i, m_j) = (grains.mass[0], grains.mass[1]);
    solve(&mut grains, &[], &materials);
    let p_t = mu * m_i * m_j / (m_i + m_j);
    // Sliding: the impulse that would stop the slip, 1 m/s / W_tt, exceeds μ p_n.
    assert!(1.0 / (3.0 / m_i + 3.0 / m_j) > p_t);
    // Friction opposes the upward slip of grain i: it pushes i down and j up.
    assert!((grains.velocity[0].y - (1.0 - p_t / m_i)).abs() < 1e-12);
    assert!((grains.velocity[1].y - p_t / m_j).abs() < 1e-12);
    for (k, r, m) in [(0, r_small, m_i), (1, r_large, m_j)] {
        let expected = r * p_t / (0.5 * m * r * r);
        let omega = grains.omega[k].abs();
        assert!(
            (omega - expected).abs() < 1e-9 * expected,
            "grain {k}: ω = {omega}, expected {expected}"
        );
    }
    // ω = 2 p_t / (m r) ∝ 1/r³ for disks of one density.
    assert!((grains.omega[0] / grains.omega[1]).abs() > 7.99);
}
