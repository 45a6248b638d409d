//! The grain projection (`crate::projection`) against an independent computation
//! of ∫_disk φ_n (`projection/reference.rs`: chords and adaptive Gauss–Kronrod), and its
//! geometry: conservation, clipping at walls, point location, degenerate disks.

mod reference;

use std::f64::consts::PI;

use crate::projection::{GrainPieces, Projection, ProjectionMode};
use reference::{gauss_kronrod, reference_moments, reference_nodal};
use sablier_framework::Vec2;
use sablier_mesh::{Disk, Mesh, Rectangle};

/// Max |s_n − reference_n| / (π r²) of a mode's nodal solid volume for one disk, and
/// (Σ_n s_n, Σ_j S_j, reference area inside the mesh).
fn nodal_error(mesh: &Mesh, c: Vec2, r: f64, mode: ProjectionMode) -> (f64, [f64; 3]) {
    let projection = Projection::from_mesh(mesh);
    let mut pieces = GrainPieces::new();
    projection.project(&[c], &[r], mode, &mut pieces);
    assert!(pieces.outside().is_empty(), "centre {c:?} inside the mesh");
    let mut solid = vec![0.0; mesh.nodes().len()];
    projection.nodal_solid_volume(&pieces, &mut solid);
    let (reference, inside) = reference_nodal(mesh, c, r);
    let error = solid
        .iter()
        .zip(&reference)
        .map(|(s, e)| (s - e).abs())
        .fold(0.0, f64::max);
    let sums = [solid.iter().sum(), pieces.grain_area(0), inside];
    (error / (PI * r * r), sums)
}

struct Xorshift(u64);

impl Xorshift {
    /// Uniform in [0, 1).
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn structured() -> Mesh {
    Rectangle::uniform(Vec2::zeros(), Vec2::new(1.0, 1.0), [8, 8])
        .mesh()
        .unwrap()
}

/// The 8 × 8 square with its interior nodes moved by up to ±0.25 h in x and y.
fn perturbed() -> Mesh {
    let square = structured();
    let mut rng = Xorshift(0x9e3779b97f4a7c15);
    let h = 0.125;
    let on_side = |x: f64| x == 0.0 || x == 1.0;
    let nodes = square
        .nodes()
        .iter()
        .map(|&p| {
            if on_side(p.x) || on_side(p.y) {
                p
            } else {
                p + 0.5 * h * Vec2::new(rng.next() - 0.5, rng.next() - 0.5)
            }
        })
        .collect();
    let (triangles, boundary) = (square.triangles().to_vec(), square.boundary().to_vec());
    Mesh::new(nodes, triangles, boundary, square.tags().to_vec()).unwrap()
}

/// A Delaunay mesh (spade) of a disk of radius 0.5, edge length 0.12: irregular.
fn delaunay() -> Mesh {
    let disk = Disk {
        centre: Vec2::new(0.5, 0.5),
        radius: 0.5,
        size: 0.12,
    };
    disk.mesh().unwrap()
}

/// Disks that straddle an edge, a vertex and a wall of `mesh`, with a name each.
fn straddling_disks(mesh: &Mesh) -> Vec<(&'static str, Vec2, f64)> {
    let nodes = mesh.nodes();
    let mid = Vec2::new(0.5, 0.5);
    let near = |p: Vec2| {
        let t = mesh.triangles().iter().min_by(|s, t| {
            let d = |t: &[usize; 3]| (t.map(|n| nodes[n]).iter().sum::<Vec2>() / 3.0 - p).norm();
            d(s).total_cmp(&d(t))
        });
        t.unwrap().map(|n| nodes[n])
    };
    let t = near(mid);
    let edge_middle = 0.5 * (t[0] + t[1]);
    let wall = mesh
        .boundary()
        .iter()
        .map(|e| e.nodes.map(|n| nodes[n]))
        .min_by(|a, b| {
            (a[0] - Vec2::new(0.4, 0.0))
                .norm()
                .total_cmp(&(b[0] - Vec2::new(0.4, 0.0)).norm())
        })
        .unwrap();
    let wall_middle = 0.5 * (wall[0] + wall[1]);
    let tangent = (wall[1] - wall[0]).normalize();
    let mut inward = Vec2::new(-tangent.y, tangent.x);
    if inward.dot(&(mid - wall_middle)) < 0.0 {
        inward = -inward;
    }
    let h = (t[1] - t[0]).norm();
    vec![
        (
            "edge, small",
            edge_middle + 0.01 * h * Vec2::new(0.3, 0.7),
            0.3 * h,
        ),
        ("edge, large", edge_middle, 1.7 * h),
        ("vertex", t[2] + Vec2::new(0.013, -0.007) * h, 0.45 * h),
        ("wall", wall_middle + 0.3 * 0.4 * h * inward, 0.4 * h),
        ("wall, large", wall_middle + 0.5 * h * inward, 1.3 * h),
    ]
}

#[test]
fn gauss_kronrod_is_exact_for_polynomials_to_degree_22() {
    let f = |x: f64| [x.powi(22), x.powi(13), x.powi(2), 1.0];
    let (k, g) = gauss_kronrod(&f, 0.0, 1.0);
    assert!((k[0] - 1.0 / 23.0).abs() < 1e-15 && (g[1] - 1.0 / 14.0).abs() < 1e-15);
    assert!((k[2] - 1.0 / 3.0).abs() < 1e-15 && (k[3] - 1.0).abs() < 1e-15);
}

#[test]
fn exact_nodal_integrals_match_the_chord_quadrature() {
    for (name, mesh) in [
        ("structured", structured()),
        ("perturbed", perturbed()),
        ("delaunay", delaunay()),
    ] {
        for (case, c, r) in straddling_disks(&mesh) {
            let (error, [nodal_sum, piece_sum, inside]) =
                nodal_error(&mesh, c, r, ProjectionMode::Exact);
            eprintln!("{name} / {case}: max |s_n − ref| / πr² = {error:.2e}");
            assert!(error < 1e-10, "{name} / {case}: {error:e}");
            // Conservation: Σ_n s_n = Σ_j S_j = the disk's area inside the mesh.
            assert!(
                (nodal_sum - piece_sum).abs() < 1e-14 * piece_sum,
                "{name} / {case}"
            );
            assert!(
                (piece_sum - inside).abs() < 1e-12 * inside,
                "{name} / {case}"
            );
        }
    }
}

#[test]
fn centroid_mode_fails_the_same_check() {
    for (name, mesh) in [
        ("structured", structured()),
        ("perturbed", perturbed()),
        ("delaunay", delaunay()),
    ] {
        for (case, c, r) in straddling_disks(&mesh) {
            let (error, _) = nodal_error(&mesh, c, r, ProjectionMode::Centroid);
            eprintln!("{name} / {case}: centroid mode error / πr² = {error:.2e}");
            assert!(error > 1e-3, "{name} / {case}: {error:e}");
        }
    }
}

#[test]
fn porosity_deficit_conserves_the_solid_area() {
    let mesh = perturbed();
    let projection = Projection::from_mesh(&mesh);
    let mut rng = Xorshift(7);
    let (positions, radii): (Vec<Vec2>, Vec<f64>) = (0..200)
        .map(|_| (Vec2::new(rng.next(), rng.next()), 0.01 + 0.1 * rng.next()))
        .unzip();
    let mut pieces = GrainPieces::new();
    projection.project(&positions, &radii, ProjectionMode::Exact, &mut pieces);
    let mut porosity = vec![0.0; mesh.nodes().len()];
    projection.porosity(&pieces, &mut porosity);
    let deficit: f64 = porosity
        .iter()
        .zip(projection.nodal_volume())
        .map(|(e, v)| (1.0 - e) * v)
        .sum();
    let solid: f64 = pieces.pieces().iter().map(|p| p.area).sum();
    assert!(
        (deficit - solid).abs() < 1e-13 * solid,
        "{deficit} vs {solid}"
    );
    let total: f64 = projection.nodal_volume().iter().sum();
    assert!((total - 1.0).abs() < 1e-14, "Σ V_n = |Ω| = 1: {total}");
}

#[test]
fn areas_add_to_the_disk_or_to_the_disk_less_its_segment_beyond_a_wall() {
    let mesh = perturbed();
    let projection = Projection::from_mesh(&mesh);
    let mut pieces = GrainPieces::new();
    let mut rng = Xorshift(11);
    for _ in 0..100 {
        let r = 0.005 + 0.2 * rng.next();
        let c = Vec2::new(0.25, 0.25) + 0.5 * Vec2::new(rng.next(), rng.next());
        projection.project(&[c], &[r], ProjectionMode::Exact, &mut pieces);
        let full = PI * r * r;
        assert!(
            (pieces.grain_area(0) - full).abs() < 1e-12 * full,
            "r {r}, c {c:?}"
        );
        // Straddling the wall y = 0 at depth d: the segment beyond has area
        // r² acos(d/r) − d √(r² − d²).
        let d = 0.95 * r * rng.next();
        let c = Vec2::new(0.3 + 0.4 * rng.next(), d);
        projection.project(&[c], &[r], ProjectionMode::Exact, &mut pieces);
        let segment = r * r * (d / r).acos() - d * (r * r - d * d).sqrt();
        let error = (pieces.grain_area(0) - (full - segment)).abs();
        assert!(error < 1e-12 * full, "r {r}, d {d}: {error:e}");
    }
}

#[test]
fn point_location_agrees_with_a_scan() {
    let graded = Rectangle {
        grading: [3.0, 2.0],
        ..Rectangle::uniform(Vec2::zeros(), Vec2::new(1.0, 1.0), [30, 20])
    };
    for mesh in [perturbed(), delaunay(), graded.mesh().unwrap()] {
        let projection = Projection::from_mesh(&mesh);
        let grid = projection.grid();
        let scan = |p: Vec2| -> Vec<usize> {
            (0..grid.triangle_count())
                .filter(|&t| grid.triangle_contains(t, p))
                .collect()
        };
        let mut rng = Xorshift(3);
        let mut points: Vec<Vec2> = (0..4000)
            .map(|_| Vec2::new(1.4 * rng.next() - 0.2, 1.4 * rng.next() - 0.2))
            .collect();
        for tri in mesh.triangles() {
            let [a, b, _] = tri.map(|n| mesh.nodes()[n]);
            points.extend([a, a + rng.next() * (b - a)]); // vertices and points on edges
        }
        // 40-50 % of the random points fall in the mesh, and every vertex and edge point;
        // most of these lie in two triangles or more.
        let (mut inside, mut on_several) = (0, 0);
        for p in points {
            let found = scan(p);
            match projection.locate(p) {
                Some(t) => assert!(found.contains(&t), "{p:?}: {t} not in {found:?}"),
                None => assert!(found.is_empty(), "{p:?} missed, in {found:?}"),
            }
            inside += usize::from(!found.is_empty());
            on_several += usize::from(found.len() > 1);
        }
        assert!(
            inside > 1000 + 2 * mesh.triangles().len() && on_several > mesh.triangles().len(),
            "{inside} inside, {on_several} on edges"
        );
    }
}

#[test]
fn box_queries_hold_every_overlapping_triangle_once() {
    let mesh = delaunay();
    let projection = Projection::from_mesh(&mesh);
    let mut rng = Xorshift(5);
    let mut found = Vec::new();
    for _ in 0..500 {
        let (c, r) = (Vec2::new(rng.next(), rng.next()), 0.3 * rng.next().powi(2));
        projection
            .grid()
            .triangles_overlapping_box(c.add_scalar(-r), c.add_scalar(r), &mut found);
        let mut unique = found.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(unique.len(), found.len(), "duplicates");
        for (t, tri) in mesh.triangles().iter().enumerate() {
            let m = reference_moments(tri.map(|n| mesh.nodes()[n]), c, r);
            assert!(
                m[0] == 0.0 || found.contains(&t),
                "triangle {t} overlaps the disk"
            );
        }
    }
}

#[test]
fn piece_basis_interpolates_the_centroid() {
    let mesh = delaunay();
    let projection = Projection::from_mesh(&mesh);
    let mut pieces = GrainPieces::new();
    projection.project(
        &[Vec2::new(0.43, 0.61)],
        &[0.2],
        ProjectionMode::Exact,
        &mut pieces,
    );
    assert!(pieces.of_grain(0).len() > 5);
    for piece in pieces.of_grain(0) {
        let basis = projection.piece_basis(piece);
        let x: Vec2 = (0..3)
            .map(|a| basis.values[a] * mesh.nodes()[basis.nodes[a]])
            .sum();
        assert!((x - piece.centroid).norm() < 1e-15);
        assert!(
            basis
                .values
                .iter()
                .all(|&w| (-1e-12..=1.0 + 1e-12).contains(&w))
        );
        assert!(basis.gradients.iter().sum::<Vec2>().norm() < 1e-12);
    }
}

#[test]
fn outside_grains_are_reported_and_get_no_piece() {
    let mesh = structured();
    let projection = Projection::from_mesh(&mesh);
    let mut pieces = GrainPieces::new();
    let positions = [
        Vec2::new(0.5, 0.5),
        Vec2::new(-0.01, 0.5),
        Vec2::new(0.3, 1.2),
        Vec2::new(1.0, 1.0),
        Vec2::new(f64::NAN, 0.5),
        Vec2::new(0.5, 0.5),
    ];
    let radii = [0.05, 0.05, 0.05, 0.05, 0.05, f64::NAN];
    for mode in [ProjectionMode::Exact, ProjectionMode::Centroid] {
        projection.project(&positions, &radii, mode, &mut pieces);
        assert_eq!(pieces.outside(), [1, 2, 4], "{mode:?}");
        assert!(pieces.of_grain(1).is_empty() && pieces.of_grain(2).is_empty());
        assert!(
            !pieces.of_grain(3).is_empty(),
            "a centre on a corner is inside"
        );
        assert!(pieces.of_grain(5).is_empty(), "a NaN radius gives no piece");
        assert_eq!(pieces.grain_count(), 6);
    }
}

#[test]
fn degenerate_disks_give_finite_pieces() {
    let mesh = perturbed();
    let projection = Projection::from_mesh(&mesh);
    let mut pieces = GrainPieces::new();
    let vertex = mesh.nodes()[40];
    let edge_mid = 0.5 * (mesh.nodes()[40] + mesh.nodes()[41]);
    let cases = [
        (vertex, 1e-14),
        (vertex, 1e-250),
        (edge_mid, 1e-300),
        (vertex + Vec2::new(0.1, 0.0), 0.1), // passes through a vertex
        (Vec2::new(0.5, 0.5), 10.0),         // covers the whole mesh
        (Vec2::new(0.0, 0.0), 0.02),         // centred on a corner: a quarter inside
    ];
    let (positions, radii): (Vec<Vec2>, Vec<f64>) = cases.iter().copied().unzip();
    projection.project(&positions, &radii, ProjectionMode::Exact, &mut pieces);
    assert!(pieces.outside().is_empty());
    for p in pieces.pieces() {
        assert!(p.area.is_finite() && p.area > 0.0 && p.centroid.iter().all(|x| x.is_finite()));
    }
    assert!(
        (pieces.grain_area(4) - 1.0).abs() < 1e-12,
        "the whole square"
    );
    assert!((pieces.grain_area(5) - PI * 0.02 * 0.02 / 4.0).abs() < 1e-12 * 0.02 * 0.02);
    let mut porosity = vec![0.0; mesh.nodes().len()];
    projection.porosity(&pieces, &mut porosity);
    assert!(porosity.iter().all(|e| e.is_finite()));
}

/// This thread's time on a CPU (ns), from the scheduler: the machine is shared, and
/// wall time counts the other jobs' turns too.
fn cpu_nanos() -> f64 {
    let stat = std::fs::read_to_string("/proc/thread-self/schedstat").unwrap_or_default();
    stat.split_whitespace()
        .next()
        .and_then(|t| t.parse().ok())
        .unwrap_or(f64::NAN)
}

/// Median wall time (µs) of `f` over 21 runs after a warm-up, and its mean on-CPU time
/// (µs) over as many runs as fill 0.3 s (the scheduler's count advances by ticks).
fn median_micros(mut f: impl FnMut()) -> (f64, f64) {
    f();
    let mut wall: Vec<f64> = (0..21)
        .map(|_| {
            let start = std::time::Instant::now();
            f();
            start.elapsed().as_secs_f64() * 1e6
        })
        .collect();
    wall.sort_by(f64::total_cmp);
    let runs = (0.3e6 / wall[10]).ceil().max(1.0) as usize;
    let cpu_start = cpu_nanos();
    (0..runs).for_each(|_| f());
    (wall[10], (cpu_nanos() - cpu_start) * 1e-3 / runs as f64)
}

/// Not a timed test: `cargo test --release -p sablier-fem --lib tests::projection -- --ignored
/// --nocapture` prints the cost of a projection at the falling cloud's sizes (3500 grains
/// of 25 µm in a cloud of 3.3 mm, triangles of 1.5 mm) and with grains as large as
/// the triangles.
#[test]
#[ignore]
fn projection_cost() {
    let mesh = Rectangle::uniform(Vec2::zeros(), Vec2::new(0.1, 0.1125), [67, 75])
        .mesh()
        .unwrap();
    let mut projection = None;
    let build = median_micros(|| projection = Some(Projection::from_mesh(&mesh)));
    let projection = projection.unwrap();
    eprintln!(
        "{} triangles: Projection::new {build:.0?} µs (wall, on-CPU)",
        mesh.triangles().len()
    );
    let mut rng = Xorshift(17);
    let centre = Vec2::new(0.05, 0.08);
    let cloud: Vec<Vec2> = (0..3500)
        .map(|_| {
            let (rho, angle) = (3.3e-3 * rng.next().sqrt(), 2.0 * PI * rng.next());
            centre + rho * Vec2::new(angle.cos(), angle.sin())
        })
        .collect();
    let spread: Vec<Vec2> = (0..3500)
        .map(|_| Vec2::new(0.005 + 0.09 * rng.next(), 0.005 + 0.1 * rng.next()))
        .collect();
    let (mut pieces, mut porosity) = (GrainPieces::new(), vec![0.0; mesh.nodes().len()]);
    for (name, positions, radius) in [
        ("cloud, r = 25 µm", &cloud, 25e-6),
        ("spread, r = 1.5 mm", &spread, 1.5e-3),
    ] {
        let radii = vec![radius; positions.len()];
        for mode in [ProjectionMode::Exact, ProjectionMode::Centroid] {
            let project =
                median_micros(|| projection.project(positions, &radii, mode, &mut pieces));
            let eps = median_micros(|| projection.porosity(&pieces, &mut porosity));
            let count = pieces.pieces().len();
            eprintln!(
                "{name}, {mode:?}: project {project:.0?} µs ({count} pieces), porosity {eps:.0?} µs"
            );
        }
    }
}
