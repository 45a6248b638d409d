//! The active-set polish against impulses known in closed form: a hyperstatic grain and
//! a sliding grain, one contact solve each from a grain that carries one step of
//! gravity. Deep columns, where the polish matters, are run as a scene in
//! `tests/stress.rs`.

use sablier_framework::model::{
    GrainSpec, Grains, InertiaModel, Materials, Wall, WallMotion, WallShape,
};
use sablier_framework::{ContactProblem, ContactReport, ContactSolver, Vec2};
use sablier_nscd::{Convergence, Nscd, NscdSettings, Polish, Sweeps};

const DT: f64 = 1e-3;
const G: f64 = 9.81;
const RADIUS: f64 = 0.005;

fn settings(polish: Polish) -> NscdSettings {
    NscdSettings {
        // 1e-4 r, the default.
        tolerance: 1e-4 * RADIUS,
        max_iterations: 1_000_000,
        relaxation: 1.0,
        warm_start: false,
        convergence: Convergence::Verified,
        polish,
        polish_interval: 50,
        far_gap: 0.0,
        sweeps: Sweeps::Forward,
        newton: false,
    }
}

fn segment(name: &str, from: Vec2, to: Vec2, materials: &mut Materials) -> Wall {
    Wall {
        name: name.into(),
        shape: WallShape::Segment { from, to },
        material: materials.intern("wall"),
        motion: WallMotion {
            velocity: Vec2::zeros(),
            angular_velocity: 0.0,
            pivot: Vec2::zeros(),
        },
    }
}

/// Touching disks of the given densities stacked on a floor at y = 0, falling at g dt.
fn column(densities: &[f64], materials: &mut Materials) -> Grains {
    let material = materials.intern("grain");
    let mut grains = Grains::default();
    for (k, &density) in densities.iter().enumerate() {
        let spec = GrainSpec {
            position: Vec2::new(0.0, RADIUS * (1 + 2 * k) as f64),
            velocity: Vec2::new(0.0, -G * DT),
            omega: 0.0,
            radius: RADIUS,
            density,
            material: "grain".into(),
            fixed: false,
        };
        grains.push(&spec, material, InertiaModel::Disk);
    }
    grains
}

fn solve(
    solver: &mut Nscd,
    grains: &mut Grains,
    walls: &[Wall],
    materials: &Materials,
) -> ContactReport {
    let mut report = ContactReport::default();
    let problem = ContactProblem {
        grains,
        walls,
        materials,
        dt: DT,
        alert_distance: 0.1 * RADIUS,
    };
    solver.solve(problem, &mut report);
    assert!(report.converged, "residual {:?}", report.residual);
    report
}

/// A disk in a 90° V-groove that also touches a floor: three contacts carry it, so
/// the impulses are not unique (W is singular). The polish must still return a valid
/// set: the walls together carry m g dt straight up and the grain stops.
#[test]
fn hyperstatic_grain_in_a_groove_comes_to_rest() {
    let mut materials = Materials::default();
    materials.set_friction("grain", "wall", 0.5);
    let mut grains = column(&[2500.0], &mut materials);
    let centre = grains.position[0];
    let mut walls = vec![segment(
        "floor",
        Vec2::new(-1.0, 0.0),
        Vec2::new(1.0, 0.0),
        &mut materials,
    )];
    for (name, side) in [("left", 1.0), ("right", -1.0)] {
        let normal = Vec2::new(side, 1.0).normalize();
        let touch = centre - RADIUS * normal;
        let along = Vec2::new(-normal.y, normal.x);
        walls.push(segment(
            name,
            touch - 2.0 * RADIUS * along,
            touch + 2.0 * RADIUS * along,
            &mut materials,
        ));
    }
    let mut solver = Nscd::new(settings(Polish::Always));
    let report = solve(&mut solver, &mut grains, &walls, &materials);
    assert_eq!(
        solver.polished_solves(),
        1,
        "the polish's impulses were refused"
    );
    let weight = grains.mass[0] * G * DT;
    let total: Vec2 = report.wall_impulse.iter().sum();
    assert!(
        (total.y + weight).abs() < 1e-9 * weight,
        "walls carry {total:?}"
    );
    assert!(
        total.x.abs() < 1e-9 * weight,
        "net sideways impulse {total:?}"
    );
    assert!(
        grains.velocity[0].norm() < 1e-12,
        "velocity {:?}",
        grains.velocity[0]
    );
    assert!(
        grains.omega[0].abs() * RADIUS < 1e-12,
        "spin {}",
        grains.omega[0]
    );
}

/// A disk on a 30° slope with μ = 0.1: it slides with p_t = μ p_n, the normal
/// velocity cancelled and the slope velocity g dt (sin θ − μ cos θ).
#[test]
fn grain_on_a_steep_slope_slides_with_coulomb_impulse() {
    let mut materials = Materials::default();
    materials.set_friction("grain", "wall", 0.1);
    let theta = 30f64.to_radians();
    let (along, normal) = (
        Vec2::new(theta.cos(), -theta.sin()),
        Vec2::new(theta.sin(), theta.cos()),
    );
    let material = materials.intern("grain");
    let mut grains = Grains::default();
    let spec = GrainSpec {
        position: RADIUS * normal,
        velocity: Vec2::new(0.0, -G * DT),
        omega: 0.0,
        radius: RADIUS,
        density: 2500.0,
        material: "grain".into(),
        fixed: false,
    };
    // Sticking would take p_t = m g dt sin θ / (1 + 5/2) (sphere, a = 2/5), above μ p_n.
    grains.push(&spec, material, InertiaModel::Sphere);
    let slope = segment("slope", -along, along, &mut materials);
    let mut solver = Nscd::new(settings(Polish::Always));
    solve(&mut solver, &mut grains, &[slope], &materials);
    assert_eq!(
        solver.polished_solves(),
        1,
        "the polish's impulses were refused"
    );
    let v = grains.velocity[0];
    let expected = G * DT * (theta.sin() - 0.1 * theta.cos());
    assert!(
        v.dot(&normal).abs() < 1e-15,
        "normal velocity {}",
        v.dot(&normal)
    );
    assert!(
        (v.dot(&along) - expected).abs() < 1e-14,
        "slope velocity {} against {expected}",
        v.dot(&along)
    );
}
