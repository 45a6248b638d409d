//! Carrying the fluid over to a new mesh (`crate::remesh`): linear fields exactly,
//! the continuity residual back to round-off, and a channel flow remeshed every 10 steps
//! against the same run on a fixed mesh.

use std::collections::BTreeMap;

use crate::assembly::Fields;
use crate::boundary::{Conditions, VelocityCondition, resolve};
use crate::params::BoundarySpec;
use crate::remesh::{Continuity, NodeMap, project_divergence, remesh};
use crate::{FemSolver, FluidConstants, NewtonSettings};
use sablier_framework::Vec2;
use sablier_mesh::{GradedRectangle, Mesh, Rectangle};

fn conditions(mesh: &Mesh, boundaries: &str) -> Conditions {
    let specs: BTreeMap<String, BoundarySpec> = toml::from_str(boundaries).expect("boundaries");
    resolve(mesh, &specs, "fluid").expect("conditions")
}

fn graded(min: Vec2, max: Vec2, h: &dyn Fn(Vec2) -> f64) -> Mesh {
    let generator = GradedRectangle {
        min,
        max,
        h_min: 1e-3,
        h_max: 1.0,
    };
    generator.mesh(h).expect("a graded mesh")
}

fn fields_of(mesh: &Mesh, u: impl Fn(Vec2) -> Vec2, p: impl Fn(Vec2) -> f64) -> Fields {
    let nodes = mesh.nodes();
    Fields {
        velocity: nodes.iter().map(|&x| u(x)).collect(),
        pressure: nodes.iter().map(|&x| p(x)).collect(),
        porosity: nodes
            .iter()
            .map(|x| 0.8 + 0.05 * x.x + 0.02 * x.y)
            .collect(),
        force: vec![Vec2::zeros(); nodes.len()],
    }
}

fn solver(mesh: Mesh, boundaries: &str, fields: Fields) -> FemSolver {
    let conditions = conditions(&mesh, boundaries);
    let constants = FluidConstants {
        density: 1.0,
        viscosity: 1.0,
        gravity: Vec2::zeros(),
        bed_grain_diameter: None,
    };
    FemSolver::new(
        mesh,
        conditions,
        constants,
        NewtonSettings::default(),
        fields,
    )
    .unwrap()
}

fn lumped_volumes(mesh: &Mesh) -> Vec<f64> {
    let mut v = vec![0.0; mesh.nodes().len()];
    for (t, tri) in mesh.triangles().iter().enumerate() {
        for &a in tri {
            v[a] += mesh.area(t) / 3.0;
        }
    }
    v
}

/// A divergence-free linear velocity, a linear pressure and porosity are carried from a
/// structured mesh to a graded one exactly (to round-off), and the projection leaves the
/// velocity as it is. A linear velocity of divergence 1 is left as it is only when the
/// source ∫ N_a · 1 = V_a is given, and is moved otherwise: the source hook acts.
#[test]
fn linear_fields_are_carried_over_exactly() {
    let (min, max) = (Vec2::new(0.0, 0.0), Vec2::new(2.0, 1.0));
    let old_mesh = Rectangle::uniform(min, max, [12, 6]).mesh().unwrap();
    let u = |x: Vec2| Vec2::new(0.3 + 0.7 * x.x - 0.4 * x.y, -0.2 + 0.5 * x.x - 0.7 * x.y);
    let p = |x: Vec2| 3.0 - 2.0 * x.x + x.y;
    let boundaries = r#"
        left = { kind = "velocity", expression = ["0.3 + 0.7 * x - 0.4 * y", "-0.2 + 0.5 * x - 0.7 * y"] }
        right = { kind = "velocity", expression = ["0.3 + 0.7 * x - 0.4 * y", "-0.2 + 0.5 * x - 0.7 * y"] }
        bottom = { kind = "velocity", expression = ["0.3 + 0.7 * x - 0.4 * y", "-0.2 + 0.5 * x - 0.7 * y"] }
        top = { kind = "velocity", expression = ["0.3 + 0.7 * x - 0.4 * y", "-0.2 + 0.5 * x - 0.7 * y"] }
    "#;
    let old = solver(old_mesh.clone(), boundaries, fields_of(&old_mesh, u, p));
    let new_mesh = graded(min, max, &|x| 0.05 + 0.05 * x.x);
    let new_conditions = conditions(&new_mesh, boundaries);
    let (new, report) = remesh(&old, new_mesh, new_conditions).unwrap();
    for (k, &x) in new.mesh.nodes().iter().enumerate() {
        let f = &new.fields;
        assert!((f.velocity[k] - u(x)).norm() < 1e-13, "u at {x:?}");
        assert!((f.pressure[k] - p(x)).abs() < 1e-13, "p at {x:?}");
        let porosity = 0.8 + 0.05 * x.x + 0.02 * x.y;
        assert!((f.porosity[k] - porosity).abs() < 1e-14);
    }
    assert!(report.projection.max_change < 1e-13, "{report:?}");
    assert!(report.projection.residual_before < 1e-13, "{report:?}");

    let spreading = |x: Vec2| Vec2::new(x.x, 0.0);
    let spreading_walls = r#"
        left = { kind = "velocity", expression = ["x", "0"] }
        right = { kind = "velocity", expression = ["x", "0"] }
        bottom = { kind = "slip" }
        top = { kind = "slip" }
    "#;
    let mesh = graded(min, max, &|x| 0.04 + 0.04 * x.y);
    let conditions = conditions(&mesh, spreading_walls);
    let volumes = lumped_volumes(&mesh);
    for (source, moved) in [(Some(volumes.as_slice()), false), (None, true)] {
        let mut fields = fields_of(&mesh, spreading, p);
        let continuity = Continuity {
            grains: None,
            source,
        };
        let report = project_divergence(&mesh, &conditions, &mut fields, &continuity).unwrap();
        eprintln!("divergence 1, source {}: {report:?}", source.is_some());
        assert!(report.residual_after < 1e-13, "{report:?}");
        assert_eq!(report.max_change > 1e-3, moved, "{report:?}");
    }
}

/// The velocity of the stream function ψ = sin^k(πx) sin^k(πy) on the unit square:
/// (∂ψ/∂y, −∂ψ/∂x), divergence-free; zero on the walls for k = 2, tangential for k = 1.
fn stream(k: i32) -> impl Fn(Vec2) -> Vec2 {
    use std::f64::consts::PI;
    move |x: Vec2| {
        let (sx, sy) = ((PI * x.x).sin(), (PI * x.y).sin());
        let (cx, cy) = ((PI * x.x).cos(), (PI * x.y).cos());
        let kf = k as f64;
        let dy = kf * PI * sx.powi(k) * sy.powi(k - 1) * cy;
        let dx = kf * PI * sx.powi(k - 1) * cx * sy.powi(k);
        Vec2::new(dy, -dx)
    }
}

/// A divergence-free flow interpolated from a structured mesh onto a graded one leaves a
/// continuity residual of the interpolation error (a few 1e-3 of its terms); the
/// projection brings it to round-off (1e-13), moves the velocity by less than 3 % of its
/// size, and keeps the walls' u = 0 and the slip walls' u·n = 0 exactly.
#[test]
fn the_projection_restores_continuity() {
    let (min, max) = (Vec2::new(0.0, 0.0), Vec2::new(1.0, 1.0));
    let old = Rectangle::uniform(min, max, [40, 40]).mesh().unwrap();
    // Onto a graded mesh (B D Bᵀ definite), and onto a structured one of another size,
    // whose chequerboard of diagonals gives P1-P1 a spurious pressure mode (B D Bᵀ
    // singular: the regularised solve).
    for new in [
        graded(min, max, &|x| 0.02 + 0.03 * x.x * x.y),
        Rectangle::uniform(min, max, [27, 23]).mesh().unwrap(),
    ] {
        restores_continuity(&old, &new);
    }
}

fn restores_continuity(old: &Mesh, new: &Mesh) {
    let walls = r#"
        left = { kind = "wall" }
        right = { kind = "wall" }
        bottom = { kind = "wall" }
        top = { kind = "wall" }
    "#;
    let slip = r#"
        left = { kind = "slip" }
        right = { kind = "slip" }
        bottom = { kind = "slip" }
        top = { kind = "slip" }
    "#;
    let map = NodeMap::new(old, new.nodes());
    assert_eq!(map.outside, 0);
    for (k, boundaries) in [(2, walls), (1, slip)] {
        let u = stream(k);
        let mut fields = map.fields(&fields_of(old, &u, |_| 0.0));
        let conditions = conditions(new, boundaries);
        let report =
            project_divergence(new, &conditions, &mut fields, &Continuity::default()).unwrap();
        eprintln!("ψ = sin^{k}: {report:?}");
        let structured = new.triangles().len() == 2 * 27 * 23;
        assert_eq!(report.regularised, structured, "{report:?}");
        assert!(report.residual_before > 1e-4, "{report:?}");
        assert!(report.residual_after < 1e-13, "{report:?}");
        let speed = new.nodes().iter().map(|&x| u(x).norm()).fold(0.0, f64::max);
        assert!(report.max_change < 0.03 * speed, "{report:?}");
        for (node, condition) in conditions.velocity.iter().enumerate() {
            let v = fields.velocity[node];
            match condition {
                VelocityCondition::Fixed(g) => assert_eq!(v, *g),
                VelocityCondition::Slip(n) => assert!(v.dot(n).abs() < 1e-15),
                VelocityCondition::Free => {}
            }
        }
    }
}

const CHANNEL: &str = r#"
    left = { kind = "pressure", value = 16.0 }
    right = { kind = "pressure", value = 0.0 }
    bottom = { kind = "wall" }
    top = { kind = "wall" }
"#;

/// The outflow and the mean velocity ∫ u / |Ω| (exact for P1: ∫ N_n = V_n).
fn flux_and_mean(solver: &FemSolver) -> (f64, f64) {
    let right = solver.mesh.tag_index("right").unwrap();
    let flux = solver.boundary_fluxes()[right];
    let volumes = lumped_volumes(&solver.mesh);
    let mean: f64 = volumes
        .iter()
        .zip(&solver.fields.velocity)
        .map(|(v, u)| v * u.x)
        .sum::<f64>()
        / 2.0;
    (flux, mean)
}

/// Plane Poiseuille start-up, G = 8 Pa/m between walls 1 m apart (μ = ρ = 1: steady
/// u_max = 1 m/s, flux 2/3 m²/s after a few diffusion times H²/ν = 1 s): 40 steps of
/// dt = 0.05 s, remeshed every 10 steps onto the next of `meshes` (the first one
/// throughout when there is one). Returns (flux, mean velocity) after each step.
fn channel_run(meshes: &[Mesh]) -> Vec<(f64, f64)> {
    let first = meshes[0].clone();
    let rest = fields_of(&first, |_| Vec2::zeros(), |_| 0.0);
    let mut fluid = solver(
        first,
        CHANNEL,
        Fields {
            porosity: vec![1.0; rest.porosity.len()],
            ..rest
        },
    );
    let mut history = Vec::new();
    for step in 1..=40 {
        fluid.step(0.05).expect("a converged step");
        history.push(flux_and_mean(&fluid));
        if step % 10 == 0 && meshes.len() > 1 {
            let mesh = meshes[(step / 10) % meshes.len()].clone();
            let conditions = conditions(&mesh, CHANNEL);
            let clock = std::time::Instant::now();
            let nodes = mesh.nodes().len();
            let (next, report) = remesh(&fluid, mesh, conditions).unwrap();
            eprintln!(
                "remesh onto {nodes} nodes: {:.1} ms",
                1e3 * clock.elapsed().as_secs_f64()
            );
            assert!(report.projection.residual_after < 1e-12, "{report:?}");
            fluid = next;
        }
    }
    history
}

fn worst_relative(a: &[(f64, f64)], b: &[(f64, f64)]) -> (f64, f64) {
    a.iter().zip(b).fold((0.0, 0.0), |(f, m), (x, y)| {
        (
            f.max((x.0 - y.0).abs() / y.0.abs()),
            m.max((x.1 - y.1).abs() / y.1.abs()),
        )
    })
}

/// Remeshed every 10 steps onto a mesh of sizes varying by ±20 % (shifted), or onto
/// coarser (h = 1/32) and finer (1/48) meshes in turn, the start-up flow keeps its
/// outflow and mean velocity within 1e-3 of the same run on the fixed h = 1/40 mesh at
/// every step (measured: 4e-4 and 7e-4; the fixed h = 1/32 mesh alone differs by 6e-4).
#[test]
fn remeshing_a_channel_flow_changes_flux_and_mean_velocity_below_1e_3() {
    let (min, max) = (Vec2::new(0.0, 0.0), Vec2::new(2.0, 1.0));
    let fine = graded(min, max, &|_| 1.0 / 40.0);
    let shifted = graded(min, max, &|x| {
        (1.0 + 0.2 * (3.0 * x.x + 2.0 * x.y).sin()) / 40.0
    });
    let coarser = graded(min, max, &|_| 1.0 / 32.0);
    let finer = graded(min, max, &|_| 1.0 / 48.0);
    let reference = channel_run(std::slice::from_ref(&fine));
    for (name, meshes) in [
        ("shifted", vec![fine.clone(), shifted]),
        ("coarser/finer", vec![fine, coarser, finer]),
    ] {
        let run = channel_run(&meshes);
        let (flux, mean) = worst_relative(&run, &reference);
        eprintln!("{name}: flux {flux:.2e}, mean velocity {mean:.2e} relative");
        assert!(flux < 1e-3 && mean < 1e-3, "{name}: {flux:.2e}, {mean:.2e}");
    }
}

/// With grains, the projected velocity satisfies the coupled continuity rows as the
/// coupling itself writes them (`ElementCoupling::add_galerkin`, an independent code
/// path): Σ_T ∫ N_a ∇·u − ∇N_a · Σ_j S_j ṽ_j = 0 to round-off at every row but the pin,
/// with ṽ_j's part that moves with u, and the one driven by ∇p, both present.
#[test]
fn with_grains_the_coupled_continuity_is_restored() {
    use crate::coupling::{ElementCoupling, PieceTerms};
    use crate::element::P1Triangle;
    let (min, max) = (Vec2::new(0.0, 0.0), Vec2::new(1.0, 1.0));
    let mesh = graded(min, max, &|_| 0.08);
    let conditions = conditions(&mesh, &CHANNEL.replace("16.0", "1.0"));
    let dt = 0.01;
    let triangles: Vec<P1Triangle> = mesh
        .triangles()
        .iter()
        .map(|&t| P1Triangle::new(mesh.nodes(), t))
        .collect();
    // A piece at the centroid of every third triangle, of a light grain settling.
    let grains: Vec<ElementCoupling> = (0..triangles.len())
        .map(|t| {
            let mut e = ElementCoupling::default();
            if t % 3 == 0 {
                let piece = PieceTerms {
                    weights: [1.0 / 3.0; 3],
                    porosity: 0.7,
                    area: 0.2 * triangles[t].area,
                    volume: 0.5 * triangles[t].area,
                    gamma: 3.0,
                    inv_mass: 2.0 / triangles[t].area,
                    free_velocity: Vec2::new(0.1, -0.3),
                };
                e.add(&piece, dt);
            }
            e
        })
        .collect();
    let mut fields = fields_of(&mesh, stream(1), |x| 5.0 * x.y * x.x);
    let continuity = Continuity {
        grains: Some(&grains),
        source: None,
    };
    let report = project_divergence(&mesh, &conditions, &mut fields, &continuity).unwrap();
    eprintln!("with grains: {report:?}");
    let mut rows = vec![0.0; mesh.nodes().len()];
    let mut scale: f64 = 0.0;
    for (tri, e) in triangles.iter().zip(&grains) {
        let u = tri.nodes.map(|n| fields.velocity[n]);
        let grad_p: Vec2 = (0..3)
            .map(|a| fields.pressure[tri.nodes[a]] * tri.grad[a])
            .sum();
        let divergence: f64 = (0..3).map(|b| tri.grad[b].dot(&u[b])).sum();
        let mut residual = [0.0; 9];
        e.add_galerkin::<true>(tri, &u, grad_p, &mut residual, &mut [[0.0; 9]; 9]);
        for a in 0..3 {
            rows[tri.nodes[a]] += tri.area / 3.0 * divergence + residual[3 * a + 2];
            scale = scale.max(residual[3 * a + 2].abs());
        }
    }
    let worst = (0..rows.len())
        .filter(|&a| Some(a) != conditions.pressure_pin)
        .map(|a| rows[a].abs())
        .fold(0.0, f64::max);
    assert!(scale > 1e-3, "the grains' flux must matter: {scale}");
    assert!(
        worst < 1e-13 * scale.max(1.0),
        "coupled continuity residual {worst:.3e}"
    );
    assert!(report.residual_after < 1e-13, "{report:?}");
}
