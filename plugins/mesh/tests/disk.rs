//! The disk generator: exact area of the inscribed polygon, vertices on the circle,
//! angles, edge length.

mod common;

use common::*;
use sablier_framework::Vec2;
use sablier_mesh::{Disk, GenerateError};

#[test]
fn disk_is_exact_uniform_and_well_shaped() {
    for disk in [
        Disk::default(),
        Disk {
            centre: Vec2::new(3.0, -2.0),
            radius: 0.11,
            size: 0.004,
        },
    ] {
        let mesh = disk.mesh().unwrap();
        let n = mesh.triangles().len();
        assert!((0..n).all(|t| mesh.area(t) > 0.0));
        assert!(domain_is_on_the_left(&mesh));
        let worst = (0..n).map(|t| min_angle(&mesh, t)).fold(180.0, f64::min);
        assert!(worst >= 28.0, "smallest angle {worst}°");
        let polygon = inscribed_polygon_area(&mesh, "wall", disk.centre, disk.radius);
        let area = total_area(&mesh);
        assert!(
            (area - polygon).abs() < 1e-12 * polygon,
            "area {area}, polygon {polygon}"
        );
        for [a, _] in edges_tagged(&mesh, "wall") {
            let off = ((a - disk.centre).norm() - disk.radius).abs();
            assert!(
                off < 1e-13 * disk.radius.max(1.0),
                "{a:?} is {off:e} off the circle"
            );
        }
        let seeded = 2.0 * (std::f64::consts::PI * disk.radius / disk.size).ceil();
        let count = edges_tagged(&mesh, "wall").count() as f64;
        assert!(
            count >= seeded && count <= 1.2 * seeded,
            "{count} wall edges, {seeded} seeded"
        );
        let mean = spread(edge_lengths(&mesh, |_| true)).0;
        assert!(
            (mean / disk.size - 1.0).abs() < 0.15,
            "mean edge {mean}, size {}",
            disk.size
        );
        let again = disk.mesh().unwrap();
        assert_eq!(mesh.nodes(), again.nodes());
        assert_eq!(mesh.triangles(), again.triangles());
    }
}

#[test]
fn bad_disk_parameters_name_the_field() {
    let cases = [
        (
            "radius",
            Disk {
                radius: 0.0,
                ..Disk::default()
            },
        ),
        (
            "size",
            Disk {
                size: -1.0,
                ..Disk::default()
            },
        ),
        (
            "size",
            Disk {
                size: 2.0,
                ..Disk::default()
            },
        ),
        (
            "size",
            Disk {
                size: 1e-5,
                ..Disk::default()
            },
        ),
        (
            "centre",
            Disk {
                centre: Vec2::new(f64::INFINITY, 0.0),
                ..Disk::default()
            },
        ),
    ];
    for (field, disk) in cases {
        match disk.mesh() {
            Err(GenerateError::Parameter { parameter, .. }) => assert_eq!(parameter, field),
            other => panic!("{field}: expected a parameter error, got {other:?}"),
        }
    }
}
