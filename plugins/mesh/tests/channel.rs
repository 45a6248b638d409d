//! The channel generator against geometry: exact areas, vertices on the circle, angles,
//! the grading it promises, determinism.

mod common;

use common::*;
use sablier_framework::Vec2;
use sablier_mesh::{Channel, GenerateError, Mesh};

/// The properties every channel mesh must have; returns the mesh for more checks.
fn check_channel(channel: &Channel) -> Mesh {
    let mesh = channel.mesh().unwrap();
    let n = mesh.triangles().len();
    assert!((0..n).all(|t| mesh.area(t) > 0.0));
    assert!(domain_is_on_the_left(&mesh));
    let worst = (0..n).map(|t| min_angle(&mesh, t)).fold(180.0, f64::min);
    assert!(worst >= 28.0, "smallest angle {worst}°");

    let extent = channel.max - channel.min;
    let hole = inscribed_polygon_area(&mesh, "obstacle", channel.centre, channel.radius);
    let area = total_area(&mesh);
    let expected = extent.x * extent.y - hole;
    assert!(
        (area - expected).abs() < 1e-12 * expected,
        "area {area}, expected {expected}"
    );
    // Between the seeded regular polygon's area, ½ n R² sin(2π/n), and the circle's.
    let seeded = 2.0 * (std::f64::consts::PI * channel.radius / channel.obstacle_size).ceil();
    let regular = 0.5 * seeded * channel.radius.powi(2) * (std::f64::consts::TAU / seeded).sin();
    let circle = std::f64::consts::PI * channel.radius.powi(2);
    assert!(
        hole < circle && hole >= regular * (1.0 - 1e-12),
        "hole {hole}: regular {regular}, circle {circle}"
    );

    for [a, b] in edges_tagged(&mesh, "obstacle") {
        for p in [a, b] {
            let off = ((p - channel.centre).norm() - channel.radius).abs();
            assert!(
                off < 1e-14 * channel.radius.max(1.0) * 10.0,
                "{p:?} is {off:e} off the circle"
            );
        }
    }
    let walls = [
        ("inlet", 0, channel.min.x, extent.y),
        ("outlet", 0, channel.max.x, extent.y),
        ("bottom", 1, channel.min.y, extent.x),
        ("top", 1, channel.max.y, extent.x),
    ];
    for (tag, axis, at, length) in walls {
        let edges: Vec<_> = edges_tagged(&mesh, tag).collect();
        assert!(
            edges.iter().flatten().all(|p| p[axis] == at),
            "{tag} vertex off its wall"
        );
        let total: f64 = edges.iter().map(|[a, b]| (a - b).norm()).sum();
        assert!(
            (total - length).abs() < 1e-12 * length,
            "{tag}: length {total}"
        );
        // Between the spacing at the obstacle and the far-field spacing, loosely.
        let count = edges.len() as f64;
        assert!(
            count >= 0.7 * length / channel.size && count <= 1.5 * length / channel.obstacle_size,
            "{tag}: {count} edges"
        );
    }
    let on_obstacle = edges_tagged(&mesh, "obstacle").count() as f64;
    assert!(
        on_obstacle >= seeded && on_obstacle <= 1.2 * seeded,
        "{on_obstacle} obstacle edges"
    );
    mesh
}

/// Mean edge length over the triangles whose centroid is `lo..hi` from the obstacle.
fn mean_edge(mesh: &Mesh, channel: &Channel, lo: f64, hi: f64) -> f64 {
    let d = |p: Vec2| (p - channel.centre).norm() - channel.radius;
    spread(edge_lengths(mesh, |p| (lo..hi).contains(&d(p)))).0
}

/// Mean over the triangles whose centroid is `lo..hi` from the obstacle of their mean
/// edge over h(d) at their centroid.
fn mean_ratio(mesh: &Mesh, channel: &Channel, lo: f64, hi: f64) -> f64 {
    let ratios: Vec<f64> = mesh
        .triangles()
        .iter()
        .filter_map(|tri| {
            let p = tri.map(|n| mesh.nodes()[n]);
            let d = ((p[0] + p[1] + p[2]) / 3.0 - channel.centre).norm() - channel.radius;
            let edges: f64 = (0..3).map(|k| (p[(k + 1) % 3] - p[k]).norm()).sum();
            (lo..hi)
                .contains(&d)
                .then(|| edges / 3.0 / channel.edge_length(d))
        })
        .collect();
    spread(ratios).0
}

/// Edge lengths follow h(d) = min(size, obstacle_size + α d) from the obstacle to the far
/// field: on average within 20 % of h(d) in every band of distance, and the mean edge
/// within 20 % of obstacle_size at the obstacle and 15 % of size far away.
fn check_grading(mesh: &Mesh, channel: &Channel) {
    let near = mean_edge(mesh, channel, 0.0, channel.obstacle_size);
    assert!(
        (near / channel.obstacle_size - 1.0).abs() < 0.2,
        "mean edge at the obstacle {near:e}, obstacle_size {:e}",
        channel.obstacle_size
    );
    let slope = (channel.growth - 1.0) * 2.0 / 3f64.sqrt();
    let reach = (channel.size - channel.obstacle_size) / slope;
    for k in 0..4 {
        let (lo, hi) = (reach * k as f64 / 4.0, reach * (k + 1) as f64 / 4.0);
        let ratio = mean_ratio(mesh, channel, lo, hi);
        assert!(
            (ratio - 1.0).abs() < 0.2,
            "at d in [{lo:e}, {hi:e}]: mean edge / h(d) = {ratio}"
        );
    }
    let far = mean_edge(mesh, channel, reach + 2.0 * channel.size, f64::INFINITY);
    assert!(
        (far / channel.size - 1.0).abs() < 0.15,
        "far-field mean edge {far:e}, size {:e}",
        channel.size
    );
}

#[test]
fn default_channel_is_exact_graded_and_well_shaped() {
    let channel = Channel::default();
    let mesh = check_channel(&channel);
    check_grading(&mesh, &channel);
}

#[test]
fn centred_fine_channel_with_slow_growth() {
    let channel = Channel {
        min: Vec2::new(-2.0, -1.0),
        max: Vec2::new(6.0, 1.0),
        centre: Vec2::new(0.0, 0.0),
        radius: 0.25,
        size: 0.08,
        obstacle_size: 0.01,
        growth: 1.1,
    };
    let mesh = check_channel(&channel);
    check_grading(&mesh, &channel);
}

#[test]
fn steepest_growth_is_held() {
    let channel = Channel {
        growth: sablier_mesh::channel::MAX_GROWTH,
        ..Channel::default()
    };
    let mesh = check_channel(&channel);
    check_grading(&mesh, &channel);
}

/// A gap of one obstacle_size to the wall: the gap's triangles are smaller than h(d)
/// there (so no grading bands), but the mesh keeps its angles and exact geometry.
#[test]
fn obstacle_one_element_from_a_wall() {
    let channel = Channel {
        centre: Vec2::new(0.2, 0.05 + 0.0051),
        growth: sablier_mesh::channel::MAX_GROWTH,
        ..Channel::default()
    };
    let mesh = check_channel(&channel);
    let near = mean_edge(&mesh, &channel, 0.0, channel.obstacle_size);
    assert!(
        (near / channel.obstacle_size - 1.0).abs() < 0.2,
        "mean edge at the obstacle {near:e}"
    );
}

#[test]
fn ungraded_channel_is_uniform() {
    let channel = Channel {
        size: 0.02,
        obstacle_size: 0.02,
        growth: 1.0,
        ..Channel::default()
    };
    let mesh = check_channel(&channel);
    let all = spread(edge_lengths(&mesh, |_| true)).0;
    assert!((all / 0.02 - 1.0).abs() < 0.15, "mean edge {all}");
}

#[test]
fn same_parameters_give_the_same_mesh() {
    let channel = Channel::default();
    let (a, b) = (channel.mesh().unwrap(), channel.mesh().unwrap());
    let bits = |m: &Mesh| {
        m.nodes()
            .iter()
            .flat_map(|p| [p.x.to_bits(), p.y.to_bits()])
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(a.triangles(), b.triangles());
    assert_eq!(a.boundary(), b.boundary());
}

#[test]
fn bad_parameters_name_the_field() {
    let base = Channel::default();
    let cases = [
        (
            "radius",
            Channel {
                radius: -0.05,
                ..base.clone()
            },
        ),
        (
            "size",
            Channel {
                size: 0.0,
                ..base.clone()
            },
        ),
        (
            "size",
            Channel {
                size: 1e-5,
                obstacle_size: 1e-5,
                ..base.clone()
            },
        ),
        (
            "obstacle_size",
            Channel {
                obstacle_size: f64::NAN,
                ..base.clone()
            },
        ),
        (
            "obstacle_size",
            Channel {
                obstacle_size: 0.03,
                ..base.clone()
            },
        ),
        (
            "obstacle_size",
            Channel {
                radius: 0.004,
                ..base.clone()
            },
        ),
        (
            "growth",
            Channel {
                growth: 0.9,
                ..base.clone()
            },
        ),
        (
            "growth",
            Channel {
                growth: 1.6,
                ..base.clone()
            },
        ),
        (
            "max",
            Channel {
                max: Vec2::new(2.2, -0.1),
                ..base.clone()
            },
        ),
        (
            "centre",
            Channel {
                centre: Vec2::new(0.2, 0.36),
                ..base.clone()
            },
        ),
        (
            "centre",
            Channel {
                centre: Vec2::new(3.0, 0.2),
                ..base.clone()
            },
        ),
    ];
    for (field, channel) in cases {
        match channel.mesh() {
            Err(GenerateError::Parameter { parameter, .. }) => assert_eq!(parameter, field),
            other => panic!("{field}: expected a parameter error, got {other:?}"),
        }
    }
}
