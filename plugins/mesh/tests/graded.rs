//! The graded rectangle against its size field: edge lengths, angles, tags, and MigFlow's
//! cloud mesh (1.5 mm within 1 cm of the grains, 15 mm elsewhere, box 0.1 × 2 m).

mod common;

use std::time::Instant;

use common::*;
use sablier_framework::Vec2;
use sablier_mesh::size::{GrainDistance, GrainSizeField};
use sablier_mesh::{GenerateError, GradedRectangle, Mesh};

/// Every edge's length over h at its midpoint: (mean, 5th and 95th percentiles, min, max).
fn size_ratios(mesh: &Mesh, h: &dyn Fn(Vec2) -> f64) -> (f64, f64, f64, f64, f64) {
    let mut ratios = Vec::new();
    for t in mesh.triangles() {
        for k in 0..3 {
            let (a, b) = (mesh.nodes()[t[k]], mesh.nodes()[t[(k + 1) % 3]]);
            ratios.push((b - a).norm() / h(0.5 * (a + b)));
        }
    }
    let min = ratios.iter().copied().fold(f64::INFINITY, f64::min);
    let max = ratios.iter().copied().fold(0.0, f64::max);
    let (mean, p5, p95) = spread(ratios);
    (mean, p5, p95, min, max)
}

/// A side: its tag, where it lies, the coordinate that places it, its length.
type Side = (&'static str, f64, fn(Vec2) -> f64, f64);

/// What every graded mesh must be: positive triangles filling the rectangle, angles of at
/// least 28°, and boundary edges on their own side covering it exactly.
fn check_rectangle(mesh: &Mesh, min: Vec2, max: Vec2) {
    let extent = max - min;
    let area = total_area(mesh);
    assert!(
        (area - extent.x * extent.y).abs() < 1e-12 * extent.x * extent.y,
        "area {area}"
    );
    let worst = (0..mesh.triangles().len())
        .map(|t| min_angle(mesh, t))
        .fold(180.0, f64::min);
    assert!(worst >= 28.0, "smallest angle {worst}°");
    assert!(domain_is_on_the_left(mesh));
    let tol = 1e-12 * extent.amax();
    let sides: [Side; 4] = [
        ("bottom", min.y, |p| p.y, extent.x),
        ("right", max.x, |p| p.x, extent.y),
        ("top", max.y, |p| p.y, extent.x),
        ("left", min.x, |p| p.x, extent.y),
    ];
    for (tag, at, coordinate, length) in sides {
        let mut total = 0.0;
        for [a, b] in edges_tagged(mesh, tag) {
            assert!(
                (coordinate(a) - at).abs() <= tol && (coordinate(b) - at).abs() <= tol,
                "{tag} edge {a:?}–{b:?} is off its side"
            );
            total += (b - a).norm();
        }
        assert!(
            (total - length).abs() < 1e-12 * length,
            "{tag}: {total} of {length}"
        );
    }
}

#[test]
fn a_uniform_field_gives_edges_of_its_size() {
    let (min, max) = (Vec2::new(-0.5, 0.0), Vec2::new(1.5, 1.0));
    let generator = GradedRectangle {
        min,
        max,
        h_min: 0.01,
        h_max: 0.2,
    };
    let h = |_: Vec2| 0.04;
    let mesh = generator.mesh(&h).unwrap();
    check_rectangle(&mesh, min, max);
    let (mean, p5, p95, lo, hi) = size_ratios(&mesh, &h);
    eprintln!(
        "uniform: {} triangles, edge / h mean {mean:.3}, 5–95 % {p5:.3}–{p95:.3}, range {lo:.3}–{hi:.3}",
        mesh.triangles().len()
    );
    assert!((mean - 1.0).abs() < 0.1, "mean edge / h = {mean}");
    assert!(p5 > 0.7 && p95 < 1.4, "5–95 %: {p5}–{p95}");
    assert!(lo > 0.45 && hi < 1.7, "range {lo}–{hi}");
}

/// A cluster of grains in a long box, h from 2 mm to 20 mm: each edge within a factor
/// 0.45–1.7 of h at its midpoint, and the mean within 10 % of h.
#[test]
fn edges_follow_the_distance_to_the_grains() {
    let (min, max) = (Vec2::new(0.0, 0.0), Vec2::new(0.2, 0.6));
    let (centres, radii) = cloud(Vec2::new(0.08, 0.4), 0.01, 400, 5e-4);
    let field = GrainSizeField {
        distance: GrainDistance::new(&centres, &radii),
        fine: 2e-3,
        coarse: 2e-2,
        band: 5e-3,
        grading: 0.3,
    };
    let generator = GradedRectangle {
        min,
        max,
        h_min: field.fine,
        h_max: field.coarse,
    };
    let h = |p: Vec2| field.size(p);
    let mesh = generator.mesh(&h).unwrap();
    check_rectangle(&mesh, min, max);
    let again = generator.mesh(&h).unwrap();
    assert_eq!(again.nodes(), mesh.nodes(), "the mesh is deterministic");
    assert_eq!(again.triangles(), mesh.triangles());
    let (mean, p5, p95, lo, hi) = size_ratios(&mesh, &h);
    eprintln!(
        "graded: {} triangles, edge / h mean {mean:.3}, 5–95 % {p5:.3}–{p95:.3}, range {lo:.3}–{hi:.3}",
        mesh.triangles().len()
    );
    assert!((mean - 1.0).abs() < 0.1, "mean edge / h = {mean}");
    assert!(lo > 0.45 && hi < 1.7, "range {lo}–{hi}");
    // The fine band is fine: edges within it average 2 mm to 10 %.
    let near = edge_lengths(&mesh, |c| field.distance.distance(c, 1.0) < field.band);
    let (near_mean, _, _) = spread(near);
    assert!((near_mean / 2e-3 - 1.0).abs() < 0.1, "{near_mean}");
}

/// MigFlow's falling cloud (`fluid_grains/drop/2d_drop_mono`): 3500 disks of 25 µm in a
/// cloud of radius 3.3 mm, 1.5 mm within 1 cm of the grains, 15 mm elsewhere.
#[test]
fn migflow_cloud_mesh() {
    let (min, max) = (Vec2::new(0.0, 0.0), Vec2::new(0.1, 2.0));
    let clock = Instant::now();
    let (centres, radii) = cloud(Vec2::new(0.05, 1.8), 3.3e-3, 3500, 25e-6);
    let field = GrainSizeField {
        distance: GrainDistance::new(&centres, &radii),
        fine: 1.5e-3,
        coarse: 15e-3,
        band: 1e-2,
        grading: 0.3,
    };
    let generator = GradedRectangle {
        min,
        max,
        h_min: field.fine,
        h_max: field.coarse,
    };
    let h = |p: Vec2| field.size(p);
    let mesh = generator.mesh(&h).unwrap();
    let time = clock.elapsed().as_secs_f64();
    check_rectangle(&mesh, min, max);
    let (mean, _, _, lo, hi) = size_ratios(&mesh, &h);
    eprintln!(
        "cloud: {} triangles, {} nodes in {:.1} ms; edge / h mean {mean:.3}, range {lo:.3}–{hi:.3}",
        mesh.triangles().len(),
        mesh.nodes().len(),
        1e3 * time
    );
    assert!((mean - 1.0).abs() < 0.1 && lo > 0.45 && hi < 1.7);
}

#[test]
fn bad_parameters_are_named() {
    let generator = GradedRectangle {
        min: Vec2::new(0.0, 0.0),
        max: Vec2::new(1.0, 1.0),
        h_min: 0.1,
        h_max: 0.05,
    };
    let field = |_: Vec2| 0.1;
    let refused = |g: &GradedRectangle| match g.mesh(&field) {
        Err(GenerateError::Parameter { parameter, .. }) => parameter,
        other => panic!("expected a parameter error, got {other:?}"),
    };
    assert_eq!(refused(&generator), "h_min");
    let tiny = GradedRectangle {
        h_min: 1e-6,
        h_max: 1.0,
        ..generator.clone()
    };
    assert_eq!(
        match tiny.mesh(&|_| 1e-6) {
            Err(GenerateError::Parameter { parameter, .. }) => parameter,
            other => panic!("{other:?}"),
        },
        "h_min"
    );
    let flat = GradedRectangle {
        max: Vec2::new(1.0, 0.0),
        ..generator
    };
    assert_eq!(refused(&flat), "max");
}

/// `n` disks of radius `r` spread uniformly over a disk of radius `radius` (a fixed
/// pseudo-random sequence).
fn cloud(centre: Vec2, radius: f64, n: usize, r: f64) -> (Vec<Vec2>, Vec<f64>) {
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let centres = (0..n)
        .map(|_| {
            let (s, angle) = (next().sqrt(), std::f64::consts::TAU * next());
            centre + radius * s * Vec2::new(angle.cos(), angle.sin())
        })
        .collect();
    (centres, vec![r; n])
}

/// The quadtree mesh of a field around a cloud: a valid rectangle mesh (angles of 45° at
/// least), edges of the field's size where the field is finest, about as many triangles
/// as the Delaunay mesh of the same field, and the same nodes, bit for bit, wherever the
/// field did not change when the cloud moved.
#[test]
fn the_quadtree_mesh_keeps_its_nodes_where_the_field_stays() {
    let (min, max) = (Vec2::new(0.0, 0.0), Vec2::new(0.1, 0.6));
    let (fine, coarse, band, grading) = (1.5e-3, 15e-3, 1e-2, 0.3);
    let field_at = |centre: Vec2| {
        let (centres, radii) = cloud(centre, 3.3e-3, 400, 25e-6);
        GrainSizeField {
            distance: GrainDistance::new(&centres, &radii),
            fine,
            coarse,
            band,
            grading,
        }
    };
    let generator = GradedRectangle {
        min,
        max,
        h_min: fine,
        h_max: coarse,
    };
    let (here, there) = (Vec2::new(0.05, 0.4), Vec2::new(0.05, 0.39));
    let field = field_at(here);
    let h = |p: Vec2| field.size(p);
    let mesh = generator.quadtree_mesh(&h).unwrap();
    check_rectangle(&mesh, min, max);
    let worst = (0..mesh.triangles().len())
        .map(|t| min_angle(&mesh, t))
        .fold(180.0, f64::min);
    assert!(worst > 45.0 - 1e-9, "smallest angle {worst}°");
    let delaunay = generator.mesh(&h).unwrap();
    let ratio = mesh.triangles().len() as f64 / delaunay.triangles().len() as f64;
    let near = edge_lengths(&mesh, |c| field.distance.distance(c, 1.0) < band);
    let (near_mean, _, _) = spread(near);
    eprintln!(
        "quadtree: {} triangles ({ratio:.2} of Delaunay's), {} nodes, edges within the band {near_mean:.2e} m",
        mesh.triangles().len(),
        mesh.nodes().len()
    );
    assert!((0.7..1.4).contains(&ratio), "{ratio}");
    // Legs of at most 0.93 h and hypotenuses √2 times that: a mean of 1.14 × 0.93 h.
    assert!((near_mean / fine - 1.06).abs() < 0.1, "{near_mean}");

    let moved = field_at(there);
    let moved_mesh = generator.quadtree_mesh(&|p| moved.size(p)).unwrap();
    let reach = band + (coarse - fine) / grading + 2.0 * coarse;
    let far = |p: &Vec2| (p - here).norm() > reach && (p - there).norm() > reach;
    let kept: std::collections::HashSet<[u64; 2]> = moved_mesh
        .nodes()
        .iter()
        .map(|p| [p.x.to_bits(), p.y.to_bits()])
        .collect();
    let far_nodes: Vec<&Vec2> = mesh.nodes().iter().filter(|p| far(p)).collect();
    assert!(far_nodes.len() > 100);
    for p in far_nodes {
        assert!(
            kept.contains(&[p.x.to_bits(), p.y.to_bits()]),
            "{p:?} moved"
        );
    }
    // Near the cloud the mesh did change: this is not one mesh twice.
    assert_ne!(mesh.nodes().len(), moved_mesh.nodes().len());
}
