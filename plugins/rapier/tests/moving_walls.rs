//! One rapier solve against moving walls, with hand-derived velocities (the same cases as
//! NSCD's `local_solves`): the walls' prescribed motion reaches the grains.

use sablier_framework::model::{
    GrainSpec, Grains, InertiaModel, Materials, Wall, WallMotion, WallShape,
};
use sablier_framework::{ContactProblem, ContactReport, ContactSolver, Vec2};
use sablier_rapier::RapierParams;

/// One grain of radius 1 cm and density 1000 at `position`.
fn one_grain(position: Vec2, velocity: Vec2, materials: &mut Materials) -> Grains {
    let spec = GrainSpec {
        position,
        velocity,
        omega: 0.0,
        radius: 0.01,
        density: 1000.0,
        material: "grain".into(),
        fixed: false,
    };
    let mut grains = Grains::default();
    grains.push(&spec, materials.intern("grain"), InertiaModel::Disk);
    grains
}

fn bar(from: Vec2, to: Vec2, motion: WallMotion, materials: &mut Materials) -> Wall {
    Wall {
        name: "bar".into(),
        shape: WallShape::Segment { from, to },
        material: materials.intern("bar"),
        motion,
    }
}

/// One step of 1 ms with the default parameters.
fn solve(grains: &mut Grains, walls: &[Wall], materials: &Materials) -> ContactReport {
    let params: RapierParams = toml::from_str("").unwrap();
    let mut solver = sablier_rapier::Rapier::new(params.resolve("contact.rapier", 0.01).unwrap());
    let mut report = ContactReport::default();
    solver.solve(
        ContactProblem {
            grains,
            walls,
            materials,
            dt: 1e-3,
            alert_distance: 0.01,
        },
        &mut report,
    );
    report
}

/// A grain pressed onto a belt moving at V = 0.3 m/s sticks to it: for a disk from rest
/// v = V/3 and ω r = 2V/3 (counter-clockwise), and the grain pushes the belt down and
/// drags it back by m V/3. Measured: v and the impulse to round-off, ω r 2e-5 low, and
/// the mean normal velocity over the step −2.4e-4 m/s: the soft contact lets the grain
/// sink 2.4e-7 m (2.4e-5 r) while it stops.
#[test]
fn belt_drags_a_sticking_grain() {
    let mut materials = Materials::default();
    let mut grains = one_grain(Vec2::new(0.0, 0.01), Vec2::new(0.0, -0.1), &mut materials);
    let belt = WallMotion {
        velocity: Vec2::new(0.3, 0.0),
        angular_velocity: 0.0,
        pivot: Vec2::zeros(),
    };
    let walls = [bar(
        Vec2::new(-1.0, 0.0),
        Vec2::new(1.0, 0.0),
        belt,
        &mut materials,
    )];
    materials.set_friction("grain", "bar", 10.0);
    let report = solve(&mut grains, &walls, &materials);
    let (v, omega_r) = (grains.velocity[0], grains.omega[0] * 0.01);
    assert!(v.y.abs() < 1e-3, "normal velocity {}", v.y);
    assert!((v.x - 0.1).abs() < 1e-9, "v = {}", v.x);
    assert!((omega_r - 0.2).abs() < 1e-4 * 0.2, "ω r = {omega_r}");
    let m = grains.mass[0];
    let expected = Vec2::new(-m * 0.1, -m * 0.1);
    assert!(
        (report.wall_impulse[0] - expected).norm() < 1e-9 * m,
        "impulse on the belt {:?}, expected {expected:?}",
        report.wall_impulse[0]
    );
    assert_eq!((report.contacts, report.active_contacts), (1, 1));
    assert_eq!(report.contacts_per_grain, [1]);
}

/// A frictionless bar turning at ω about a pivot off the bar hits a grain resting on it:
/// the grain leaves with the bar's normal speed at the contact point, ω (x − x_pivot).
/// A rotation about the bar's end instead would give a third of it. Measured: the
/// impulse on the bar is −m ω (x − x_pivot) to round-off (rapier's final velocity is the
/// bar's), the mean velocity over the step handed back 2.5e-4 below it (the soft contact).
#[test]
fn bar_turning_about_its_pivot_lifts_a_grain() {
    let mut materials = Materials::default();
    let mut grains = one_grain(Vec2::new(0.5, 0.01), Vec2::zeros(), &mut materials);
    let turning = WallMotion {
        velocity: Vec2::zeros(),
        angular_velocity: 0.2,
        pivot: Vec2::new(-1.0, 0.0),
    };
    let walls = [bar(
        Vec2::new(0.0, 0.0),
        Vec2::new(1.0, 0.0),
        turning,
        &mut materials,
    )];
    materials.set_friction("grain", "bar", 0.0);
    let report = solve(&mut grains, &walls, &materials);
    let v = grains.velocity[0];
    assert!(
        (v.y - 0.3).abs() < 1e-3 * 0.3,
        "v = {v:?}, expected 0.3 m/s up"
    );
    assert!(v.x.abs() < 1e-9, "frictionless: v_x = {}", v.x);
    let impulse = report.wall_impulse[0];
    assert!(
        (impulse - Vec2::new(0.0, -grains.mass[0] * 0.3)).norm() < 1e-9 * grains.mass[0],
        "the grain pushes the bar down: {impulse:?}"
    );
}

/// A non-finite velocity is not hidden: rapier disables such a body and puts it back at
/// rest, the solver hands the framework a non-finite velocity, so that the run stops.
#[test]
fn non_finite_velocity_stays_non_finite() {
    let mut materials = Materials::default();
    let mut grains = one_grain(
        Vec2::new(0.5, 0.01),
        Vec2::new(f64::NAN, 0.0),
        &mut materials,
    );
    let still = WallMotion {
        velocity: Vec2::zeros(),
        angular_velocity: 0.0,
        pivot: Vec2::zeros(),
    };
    let walls = [bar(
        Vec2::new(0.0, 0.0),
        Vec2::new(1.0, 0.0),
        still,
        &mut materials,
    )];
    materials.set_friction("grain", "bar", 0.5);
    solve(&mut grains, &walls, &materials);
    assert!(
        !grains.velocity[0].x.is_finite(),
        "v = {:?}",
        grains.velocity[0]
    );
}

/// A grain the framework marks lost leaves the rapier world: a grain moving through its
/// place afterwards meets nothing.
#[test]
fn lost_grain_leaves_the_world() {
    let mut materials = Materials::default();
    let mut grains = one_grain(Vec2::zeros(), Vec2::zeros(), &mut materials);
    let other = GrainSpec {
        position: Vec2::new(0.05, 0.0),
        velocity: Vec2::zeros(),
        omega: 0.0,
        radius: 0.01,
        density: 1000.0,
        material: "grain".into(),
        fixed: false,
    };
    grains.push(
        &other,
        materials.index("grain").unwrap(),
        InertiaModel::Disk,
    );
    materials.set_friction("grain", "grain", 0.5);
    let params: RapierParams = toml::from_str("").unwrap();
    let mut solver = sablier_rapier::Rapier::new(params.resolve("contact.rapier", 0.01).unwrap());
    let mut report = ContactReport::default();
    let mut step = |grains: &mut Grains, report: &mut ContactReport| {
        let problem = ContactProblem {
            grains,
            walls: &[],
            materials: &materials,
            dt: 1e-3,
            alert_distance: 0.01,
        };
        solver.solve(problem, report);
    };
    step(&mut grains, &mut report);
    grains.mark_lost(0);
    // Overlapping the lost grain's place and moving into it.
    grains.position[1] = Vec2::new(0.015, 0.0);
    grains.velocity[1] = Vec2::new(-1.0, 0.0);
    step(&mut grains, &mut report);
    assert_eq!(report.contacts, 0);
    assert!(
        (grains.velocity[1] - Vec2::new(-1.0, 0.0)).norm() < 1e-12,
        "{:?}",
        grains.velocity[1]
    );
}

/// A circle with grains outside is an obstacle: a grain driven into it head-on stops
/// (perfectly inelastic) and pushes it with its momentum; a drum's ring (grains inside)
/// stops a grain driven outwards the same way. Measured: the obstacle (a rapier ball) to
/// round-off in impulse, a mean velocity of 5e-5 m/s (soft contact); the ring, where the
/// grain touches two segments solved by one Gauss–Seidel iteration per substep, within
/// 0.3 % of the momentum, in velocity and impulse.
#[test]
fn circles_stop_grains_on_their_side() {
    use sablier_framework::model::CircleSide;
    let velocity = Vec2::new(0.0, -0.2);
    for (side, start, accuracy) in [
        (CircleSide::Outside, Vec2::new(0.0, 0.11), 1e-9_f64),
        (CircleSide::Inside, Vec2::new(0.0, -0.09), 1e-2),
    ] {
        let mut materials = Materials::default();
        let mut grains = one_grain(start, velocity, &mut materials);
        let walls = [Wall {
            name: "circle".into(),
            shape: WallShape::Circle {
                centre: Vec2::zeros(),
                radius: 0.1,
                side,
            },
            material: materials.intern("circle"),
            motion: WallMotion {
                velocity: Vec2::zeros(),
                angular_velocity: 0.0,
                pivot: Vec2::zeros(),
            },
        }];
        materials.set_friction("grain", "circle", 0.3);
        let report = solve(&mut grains, &walls, &materials);
        let m = grains.mass[0];
        assert!(
            grains.velocity[0].norm() < accuracy.max(1e-3) * 0.2,
            "{side:?}: v = {:?}",
            grains.velocity[0]
        );
        assert!(
            (report.wall_impulse[0] - m * velocity).norm() < accuracy * m * 0.2,
            "{side:?}: impulse {:?}",
            report.wall_impulse[0]
        );
    }
}
